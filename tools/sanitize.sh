#!/usr/bin/env bash
# Builds the project with a sanitizer in a build dir of its own and runs tests under it (issue 16):
#
#   bash tools/sanitize.sh asan [CTEST_ARGS...]   ASan + UBSan; default: the whole suite
#   bash tools/sanitize.sh tsan [CTEST_ARGS...]   TSan; default: -L 'runtime|tools|graph'
#
# A sanitizer report fails the test it happens in (halt_on_error), so the ctest summary is the
# result. Environment: TABV_SANITIZE_BUILD_DIR (default build-asan / build-tsan), TABV_JOBS
# (default 2), TABV_BUILD_LOCK (a file: the build runs under `flock` on it, for shared machines),
# TABV_PARTS (default: all; e.g. "model;sim" to instrument a few parts only).
# Benchmarks are not built (their timings mean nothing under a sanitizer). TSan reads
# tools/tsan.supp: races inside uninstrumented libraries (Cyclone DDS's own atomics), each
# suppression with its reason.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
KIND="${1:-}"
shift || true
case "$KIND" in
  asan) FLAG=address; DEFAULT_ARGS=() ;;
  tsan) FLAG=thread; DEFAULT_ARGS=(-L 'runtime|tools|graph') ;;
  *) echo "usage: $0 asan|tsan [CTEST_ARGS...]" >&2; exit 2 ;;
esac
BUILD="${TABV_SANITIZE_BUILD_DIR:-$ROOT/build-$KIND}"
JOBS="${TABV_JOBS:-2}"
ARGS=("$@")
((${#ARGS[@]})) || ARGS=("${DEFAULT_ARGS[@]}")

locked() {
  if [ -n "${TABV_BUILD_LOCK:-}" ]; then flock "$TABV_BUILD_LOCK" "$@"; else "$@"; fi
}
PARTS=()
[ -n "${TABV_PARTS:-}" ] && PARTS=("-DTABV_PARTS=$TABV_PARTS")
locked cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTABV_SANITIZE="$FLAG" \
  -DTABV_BUILD_BENCHMARKS=OFF "${PARTS[@]}" >/dev/null
locked cmake --build "$BUILD" -j "$JOBS"

export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=1:detect_stack_use_after_return=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$ROOT/tools/tsan.supp"
ctest --test-dir "$BUILD" -j "$JOBS" --output-on-failure --timeout 1800 "${ARGS[@]}"
