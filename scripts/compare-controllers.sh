#!/usr/bin/env bash
# Runs every shipped controller on the comparison scenarios and prints the table of
# docs/controllers.md (evgrid compare). Each run has its own no-control counterfactual.
#   bash scripts/compare-controllers.sh [path/to/evgrid] [work dir]
set -euo pipefail
cd "$(dirname "$0")/.."
EVGRID=$(realpath "${1:-build/release/bin/evgrid}")
WORK=$(realpath -m "${2:-/tmp/evgrid-compare}")
export SUMO_HOME=/usr/share/sumo
runs=()
for sc in ell-day1 ell-congested; do
  for c in uncontrolled rule_based edf llf round_robin equal_share rt_mpc rt_mpc:ignore; do
    name=${c%%:*}
    extra=(--controller "$name")
    # rt_mpc keeps the scenario's [controller] table (Clp); grid = "ignore" is the grid-unaware variant
    [[ $c == rt_mpc:ignore ]] && extra+=(--set controller.grid=ignore)
    out="$WORK/$sc/${c/:/-}"
    "$EVGRID" run "scenarios/$sc.toml" -q -o "$out" --set output.lcm_log=false --set output.timeseries=false "${extra[@]}"
    runs+=("$out")
  done
done
"$EVGRID" compare "${runs[@]}"
