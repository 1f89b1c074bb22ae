#!/usr/bin/env bash
# campaign_on_slurm.sh CAMPAIGN WORK — a 40-run campaign through a real Slurm (run inside
# slurm-cluster.sh, which sets SLURM_CONF): the same manifest run by the local runner and
# as an sbatch --array job must give the same results (hexplorer-campaign compare: wall_s,
# cpu_s, host left out); a task cancelled in the middle of a run (scancel) must leave no
# result for that run, be listed with its Slurm ids and log on resubmission, and the
# resubmission (--wait) must run exactly the runs without a result.
#
# The runs: 20 plant runs of 10 s (a third with a fault: halts among the outcomes), 10
# kinematic runs of 60 s, and 10 kinematic runs of 3600 s (≈ 1.5 s of CPU each: the task
# cancelled mid-run is theirs).
set -euo pipefail
C=$1 work=$2
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$work"
mkdir -p "$work"
cd "$work"
gen() { "$C" generate --kind random --world none "$@" 2>/dev/null; }
gen --backend plant --duration 10 --runs 20 --seed 11 --fault-share 0.3 --id-prefix plant- -o plant.jsonl
gen --backend kinematic --duration 60 --runs 10 --seed 12 --id-prefix kin- -o kin.jsonl
gen --backend kinematic --duration 3600 --runs 10 --seed 13 --id-prefix long- -o long.jsonl
cat plant.jsonl kin.jsonl long.jsonl >runs.jsonl
[ "$(grep -c . runs.jsonl)" -eq 40 ] || fail "the manifest has $(grep -c . runs.jsonl) runs, not 40"

start=$(date +%s%N)
"$C" run runs.jsonl --out local --jobs 2 -q
echo "local runner: 40 runs in $(( ($(date +%s%N) - start) / 1000000 )) ms"

# ------------------------------------------------------------------ submission 1, task 3 cancelled
out=$work/cluster
start=$(date +%s%N)
job=$("$C" slurm runs.jsonl --out "$out" --runs-per-task 10 --max-parallel 2 2>submit1.txt) || { cat submit1.txt; fail "slurm (submission 1) failed"; }
[ -n "$job" ] && grep -q "\"job\":\"$job\"" "$out/slurm/1/submission.json" || fail "job id '$job' not printed or not in $out/slurm/1/submission.json"
grep -q "^#SBATCH --array=0-3%2$" "$out/slurm/1/job.sh" || fail "job.sh does not ask for --array=0-3%2"

# Task 3 holds the long runs: cancel it once two of them have results and the third runs.
results3=$out/results-s1-t3.jsonl
for _ in $(seq 1200); do
  n=$(cat "$results3" 2>/dev/null | grep -c . || true)
  if [ "$n" -ge 2 ] && [ "$n" -lt 10 ]; then
    running=$(awk -v n="$n" 'NR == 30 + n + 1 { print }' "$out/slurm/1/runs.jsonl" | sed -n 's/^{"id":"\([^"]*\)".*/\1/p')
    [ -f "$out/$running/stdout.txt" ] && [ ! -f "$out/$running/report.json" ] && break
  fi
  sleep 0.1
done
[ "${n:-0}" -ge 2 ] && [ "$n" -lt 10 ] || fail "task 3 of job $job was not seen between its second and last result within 120 s"
scancel "${job}_3"
echo "cancelled task ${job}_3 with $n results, during $running"
for _ in $(seq 600); do
  [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break
  sleep 0.2
done
[ -z "$(squeue -h -j "$job" 2>/dev/null)" ] || fail "job $job still listed 120 s after the cancel"
log3=$out/slurm/1/task-3.log
grep -q "$running: stopped with the campaign; no result" "$log3" || { cat "$log3"; fail "task 3's log does not say $running stopped without a result"; }
[ "$(cat "$out/slurm/1/task-3.exit" 2>/dev/null)" = 143 ] || fail "task 3 did not record exit 143 (SIGTERM): '$(cat "$out/slurm/1/task-3.exit" 2>/dev/null)'"
grep -q "\"id\":\"$running\"" "$out"/results-*.jsonl && fail "$running, cancelled mid-run, has a result"
for k in 0 1 2; do [ "$(cat "$out/slurm/1/task-$k.exit")" = 0 ] || fail "task $k exit $(cat "$out/slurm/1/task-$k.exit")"; done
have=$(cat "$out"/results-*.jsonl | grep -c .)
[ "$have" -eq $((30 + n)) ] || fail "after the cancel $have results, expected $((30 + n))"

# ------------------------------------------------------------------ submission 2 (--wait)
"$C" slurm runs.jsonl --out "$out" --runs-per-task 10 --max-parallel 2 --wait --poll 0.5 >/dev/null 2>submit2.txt \
  || { cat submit2.txt; fail "slurm --wait (submission 2) failed"; }
cat submit2.txt
grep -qF "task 3 (Slurm job ${job}_3): exit 143; $((10 - n)) of its 10 runs have no result; log $log3" submit2.txt \
  || fail "the resubmission does not list task ${job}_3 as failed with its log"
grep -qF "submitted job" submit2.txt && grep -qF ": $((10 - n)) runs in 1 tasks" submit2.txt \
  || fail "the resubmission did not submit exactly the $((10 - n)) runs without a result"
[ -f "$out/summary.md" ] || fail "--wait wrote no summary.md"
echo "Slurm: 40 runs in two submissions in $(( ($(date +%s%N) - start) / 1000000 )) ms"

# ------------------------------------------------------------------ the same results
"$C" compare local "$out" >compare.txt || { cat compare.txt; fail "the cluster's results differ from the local runner's"; }
grep -q "^40 the same, 0 differ" compare.txt || { cat compare.txt; fail "not 40 identical results"; }
grep -q '"exit":143\|"exit":"signal' "$out"/results-*.jsonl && fail "a result records a stop signal"
hosts=$(cat "$out"/results-*.jsonl | sed -n 's/.*"host":"\([^"]*\)".*/\1/p' | sort -u | wc -l)
[ "$hosts" -ge 1 ] || fail "no host in the results"

# A third submission has nothing to do.
"$C" slurm runs.jsonl --out "$out" 2>submit3.txt || { cat submit3.txt; fail "slurm (submission 3) failed"; }
grep -q "nothing to submit" submit3.txt || { cat submit3.txt; fail "a complete campaign was submitted again"; }
[ ! -d "$out/slurm/3" ] || fail "a complete campaign made a submission folder"
echo "campaign_on_slurm: ok"
