#!/usr/bin/env bash
# Study throughput and overhead (docs/studies.md, "Performance"):
#   bash benchmarks/study/study_throughput.sh [EVGRID] [STUDY] [REPETITIONS] [WORK]
# For each repetition: the study with --jobs 1 and with --jobs 2 into fresh folders (timed), then
# every one of its runs alone with `evgrid run` (the exact command of its study-run.json), one
# after the other (timed, summed). Prints medians over the repetitions of: simulated days per wall
# minute at 1 and 2 jobs, the scaling (wall at 1 job / wall at 2), the study layer's overhead
# ((wall at 1 job - sum of the single runs) / sum of the single runs), and the peak resident
# memory of a worker (max over runs). A warm-up study first fills the caches a study shares
# between its runs (the planner's forecast ensembles), so every timing sees warm caches.
set -euo pipefail
EVGRID=$(realpath "${1:-build/release/bin/evgrid}")
STUDY=$(realpath "${2:-benchmarks/study/bench-study.toml}")
REPS=${3:-3}
WORK=${4:-/tmp/evgrid-study-bench}
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
rm -rf "$WORK" && mkdir -p "$WORK"
now() { date +%s%N; }  # nanoseconds
"$EVGRID" study run "$STUDY" -o "$WORK/warmup" --jobs 2 > /dev/null 2>&1
for k in $(seq 1 "$REPS"); do
  for j in 1 2; do
    t0=$(now)
    "$EVGRID" study run "$STUDY" -o "$WORK/j$j-$k" --jobs $j > /dev/null 2>&1
    t1=$(now)
    echo "$k $j $(( (t1 - t0) / 1000000 ))" >> "$WORK/study_wall.txt"  # ms
  done
  # The same runs alone, one after the other, with the commands the study recorded.
  total=0
  for rec in "$WORK"/j1-$k/runs/*/*/study-run.json; do
    cmd=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['command'])" "$rec")
    t0=$(now)
    (eval "$cmd" > /dev/null 2>&1)   # cd <study folder> && <evgrid> run ...
    t1=$(now)
    total=$(( total + (t1 - t0) / 1000000 ))
  done
  echo "$k $total" >> "$WORK/single_wall.txt"
done
python3 - "$WORK" <<'PY'
import glob, json, statistics as st, sys
w = sys.argv[1]
walls = {}
for line in open(f"{w}/study_wall.txt"):
    k, j, t = line.split(); walls.setdefault(int(j), []).append(float(t) / 1000)
single = [float(l.split()[1]) / 1000 for l in open(f"{w}/single_wall.txt")]
recs = [json.load(open(p)) for p in glob.glob(f"{w}/j1-1/runs/*/*/study-run.json")]
runs = len(recs)
days = json.load(open(glob.glob(f"{w}/j1-1/runs/*/*/metrics.json")[0]))["days"]
m1, m2, ms = st.median(walls[1]), st.median(walls[2]), st.median(single)
print(f"runs per study: {runs} ({runs * days} simulated days); repetitions: {len(single)}")
print(f"--jobs 1: median wall {m1:.1f} s, {runs * days / (m1 / 60):.2f} simulated days per wall minute  (all: {', '.join(f'{x:.1f}' for x in walls[1])})")
print(f"--jobs 2: median wall {m2:.1f} s, {runs * days / (m2 / 60):.2f} simulated days per wall minute  (all: {', '.join(f'{x:.1f}' for x in walls[2])})")
print(f"scaling --jobs 2 / --jobs 1: {m1 / m2:.2f}x (medians; per repetition: {', '.join(f'{a / b:.2f}' for a, b in zip(walls[1], walls[2]))})")
ov = [(a - b) / b * 100 for a, b in zip(walls[1], single)]
print(f"single runs one by one: median sum {ms:.1f} s; study overhead at --jobs 1: median {st.median(ov):+.1f} % (per repetition: {', '.join(f'{x:+.1f}' for x in ov)})")
rss = [r["max_rss_mb"] for r in recs]
print(f"peak memory per worker: max {max(rss):.0f} MB, median {st.median(rss):.0f} MB")
PY
