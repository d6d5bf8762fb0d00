#!/usr/bin/env bash
# Builds and runs the libFuzzer targets of tests/fuzz (see docs/testing.md, "Fuzzing").
#
#   fuzz.sh build FUZZ_BUILD_DIR [CMAKE_ARGS...]      configure (clang-14) and build every target
#   fuzz.sh list FUZZ_BUILD_DIR                       the targets' names
#   fuzz.sh check FUZZ_BUILD_DIR TARGET OUT_DIR RUNS  the CI run: the seed corpus, then RUNS inputs with a
#                                                     fixed seed (deterministic); fresh OUT_DIR/TARGET each time
#   fuzz.sh long FUZZ_BUILD_DIR TARGET OUT_DIR SECONDS
#                                                     the long run: new inputs into OUT_DIR/TARGET/corpus (kept
#                                                     between runs), crashes into OUT_DIR/TARGET/crashes
#
# A failure (crash, sanitizer report, leak, an input slower than the timeout, more memory than the limit)
# exits 1 and names the reproducer and the command that replays it.
set -euo pipefail

here=$(cd "$(dirname "$(readlink -f "${BASH_SOURCE[0]}")")" && pwd)
# The limits an input must stay within (the issue's: 1 s, 256 MB). The CI run allows 10 s per input: on
# a loaded 2-core machine a sanitized parse can be slowed a hundredfold, and a real hang never ends.
# 256 MB is the limit of one allocation (malloc_limit_mb); the process' RSS may reach 512 MB in the CI
# run and 2 GB in the long run, since ASan and libFuzzer hold memory of their own, more the longer they
# run: scenario_yaml's RSS grew to 258 MB in 86000 inputs with 25 MB live on the heap (and 408 MB in
# 246000), while its largest input alone takes 48 MB.
malloc_limit_mb=256
check_rss_limit_mb=512
long_rss_limit_mb=2048
long_timeout_s=1
check_timeout_s=10
# A smaller ASan quarantine than the default 256 MB: less of the RSS limit taken by freed memory.
export ASAN_OPTIONS="quarantine_size_mb=32:detect_leaks=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"

say() { printf 'fuzz: %s\n' "$*" >&2; }
usage() { sed -n '2,13p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2; exit 2; }

build() {
  local dir=$1
  shift
  local compiler
  compiler=$(command -v clang++-14 || command -v clang++ || true)
  if [[ -z "$compiler" ]]; then
    say "no clang++-14: install clang-14 and libclang-rt-14-dev (./legbench test installs them)"
    exit 3
  fi
  # Configured every time (a second or two), so that the arguments of this call are the ones in force.
  cmake -S "$here" -B "$dir" -G Ninja -DCMAKE_CXX_COMPILER="$compiler" "$@" >/dev/null
  cmake --build "$dir" -j "$(nproc 2>/dev/null || echo 2)" >&2
}

targets() { find "$1/bin" -maxdepth 1 -name '*_fuzz' -printf '%f\n' 2>/dev/null | sed 's/_fuzz$//' | sort; }

run() {
  local mode=$1 dir=$2 target=$3 out=$4 bound=$5
  local binary="$dir/bin/${target}_fuzz"
  [[ -x "$binary" ]] || { say "no target '$target' in $dir/bin (targets: $(targets "$dir" | tr '\n' ' '))"; exit 2; }
  local work="$out/$target"
  local args=(-malloc_limit_mb="$malloc_limit_mb" -print_final_stats=1)
  [[ -f "$here/dict/$target.dict" ]] && args+=(-dict="$here/dict/$target.dict")
  if [[ "$mode" == check ]]; then
    rm -rf "$work"
    args+=(-timeout="$check_timeout_s" -rss_limit_mb="$check_rss_limit_mb" -seed=1 -runs="$bound")
  else
    args+=(-timeout="$long_timeout_s" -rss_limit_mb="$long_rss_limit_mb" -max_total_time="$bound")
  fi
  mkdir -p "$work/corpus" "$work/crashes"
  args+=(-artifact_prefix="$work/crashes/")
  local status=0
  # New inputs go into the first folder; the seeds in the repository are only read.
  "$binary" "${args[@]}" "$work/corpus" "$here/corpus/$target" 2>"$work/log" || status=$?
  if [[ $status -ne 0 ]]; then
    cat "$work/log" >&2
    local reproducer
    reproducer=$(find "$work/crashes" -type f -printf '%T@ %p\n' | sort -n | tail -1 | cut -d' ' -f2-)
    say "FAILED: $target (exit $status); reproducer: ${reproducer:-none written}"
    [[ -n "$reproducer" ]] && say "replay it with: $binary $reproducer"
    exit 1
  fi
  grep -E '^#[0-9]+[[:space:]]+DONE|^stat::' "$work/log" >&2 || true
}

[[ $# -ge 2 ]] || usage
command=$1
shift
case "$command" in
  build) build "$@" ;;
  list) targets "$1" ;;
  check | long) [[ $# -eq 4 ]] || usage; run "$command" "$@" ;;
  *) usage ;;
esac
