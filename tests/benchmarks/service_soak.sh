#!/bin/bash
# The service over many requests: `legbench serve` on its embedded emulator, N lockstep runs of the
# acceptance gait submitted one after another; the service's open files and RSS before and after
# (docs/performance.md, "The service over many runs"). Usage: service_soak.sh [--runs N] [--cycles C] [--build DIR]
set -euo pipefail
runs=50 cycles=2 build="$(cd "$(dirname "$0")/../.." && pwd)/build"
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --cycles) cycles="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    -h|--help) sed -n 2,4p "$0"; exit 0 ;;
    *) echo "service_soak.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
source_dir="$(cd "$(dirname "$0")/../.." && pwd)"
legbench="$build/bin/legbench"
work="$(mktemp -d /tmp/legbench-soak-XXXXXX)"
domain=$(( 150 + RANDOM % 40 ))
"$legbench" serve --domain "$domain" --out "$work/runs" > "$work/serve.log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null || true; wait $pid 2>/dev/null || true' EXIT
for _ in $(seq 1 200); do grep -q 'bench idle' "$work/serve.log" && break; sleep 0.1; done
figures() { echo "fds $(ls /proc/$pid/fd | wc -l) rss_kB $(awk '/VmRSS/ {print $2}' /proc/$pid/status) threads $(awk '/Threads/ {print $2}' /proc/$pid/status)"; }
# One run first, so that what a first run loads for good (Simbody, Cyclone's types) is in "before".
"$legbench" submit "$source_dir/scenarios/acceptance_gait.yaml" --lockstep --cycles "$cycles" --domain "$domain" --quiet
sleep 3
echo "before: $(figures)"
failed=0
start=$(date +%s.%N)
for i in $(seq 1 "$runs"); do
  rc=0
  "$legbench" submit "$source_dir/scenarios/acceptance_gait.yaml" --lockstep --cycles "$cycles" --domain "$domain" --quiet || rc=$?
  [ "$rc" -eq 0 ] || { failed=$((failed + 1)); echo "run $i: exit $rc"; }
  [ $((i % 10)) -eq 0 ] && echo "after $i runs: $(figures)"
done
end=$(date +%s.%N)
sleep 3
echo "after: $(figures)"
echo "runs $runs failed $failed wall $(echo "$end - $start" | bc) s load $(cut -d' ' -f1-3 /proc/loadavg)"
rm -rf "$work"
