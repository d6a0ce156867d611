#!/usr/bin/env bash
# `evgrid study slurm` on a real single-node Slurm cluster on localhost (scripts/slurm-local.sh,
# started by the CTest fixture; SLURM_CONF points at it): the study as a 3-task job array plus
# its report job, waited for; its merged summary must equal that of the same study run locally.
# EVGRID ($1), work dir $2, run from the source tree.
set -u
EVGRID=$1
WORK=$2
HERE=tests/integration/study
rm -rf "$WORK" && mkdir -p "$WORK"
source "$(dirname "$0")/lib.sh"
if [ -z "${SLURM_CONF:-}" ] || ! sinfo -h > "$WORK/sinfo.txt" 2>&1; then
  echo "FAIL: no Slurm cluster to submit to (SLURM_CONF=${SLURM_CONF:-unset}): $(cat "$WORK/sinfo.txt" 2>/dev/null)"
  exit 1
fi

"$EVGRID" study slurm $HERE/tiny-study.toml -o "$WORK/s" --tasks 3 > "$WORK/prep.out" 2>&1
check "study slurm without --submit only writes the scripts" "[ -f '$WORK/s/slurm/study.sbatch' ] && [ ! -e '$WORK/s/runs' ]"
check "the array has 3 tasks" "grep -qx '#SBATCH --array=0-2' '$WORK/s/slurm/study.sbatch'"
check "each task runs its share with run-task" "grep -q 'study run-task .* --index \"\$SLURM_ARRAY_TASK_ID\" --tasks 3' '$WORK/s/slurm/study.sbatch'"

"$EVGRID" study slurm $HERE/tiny-study.toml -o "$WORK/s" --tasks 3 --submit --wait > "$WORK/submit.out" 2>&1
rc=$?
check "the submitted study and its report job end without error" "[ $rc -eq 0 ] || { cat '$WORK/submit.out'; false; }"
check "every task wrote its log" "[ -s '$WORK/s/slurm/task-0.out' ] && [ -s '$WORK/s/slurm/task-1.out' ] && [ -s '$WORK/s/slurm/task-2.out' ]"
check "task 1 ran runs 1, 4, 7, 10, 13" "grep -q 'task 1/3: 5 runs' '$WORK/s/slurm/task-1.out' || { cat '$WORK/s/slurm/task-1.out'; false; }"
check "the report job merged the runs" "[ -s '$WORK/s/summary.json' ] && grep -q '^| rt_mpc | 5 |' '$WORK/s/slurm/report.out'"

"$EVGRID" study run $HERE/tiny-study.toml -o "$WORK/local" --jobs 2 > /dev/null 2>&1
check "the Slurm summary equals the local one" "[ \"\$(det '$WORK/s/summary.json' | md5sum)\" = \"\$(det '$WORK/local/summary.json' | md5sum)\" ]"

# A task run again does nothing new (resumable like `run`).
"$EVGRID" study run-task "$WORK/s" --index 2 --tasks 3 > /dev/null 2> "$WORK/again.err"
check "a task run again skips its finished runs" "grep -q '5 runs, 5 already finished, 0 to run' '$WORK/again.err'"
"$EVGRID" study run-task "$WORK/s" --index 3 --tasks 3 > /dev/null 2> "$WORK/badindex.err"
check "a task index out of range is refused" "[ $? -eq 2 ] && grep -q -- '--index 3: expected 0 .. 2' '$WORK/badindex.err'"

finish
