#!/usr/bin/env bash
# Set up; check formatting and clang-tidy on what changed (scripts/check_style.sh);
# build everything (Release, -O3) and run the whole test suite; then prove
# find_package(modyn) works from an install prefix; then build and run the tests
# again under AddressSanitizer + UndefinedBehaviorSanitizer (clang), and run each
# fuzz target of that same build for a few thousand inputs (scripts/fuzz.sh).
#
# Environment:
#   MODYN_JOBS=N           parallel build and test jobs (default 2)
#   MODYN_STYLE=0          skip the style checks
#   MODYN_TIDY=0           skip clang-tidy (it analyses the files changed since scripts/tidy-baseline)
#   MODYN_SANITIZE_PASS=0  skip the sanitizer pass (and the fuzz smoke run, built there)
#   MODYN_FUZZ_RUNS=N      executions per fuzz target, seed 1 (default 2000; 0 skips)
#   MODYN_BUILD_DIR=dir    Release build directory (default build)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
JOBS="${MODYN_JOBS:-2}"
BUILD="${MODYN_BUILD_DIR:-build}"
ASAN_BUILD="${BUILD}-asan"
START=$SECONDS

phase() { echo; echo "=== [$((SECONDS - START)) s] $*"; }

phase "setup"
bash scripts/setup.sh

# ccache (installed by setup.sh) makes a rebuild on the same machine cheap; paths
# are hashed relative to the checkout, so another clone of the same tree hits
# too. Precompiled headers need the two sloppiness settings to be cached.
if command -v ccache > /dev/null && [[ -z "${CMAKE_CXX_COMPILER_LAUNCHER:-}" ]]; then
  export CMAKE_CXX_COMPILER_LAUNCHER=ccache CCACHE_BASEDIR="$ROOT" CCACHE_SLOPPINESS=pch_defines,time_macros
fi

if [[ ! -d ../shared/robots ]]; then
  echo "test.sh: ../shared/robots not found beside the repository ($ROOT/../shared)" >&2
  exit 1
fi

if [[ "${MODYN_STYLE:-1}" != "0" ]]; then
  phase "style: clang-format and clang-tidy on the files changed since their baselines"
  MODYN_TIDY="${MODYN_TIDY:-1}" bash scripts/check_style.sh
fi

# MODYN_REQUIRE_ALL: a missing optional dependency (KDL, MuJoCo, pybind11,
# Google Benchmark) fails here instead of silently building less.
phase "configure Release in $BUILD"
# Unity batches (CMAKE_UNITY_BUILD): eight library files compile in about a
# third of the time they take one by one (the Eigen kernels they share are
# instantiated once); off by default, where editing one file should rebuild one.
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DMODYN_NATIVE=OFF -DMODYN_REQUIRE_ALL=ON \
  -DCMAKE_UNITY_BUILD=ON
phase "build"
cmake --build "$BUILD" -j "$JOBS"
phase "test (Release)"
ctest --test-dir "$BUILD" --output-on-failure -j "$JOBS"

phase "install and build the find_package(modyn) consumer"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
cmake --install "$BUILD" --prefix "$TMP/prefix" > "$TMP/install.log"
cmake -S tests/consumer -B "$TMP/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$TMP/prefix"
cmake --build "$TMP/consumer" -j "$JOBS"
"$TMP/consumer/modyn_consumer"
# The installed command-line tool finds the installed library on its own.
"$TMP/prefix/bin/modyn" --version
"$TMP/prefix/bin/modyn" info ../shared/robots/ur5.urdf --json > "$TMP/ur5_info.json"
echo "installed modyn tool: ok"
# The installed Python module finds the installed library on its own too.
PYTHONPATH="$(echo "$TMP"/prefix/lib*/python3/dist-packages)" /usr/bin/python3 -c \
  "import modyn; m = modyn.load('../shared/robots/ur5.urdf').model; assert m.nv == 6; print('installed Python module: ok,', m)"

FUZZ_RUNS="${MODYN_FUZZ_RUNS:-2000}"
if [[ "${MODYN_SANITIZE_PASS:-1}" != "0" ]]; then
  # One clang build serves the sanitizer tests and the fuzz targets: the
  # library and the tests get AddressSanitizer, UndefinedBehaviorSanitizer and
  # libFuzzer's coverage instrumentation (fuzzer-no-link), the fuzz targets link
  # libFuzzer. clang compiles these files in about 60 % of GCC's time.
  # -O1 -g1 without NDEBUG: line numbers in the reports, and Eigen's own
  # assertions (index bounds, sizes) switched on as a third checker. No Python
  # module there: an instrumented extension needs the ASan runtime preloaded
  # into python3.
  phase "configure ASan+UBSan (clang, -O1 -g1, assertions on, fuzz targets) in $ASAN_BUILD"
  # A directory configured by an earlier test.sh with GCC starts again.
  if [[ -f "$ASAN_BUILD/CMakeCache.txt" ]] &&
     ! grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang++' "$ASAN_BUILD/CMakeCache.txt"; then
    rm -rf "$ASAN_BUILD"
  fi
  cmake -S . -B "$ASAN_BUILD" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DMODYN_SANITIZE=ON -DMODYN_BUILD_FUZZ=ON \
    -DMODYN_BUILD_BENCH=OFF -DMODYN_BUILD_PYTHON=OFF -DMODYN_REQUIRE_ALL=ON -DCMAKE_UNITY_BUILD=ON
  phase "build (sanitizers)"
  cmake --build "$ASAN_BUILD" -j "$JOBS"
  phase "test (sanitizers)"
  # Not repeated here: the browser tests of modyn view pages and the C
  # compiles of modyn codegen's output on every robot. Their time is
  # Chromium's and the C compiler's, neither instrumented; the instrumented
  # code they drive (the viewer scene, the generator) is run here by
  # test_viewer and test_codegen, and view_errors still runs.
  ASAN_OPTIONS="halt_on_error=1:abort_on_error=0:detect_stack_use_after_return=1" \
  LSAN_OPTIONS="suppressions=$ROOT/scripts/lsan-suppressions.txt:print_suppressions=0" \
  UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1" \
    ctest --test-dir "$ASAN_BUILD" --output-on-failure -j "$JOBS" \
      -E '^cli_view_(ur5|panda|solo12|palletizer|stewart|modular|points)$|^cli_codegen_robot_'

  # A repeatable smoke run of every fuzz target: a fixed seed and a fixed number
  # of executions from the seed corpus (MODYN_FUZZ_RUNS=0 skips it). Campaigns are
  # scripts/fuzz.sh --time S or --runs N with a random seed.
  if [[ "$FUZZ_RUNS" != "0" ]]; then
    phase "fuzz: every fuzz/fuzz_*.cpp target for $FUZZ_RUNS runs (seed 1), after its regression inputs"
    MODYN_JOBS="$JOBS" MODYN_FUZZ_SEED=1 MODYN_FUZZ_BUILD_DIR="$ASAN_BUILD" \
      bash scripts/fuzz.sh --no-configure --runs "$FUZZ_RUNS"
  fi
fi

phase "all passed in $((SECONDS - START)) s"
