#!/usr/bin/env bash
# `evgrid run` of a stochastic scenario, then `evgrid plan` on the run's own forecast traces
# (inputs/*.csv) with the seed the planner reports: the same ensemble, member for member; the
# shipped scenarios/ell-stochastic.toml validates. EVGRID ($1) run from the source tree, work dir $2.
set -u
EVGRID=$1
WORK=$2
rm -rf "$WORK" && mkdir -p "$WORK"
fails=0
check() { if ! eval "$2"; then echo "FAIL: $1"; fails=$((fails + 1)); else echo "ok: $1"; fi; }
unset EVGRID_PLUGIN_PATH
S=tests/integration/stochastic

"$EVGRID" run $S/run.toml -o "$WORK/run" --seed 9 --set planner.ensemble_cache_dir="$WORK/cache" > "$WORK/run.txt" 2>&1
check "run exits 0" "[ $? -eq 0 ]"
check "the run writes its generated traces" "[ -s '$WORK/run/inputs/weather.csv' ] && [ -s '$WORK/run/inputs/office_forecast.csv' ]"
check "the resolved scenario records the generator and its seed" \
  "grep -A3 '^\[traces.weather\]' '$WORK/run/scenario.toml' | grep -q 'generate = .weather.' && grep -q '^seed = [0-9]' '$WORK/run/scenario.toml'"
cached=$(sed -n 's/.*cached in \([^ ,"]*\.csv\).*/\1/p' "$WORK/run/events.csv" | head -1)
seed=$(sed -n 's/.*forecast ensemble of [^:]*: [0-9]* members, seeds \([0-9]*\) .*/\1/p' "$WORK/run/events.csv" | head -1)
check "the planner reports its ensemble file and seed" "[ -s '$cached' ] && [ -n '$seed' ]"
"$EVGRID" plan $S/forecast.toml --seed "$seed" --members 4 --trace weather="$WORK/run/inputs/weather_forecast.csv" \
  --trace office="$WORK/run/inputs/office_forecast.csv" --members-csv "$WORK/members.csv" -o "$WORK/plan.csv" > "$WORK/plan.txt" 2>&1
check "evgrid plan on the run's forecast traces exits 0" "[ $? -eq 0 ]"
check "its ensemble is the run's, member for member" "diff <(grep -v '^#' '$cached') <(grep -v '^#' '$WORK/members.csv') > /dev/null"
"$EVGRID" plan $S/forecast.toml --members 4 -o "$WORK/plan2.csv" > /dev/null 2> "$WORK/plan2.err"
check "a forecast scenario with provided traces does not run without them" \
  "grep -q 'forecast.toml:17: traces.office: the trace is provided by the scenario that runs this one' '$WORK/plan2.err'"
"$EVGRID" run $S/run.toml -o "$WORK/run2" --seed 9 --set planner.ensemble_cache_dir="$WORK/cache" > /dev/null 2>&1
check "a second run reads the ensemble from the cache" "grep -q 'read from the cache' '$WORK/run2/events.csv'"
check "the same seed gives the same run" "cmp -s '$WORK/run/timeseries.csv' '$WORK/run2/timeseries.csv'"
"$EVGRID" validate scenarios/ell-stochastic.toml > "$WORK/validate.txt" 2>&1
check "scenarios/ell-stochastic.toml validates" "[ $? -eq 0 ]"
echo "$fails failure(s)"
[ $fails -eq 0 ]
