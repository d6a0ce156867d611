#include "evgrid/models/pv_params.hpp"

#include <filesystem>

namespace evgrid::models {

std::vector<ParamSpec> pv_plant_params() {
  namespace p = evgrid::param;
  std::vector<ParamSpec> s = {
      p::optional_path("plant_file",
                       "Calibrated plant file (docs/pv.md), relative to the scenario or a data folder; its "
                       "values replace the defaults, parameters given in the scenario replace its values."),
      p::number("latitude_deg", "deg", PvSite{}.latitude_deg, -90.0, 90.0, "Latitude, north positive."),
      p::number("longitude_deg", "deg", PvSite{}.longitude_deg, -180.0, 180.0, "Longitude, east positive."),
      p::number("altitude_m", "m", PvSite{}.altitude_m, -500.0, 9000.0,
                "Altitude above sea level (air pressure for refraction)."),
  };
  const PvPlant<double> def;
  for (const PvPlantField& f : pv_plant_fields()) {
    s.push_back(p::number(f.name, f.unit, def.*f.member, f.min, f.max, std::string(f.doc) + "."));
  }
  return s;
}

PvConfig pv_config_from_params(const ParamSet& ps) {
  PvPlantFile file;
  // The scenario loader resolved the path (beside the scenario, then the data folders) and
  // checked that the file exists.
  const std::filesystem::path path = ps.path("plant_file");
  if (!path.empty()) file = read_pv_plant_file(path);
  auto pick = [&](const std::string& name, const std::string& file_key, double file_value) {
    return (!ps.given(name) && file.has(file_key)) ? file_value : ps.number(name);
  };
  PvConfig c;
  c.site.latitude_deg = pick("latitude_deg", "site.latitude_deg", file.site.latitude_deg);
  c.site.longitude_deg = pick("longitude_deg", "site.longitude_deg", file.site.longitude_deg);
  c.site.altitude_m = pick("altitude_m", "site.altitude_m", file.site.altitude_m);
  for (const PvPlantField& f : pv_plant_fields()) {
    c.plant.*f.member = pick(f.name, std::string("plant.") + f.name, file.plant.*f.member);
  }
  validate_pv_plant(c.plant, ps.owner());
  return c;
}

}  // namespace evgrid::models
