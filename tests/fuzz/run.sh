#!/usr/bin/env bash
# Runs every fuzz harness of tests/fuzz on a copy of its seed corpus (the repository is not
# modified) under AddressSanitizer + UBSan (leaks included), and fails on any crash, leak,
# sanitizer report, timeout (a hang) or out-of-memory.
#   bash tests/fuzz/run.sh [seconds-per-harness] [harness...]
# seconds: default 30 (what `bash bootstrap.sh test` runs). Environment:
#   WG_FUZZ_JOBS     harnesses run at once (default: 2, or 1 on a one-core machine)
#   WG_FUZZ_WORK     scratch folder (default: a new one under ${TMPDIR:-/tmp}); kept on failure
#   WG_FUZZ_BUILD    build folder (default build-fuzz)
# Findings: the input that failed is written to <work>/artifacts/<harness>-crash-... (or
# leak-, timeout-, oom-); reproduce with build-fuzz/tests/fuzz/fuzz_<harness> <that file>.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"

secs=${1:-30}
shift || true
case "$secs" in ''|*[!0-9]*) echo "run.sh: seconds must be a whole number, got '$secs'" >&2; exit 2 ;; esac
all=(op4 csv op4_lua csv_lua branch_json branch_csv rbf rom_json rom_csv data)
if [ $# -gt 0 ]; then harnesses=("$@"); else harnesses=("${all[@]}"); fi
for h in "${harnesses[@]}"; do
  [ -d "tests/fuzz/corpus/$h" ] || { echo "run.sh: no harness '$h' (known: ${all[*]})" >&2; exit 2; }
done

ncpu=$(nproc 2>/dev/null || echo 2)
jobs=${WG_FUZZ_JOBS:-$(( ncpu >= 2 ? 2 : 1 ))}
build=${WG_FUZZ_BUILD:-build-fuzz}
work=${WG_FUZZ_WORK:-$(mktemp -d "${TMPDIR:-/tmp}/wagner-fuzz.XXXXXX")}
mkdir -p "$work/artifacts" "$work/tmp"

echo "== fuzz: building $build (clang, libFuzzer, ASan + UBSan) =="
CC=clang cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWG_FUZZ=ON -DWG_SANITIZE=ON \
  -DWG_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" --target wg_fuzz -j"$ncpu" >"$work/build.log" 2>&1 || {
  tail -40 "$work/build.log" >&2; echo "run.sh: the fuzz build failed (log: $work/build.log)" >&2; exit 1; }

# one harness: corpus copy, run, a line "<harness> <executions> <result>" in <work>/<harness>.result
run_one() {
  local h=$1 dir="$work/corpus/$h" log="$work/$h.log"
  mkdir -p "$dir"
  cp tests/fuzz/corpus/"$h"/* "$dir"/
  local dict=""
  case "$h" in
    branch_json|rbf|rom_json) dict=json ;;
    op4|op4_lua) dict=op4 ;;
    csv|csv_lua|rom_csv|branch_csv) dict=csv ;;
    data) dict=lua ;;
  esac
  local rc=0
  # TMPDIR: the harness's scratch file, left behind when the harness dies, goes with the work
  (cd "$work" && TMPDIR="$work/tmp" ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0 \
     UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
     "$root/$build/tests/fuzz/fuzz_$h" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 \
       -dict="$root/tests/fuzz/dict/$dict.dict" -print_final_stats=1 -artifact_prefix="$work/artifacts/$h-" "$dir" >"$log" 2>&1) || rc=$?
  local execs
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  local what=ok
  if [ $rc -ne 0 ]; then
    what="FAILED(rc=$rc:$(grep -m1 -oE 'ERROR: (libFuzzer|AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer)[^(]*' "$log" | tr ' ' '_' || true))"
    # UBSan reports read "runtime error:", without an "ERROR:" line
    if grep -q 'runtime error:' "$log"; then what="$what,ubsan"; fi
  fi
  # Lua harnesses: refusals, and those naming no function (reported, not a failure)
  local ref
  ref=$(sed -n 's/^fuzz_lua([a-z_0-9]*): refusals \([0-9]*\), naming no function \([0-9]*\)$/\1\/\2/p' "$log" | tail -1)
  grep '^fuzz_lua([a-z_0-9]*): unnamed' "$log" >"$work/$h.unnamed" || true
  echo "$h ${execs:-?} ${ref:--} $what" >"$work/$h.result"
  echo "fuzz: $h: ${execs:-?} executions in ${secs} s: $what"
}

echo "== fuzz: ${#harnesses[@]} harnesses, ${secs} s each, $jobs at a time (work: $work) =="
running=0
for h in "${harnesses[@]}"; do
  run_one "$h" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then wait -n || true; running=$((running - 1)); fi
done
wait

failed=0
printf '%-12s %12s %22s  %s\n' harness executions 'refused/naming-none' result
for h in "${harnesses[@]}"; do
  read -r name execs ref what <"$work/$h.result"
  printf '%-12s %12s %22s  %s\n' "$name" "$execs" "$ref" "$what"
  [ "$what" = ok ] || failed=$((failed + 1))
done
if cat "$work"/*.unnamed 2>/dev/null | grep -q .; then
  echo "fuzz: refusals whose message names no function (issue 13, point 5; not failures here):"
  cat "$work"/*.unnamed | cut -c1-300
fi
if [ "$failed" -gt 0 ]; then
  echo "fuzz: $failed harness(es) found something: logs and inputs in $work (artifacts/)" >&2
  exit 1
fi
echo "fuzz: no crash, leak, sanitizer report, hang or out-of-memory"
[ -n "${WG_FUZZ_WORK:-}" ] || rm -rf "$work"
