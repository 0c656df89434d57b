#!/usr/bin/env bash
# Set up, build the 6-axis demonstration (examples/demo_6axis.cpp) and run it.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
BUILD="${MODYN_BUILD_DIR:-build}"
bash scripts/setup.sh
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$BUILD" -j "${MODYN_JOBS:-2}" --target demo_6axis
"$BUILD/examples/demo_6axis"
