#!/bin/bash
# Real-time runs on a disturbed host (docs/performance.md, "A disturbed host"): N runs of a scenario in
# real time with a CPU hog beside them and the lab dashboard open in headless Chromium, each run's
# verdict split into the checks about the leg and the checks about the host's timing. Prints one line
# per run and a tally; exit 1 when any leg check failed or a run stopped.
#
#   tests/benchmarks/disturbed_host.sh [--runs N] [--scenario FILE] [--cycles N] [--no-hog] [--no-browser]
#
# Run from the source tree after a build (build/bin/legbench); needs chromium for the browser.
set -euo pipefail

runs=20 scenario=scenarios/seed_swing.yaml cycles="" hog=1 browser=1
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs=$2; shift 2 ;;
    --scenario) scenario=$2; shift 2 ;;
    --cycles) cycles="--cycles $2"; shift 2 ;;
    --no-hog) hog=0; shift ;;
    --no-browser) browser=0; shift ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    *) echo "disturbed_host.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done

legbench=${LEGBENCH:-build/bin/legbench}
work=$(mktemp -d /tmp/legbench-disturbed.XXXXXX)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT

export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$PWD/bench/telemetry/cyclonedds-loopback.xml}
if [ "$hog" = 1 ]; then
  # One CPU-bound process at normal priority, as a build or a second tool would be.
  sha256sum /dev/zero >/dev/null & pids+=($!)
fi
if [ "$browser" = 1 ]; then
  "$legbench" dashboard --port 0 --port-file "$work/port" --runs "$work/runs" --quiet >"$work/dashboard.log" 2>&1 & pids+=($!)
  for _ in $(seq 100); do [ -s "$work/port" ] && break; sleep 0.1; done
  chromium --headless --no-sandbox --disable-gpu --user-data-dir="$work/chromium" \
    "http://127.0.0.1:$(cat "$work/port")/" >"$work/chromium.log" 2>&1 & pids+=($!)
  sleep 3  # the page loaded and subscribed before the first run
fi

leg_failed=0 stopped=0 timing_failed=0
for i in $(seq "$runs"); do
  out="$work/runs/$i"
  code=0
  # shellcheck disable=SC2086
  "$legbench" run "$scenario" $cycles --quiet --out "$out" >"$work/run-$i.log" 2>&1 || code=$?
  line=$(python3 - "$out" "$code" <<'EOF'
import glob, json, sys
out, code = sys.argv[1], sys.argv[2]
paths = glob.glob(out + "/*/summary.json")
if not paths:
    print(f"exit {code} no summary"); sys.exit()
s = json.load(open(paths[0]))
timing = {"wakeup_latency_p999", "overruns", "late_tpdos"}
failed = [c["name"] for c in s["verdict"]["checks"] if c.get("state", "passed" if c["passed"] else "failed") == "failed"]
leg = [n for n in failed if n not in timing]
host = [n for n in failed if n in timing]
late = next((c["measured"] for c in s["verdict"]["checks"] if c["name"] == "late_tpdos"), None)
p999 = s["loop"]["wakeup_latency"]["p999_us"] if "loop" in s else None
stop = (s.get("stop") or {}).get("reason", "")
print(f"exit {code} stop={stop or '-'} leg_failed={','.join(leg) or '-'} timing_failed={','.join(host) or '-'} "
      f"late_tpdos={late} wakeup_p999_us={p999}")
EOF
)
  echo "run $i: $line"
  case "$line" in *"leg_failed=-"*) ;; *) leg_failed=$((leg_failed + 1)) ;; esac
  case "$line" in *"stop=-"*) ;; *) stopped=$((stopped + 1)) ;; esac
  case "$line" in *"timing_failed=-"*) ;; *) timing_failed=$((timing_failed + 1)) ;; esac
done
echo "$runs runs of $scenario (hog $hog, browser $browser): $stopped stopped, $leg_failed with a leg check failed, $timing_failed with a timing check failed; load average $(cut -d' ' -f1-3 /proc/loadavg)"
[ "$leg_failed" = 0 ] && [ "$stopped" = 0 ]
