#!/usr/bin/env bash
# Regenerates the day-ahead plan of scenarios/eulv-evening.toml (traces/eulv/README.md):
# the forecast run traces/eulv/forecast.toml (standard load profile, forecast weather, datasheet
# PV, residential EV sessions drawn per member) with 20 members, and the robust battery offset.
# Usage: traces/eulv/make_traces.sh [path/to/evgrid]   (from anywhere)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
EVGRID="${1:-$here/../../build/release/bin/evgrid}"
cd "$here"
# 20 members: each is a full day of the 906-bus feeder (~25 s for the two days); the mean of 20 residential EV
# draws is within a few percent of the expected evening demand (README.md).
"$EVGRID" plan forecast.toml --members 20 --offset robust --quantile auto -o dispatch_plan.csv
