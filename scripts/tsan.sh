#!/usr/bin/env bash
# Build the library and tests/test_threads.cpp with ThreadSanitizer (-O1 -g1)
# and run that test: several threads share one Model, each with its own Data,
# and must neither race nor differ from a single-threaded run.
#
#   scripts/tsan.sh
#
# Environment: MODYN_TSAN_BUILD_DIR=dir (default build-tsan), MODYN_JOBS=N (default 2).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
BUILD="${MODYN_TSAN_BUILD_DIR:-build-tsan}"
JOBS="${MODYN_JOBS:-2}"

mkdir -p "$BUILD"
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_CXX_FLAGS="-fsanitize=thread" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=thread" \
  -DMODYN_BUILD_TOOLS=OFF -DMODYN_BUILD_EXAMPLES=OFF -DMODYN_BUILD_BENCH=OFF \
  -DMODYN_BUILD_PYTHON=OFF > "$BUILD/configure.log" || { cat "$BUILD/configure.log"; exit 1; }
cmake --build "$BUILD" -j "$JOBS" --target test_threads
# halt_on_error: the first race report fails the run.
TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1" "$BUILD/tests/test_threads"
echo "tsan: test_threads passed under ThreadSanitizer"
