// The actuation layer of the run loop (step 7 of a control step): every setpoint is checked
// against the admissible ranges its device declared (PointStatus) and its converter circle, and
// clipped; every clipping is reported. Internal to the engine.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "evgrid/types.hpp"

namespace evgrid {

/// Clips `sp` (one setpoint per control point of device `device`) to `st`: a setpoint for a
/// quantity that is not controllable is dropped (NaN), p and q are clamped to their ranges, and
/// |p + jq| to s_max_kva (active power kept where possible, reactive power reduced first). Each
/// change is passed to `note` as one line ("p.plug1: 60 kW outside [0, 43], set to 43"). Throws
/// RunError when the controller returned another number of setpoints than the device has points.
void clip_setpoints(const std::string& device, const std::vector<PointStatus>& st, std::vector<Setpoint>& sp,
                    const std::function<void(const std::string&)>& note);

}  // namespace evgrid
