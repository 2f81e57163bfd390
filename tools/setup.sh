#!/usr/bin/env bash
# Sets up a Debian 12 machine for tabv and builds it; then optionally runs the demo or the tests.
#
#   bash tools/setup.sh          install what is missing, configure, build
#   bash tools/setup.sh demo     ... then run the navigation demo (config/navigation.yaml) and write its report
#   bash tools/setup.sh test     ... then run the test suite (what CI runs, navigation tests included)
#
# Idempotent: packages are installed (and `apt-get update` run) only when one is missing; the build is
# incremental, so a second run does no needless work.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${TABV_BUILD_DIR:-$ROOT/build}"
JOBS="${TABV_JOBS:-2}"
ACTION="${1:-build}"

# The Debian packages of ../shared/design/ARCHITECTURE.md (the toolchain included).
PACKAGES=(
  build-essential cmake git pkg-config
  cyclonedds-dev cyclonedds-tools
  libeigen3-dev libpcl-dev liboctomap-dev libdynamicedt3d-dev
  libceres-dev libmujoco-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev nlohmann-json3-dev
  chromium  # test side: renders the navigation report headless (tests/test_report.cpp)
  clang libclang-rt-dev  # test side: libFuzzer + ASan/UBSan runtimes for tools/fuzz.sh
)

# Test side: Node and npm for the independent MCAP reader (@mcap/core, tests/test_bag.cpp). This
# machine kind ships Node 20 with npm; Debian's packages only where there are none.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  PACKAGES+=(nodejs npm)
fi

case "$ACTION" in
  build|demo|test) ;;
  *) echo "usage: $0 [build|demo|test]" >&2; exit 2 ;;
esac

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q "${missing[@]}"
fi

if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$BUILD" -j"$JOBS"

# The test side's npm packages, into the build folder (never committed): the independent MCAP
# reader of the bag tests (@mcap/core) and, to check the Foxglove channels against Foxglove's own
# JSON Schemas, @foxglove/schemas with the validator ajv. Without the registry the tests that need
# them are skipped with a message saying so.
NPM_PACKAGES=("@mcap/core@2.2.2" "@foxglove/schemas@2.1.0" "ajv@8.20.0")
npm_missing=()
for spec in "${NPM_PACKAGES[@]}"; do
  name="${spec%@*}"
  version="${spec##*@}"
  if [ ! -f "$BUILD/npm/node_modules/$name/package.json" ] ||
     ! grep -q "\"version\": \"$version\"" "$BUILD/npm/node_modules/$name/package.json"; then
    npm_missing+=("$spec")
  fi
done
if ((${#npm_missing[@]})); then
  mkdir -p "$BUILD/npm"
  if ! npm install --prefix "$BUILD/npm" --no-audit --no-fund --loglevel=error "${npm_missing[@]}"; then
    echo "setup: npm could not install ${npm_missing[*]}: the MCAP reader and Foxglove schema checks of the bag tests will be skipped" >&2
  fi
fi

case "$ACTION" in
  demo)
    # Autonomous navigation in an unknown forest: sim, mapping, planner, mission, NMPC and INDI.
    # Seed 1 (the world and every component's noise): other seeds fail more often than a user
    # wants to see first; `tabv bench navigation` gives the success rate over many (README).
    exec "$BUILD/bin/tabv" run "$ROOT/config/navigation.yaml" --seed 1 --json "$BUILD/navigation.json" \
      --report "$BUILD/navigation_report.html"
    ;;
  test)
    exec ctest --test-dir "$BUILD" -j"$JOBS" --output-on-failure
    ;;
esac
