#!/usr/bin/env bash
# slow_campaign.sh CAMPAIGN WORK SHARE GENERATE-OPTIONS... — one robust-walking campaign as a
# test (label slow, docs/campaigns.md "The campaigns as tests"): generates the manifest with
# `hexplorer-campaign generate GENERATE-OPTIONS`, runs it into WORK (emptied first: a result
# of an older build is not this build's), and passes when `summarize --require-clean SHARE`
# does: at least SHARE of the runs clean by the summary's clean rule; otherwise it lists the
# runs that are not clean and fails.
#
# Environment: HEXPLORER_JOBS runs at a time (default 2); HEXPLORER_CAMPAIGN_RUNS N runs only
# the manifest's first N runs (a slice, to check the test itself; the bar is then the slice's).
set -euo pipefail
[ $# -ge 4 ] || { echo "usage: $0 CAMPAIGN WORK SHARE GENERATE-OPTIONS..." >&2; exit 2; }
C=$1 work=$2 share=$3
shift 3
jobs=${HEXPLORER_JOBS:-2}
[[ $jobs =~ ^[1-9][0-9]*$ ]] || { echo "FAIL: HEXPLORER_JOBS='$jobs' is not a whole number >= 1" >&2; exit 2; }
runs=${HEXPLORER_CAMPAIGN_RUNS:-}
[[ -z $runs || $runs =~ ^[1-9][0-9]*$ ]] ||
  { echo "FAIL: HEXPLORER_CAMPAIGN_RUNS='$runs' is not a whole number >= 1" >&2; exit 2; }
rm -rf "$work"
mkdir -p "$work"
"$C" generate "$@" -o "$work/manifest.jsonl"
if [ -n "$runs" ]; then
  head -n "$runs" "$work/manifest.jsonl" >"$work/runs.jsonl"
  echo "HEXPLORER_CAMPAIGN_RUNS=$runs: the first $(grep -c . "$work/runs.jsonl") runs of the manifest"
else
  cp "$work/manifest.jsonl" "$work/runs.jsonl"
fi
start=$(date +%s)
"$C" run "$work/runs.jsonl" --out "$work/out" --jobs "$jobs" -q
echo "$(grep -c . "$work/runs.jsonl") runs in $(( $(date +%s) - start )) s at $jobs jobs"
status=0
"$C" summarize "$work/out" -o "$work/summary.md" --require-clean "$share" || status=$?
# The outcome table, for the test's log; the whole summary with the replay lines is in WORK.
sed -n '/^| group | runs |/,/^$/p' "$work/summary.md"
echo "summary: $work/summary.md"
exit "$status"
