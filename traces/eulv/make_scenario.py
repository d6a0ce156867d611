#!/usr/bin/env python3
"""Writes scenarios/eulv-evening.toml and traces/eulv/forecast.toml (the day-ahead forecast run)
from the IEEE European LV feeder's load list (grids/european_lv/Loads.txt).

Placement (assumed, see traces/eulv/README.md): a home charger at every second household
(loads 1, 3, ..., 55: 28 chargers, half the households: a high-adoption street), in turn 7.4 kW single-phase, 11 kW three-phase and 3.7 kW single-phase on the
household's own phase; 4 kWp rooftop PV at every fifth household (loads 2, 7, ..., 52); a
30 kW / 60 kWh community battery at bus 556 (three-phase, in the feeder's weakest area) and a
5 kW / 10 kWh home battery at load 47's home (PV there).
Run once by hand: python3 traces/eulv/make_scenario.py (from the repository root)."""
import re
import sys
from pathlib import Path

root = Path(__file__).resolve().parents[2]
loads = []
for line in (root / "grids/european_lv/Loads.txt").read_text().splitlines():
    m = re.search(r"Load\.(\S+).*Bus1=(\d+)\.(\d)", line)
    if m:
        loads.append((m.group(1), m.group(2), "abc"[int(m.group(3)) - 1]))
if len(loads) != 55:
    sys.exit(f"expected 55 loads in Loads.txt, found {len(loads)}")

KINDS = [(7.4, 1), (11.0, 3), (3.7, 1)]


def devices(forecast: bool) -> str:
    out = []
    for n, idx in enumerate(range(0, 55, 2)):
        name, bus, ph = loads[idx]
        kw, nph = KINDS[n % 3]
        phases = "abc" if nph == 3 else ph
        out.append(f"""[devices.ev{n + 1:02d}]            # {name}'s home, {kw:g} kW {'three-phase' if nph == 3 else 'single-phase'}
plugin = "evcs"
bus = "{bus}"
phases = "{phases}"
plugs = [{{name = "p", current = "ac", p_max_kw = {kw:g}, phases = {nph}}}]
station_p_max_kw = {kw:g}
sessions_format = "residential"
residential_plug_in_probability = 0.9
sessions = "traces/desl-evcs1/sessions.csv"   # not read by the residential model (must exist)
""")
    for n, idx in enumerate(range(1, 55, 5)):
        name, bus, ph = loads[idx]
        src = ('ghi_trace = "weather"\nkwp = 4\ntilt_deg = 30\nazimuth_deg = 180'
               if forecast else
               'ghi_trace = "weather"\nplant_file = "traces/eulv/rooftop_true.toml"')
        out.append(f"""[devices.pv{n + 1:02d}]            # {name}'s roof, 4 kWp, single-phase inverter
plugin = "pv"
bus = "{bus}"
phases = "{ph}"
{src}
""")
    hname, hbus, hph = loads[46]
    out.append(f"""[devices.bess_c]          # community battery, 30 kW / 60 kWh, in the feeder's weakest area
plugin = "bess"
bus = "556"
capacity_kwh = 60
s_max_kva = 30
soc_min = 0.1
soc_max = 0.9
soc_init = 0.5

[devices.bess_h]          # home battery at {hname}'s home (PV on its roof), 5 kW / 10 kWh
plugin = "bess"
bus = "{hbus}"
phases = "{hph}"
capacity_kwh = 10
s_max_kva = 5
soc_min = 0.1
soc_max = 0.9
soc_init = 0.5
""")
    return "\n".join(out)


def forecasters() -> str:
    out = []
    for n, idx in enumerate(range(1, 55, 5)):
        out.append(f"""[forecasters.pv{n + 1:02d}]
plugin = "pv_model"
device = "pv{n + 1:02d}"
ghi_trace = "weather"
kwp = 4
tilt_deg = 30
azimuth_deg = 180
""")
    return "\n".join(out)


HEADER = open(Path(__file__).with_name("scenario_header.toml")).read()
FHEADER = open(Path(__file__).with_name("forecast_header.toml")).read()
FOOTER = open(Path(__file__).with_name("scenario_footer.toml")).read()
(root / "scenarios/eulv-evening.toml").write_text(
    HEADER + "\n" + devices(False) + "\n" + forecasters() + "\n" + FOOTER)
(root / "traces/eulv/forecast.toml").write_text(FHEADER + "\n" + devices(True) +
    "\n[planner]\nplugin = \"constant_plan\"\n\n[controller]\nplugin = \"uncontrolled\"\n")
print("wrote scenarios/eulv-evening.toml and traces/eulv/forecast.toml")
