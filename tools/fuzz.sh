#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ (clang, ASan + UBSan, RelWithDebInfo) in a build dir of
# their own and runs each for SECONDS, one after the other; prints runs, corpus size and the
# finding (a crash/leak/timeout/oom file) per target. Exit status 1 if any target found something.
#
#   bash tools/fuzz.sh [SECONDS] [TARGET...]     SECONDS default 600; TARGET default all of fuzz/
#
# Environment: TABV_FUZZ_BUILD_DIR (default build-fuzz), TABV_JOBS (default 2), TABV_BUILD_LOCK (a
# file: the build step runs under `flock` on it, for machines whose cores are shared),
# TABV_FUZZ_NICE (default 19: the fuzzers run under `nice`).
# The seeds of fuzz/corpus/<target>/ are read, never written: what a run finds goes to
# <build>/fuzz/run/<target>/corpus (kept between runs) and findings to <build>/fuzz/run/<target>/.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${TABV_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
JOBS="${TABV_JOBS:-2}"
NICE="${TABV_FUZZ_NICE:-19}"
SECONDS_EACH="${1:-600}"
shift || true
ALL=(fuzz_graph fuzz_params fuzz_world fuzz_goals fuzz_trajectory)
TARGETS=("$@")
((${#TARGETS[@]})) || TARGETS=("${ALL[@]}")

if ! [[ "$SECONDS_EACH" =~ ^[0-9]+$ ]]; then
  echo "usage: $0 [SECONDS] [TARGET...]   (targets: ${ALL[*]})" >&2
  exit 2
fi
if ! command -v clang++ >/dev/null || ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a \
  >/dev/null 2>&1; then
  echo "fuzz: needs clang and libFuzzer (Debian: clang libclang-rt-dev; bash tools/setup.sh installs them)" >&2
  exit 2
fi

locked() {
  if [ -n "${TABV_BUILD_LOCK:-}" ]; then flock "$TABV_BUILD_LOCK" "$@"; else "$@"; fi
}
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  locked cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DTABV_FUZZ=ON -DTABV_BUILD_TESTS=OFF -DTABV_BUILD_BENCHMARKS=OFF
fi
locked cmake --build "$BUILD" -j"$JOBS" --target "${TARGETS[@]}"

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
summary=()
found=0
for t in "${TARGETS[@]}"; do
  run="$BUILD/fuzz/run/$t"
  mkdir -p "$run/corpus"
  cp "$ROOT/fuzz/params.yaml" "$run/"
  rm -f "$run"/crash-* "$run"/leak-* "$run"/timeout-* "$run"/oom-* "$run"/slow-unit-*
  echo "fuzz: $t for $SECONDS_EACH s (log: $run/log)"
  status=0
  (cd "$run" && nice -n "$NICE" "$BUILD/bin/$t" -max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$run/" corpus "$ROOT/fuzz/corpus/$t") >"$run/log" 2>&1 || status=$?
  runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$run/log" | tail -1 || true)"
  corpus="$( (grep -o 'corp: [0-9]*/[0-9]*[a-zA-Z]*' "$run/log" || true) | tail -1 | sed 's/corp: //')"
  finding="$(ls "$run"/crash-* "$run"/leak-* "$run"/timeout-* "$run"/oom-* 2>/dev/null | head -1 || true)"
  if [ "$status" -ne 0 ] || [ -n "$finding" ]; then
    found=1
    result="FINDING (exit $status) ${finding:-see log}"
  else
    result="0 crashes"
  fi
  summary+=("$(printf '%-16s runs %-10s corpus %-14s %s' "$t" "${runs:-?}" "${corpus:-?}" "$result")")
  echo "  ${summary[-1]}"
done
echo "fuzz: $SECONDS_EACH s each"
printf '  %s\n' "${summary[@]}"
exit "$found"
