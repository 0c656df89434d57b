#!/usr/bin/env bash
# Build the libFuzzer targets (fuzz/fuzz_*.cpp, every one found) with clang++,
# -O1, AddressSanitizer and UndefinedBehaviorSanitizer, replay each target's
# saved regression inputs (fuzz/regressions/<target>/) and fuzz each target in
# turn, starting from its seed corpus (fuzz/corpus/<target>/).
#
#   scripts/fuzz.sh [--time SECONDS | --runs N] [--build-only | --no-configure] [TARGET ...]
#
#   --time S        fuzz each target for S seconds (default 10)
#   --runs N        fuzz each target for N executions instead
#   --build-only    configure and build, do not run
#   --no-configure  use the build directory as it is configured (scripts/test.sh's
#                   sanitizer build, configured with MODYN_BUILD_FUZZ=ON and clang)
#   TARGET        only these targets (default: every fuzz/fuzz_*.cpp)
#
# Environment:
#   MODYN_FUZZ_BUILD_DIR=dir  build directory (default build-fuzz)
#   MODYN_JOBS=N              parallel build jobs (default 2)
#
# New inputs found while fuzzing go to <build>/corpus/<target>/ (the seed
# corpus in the repository is only read); a crash, leak, sanitizer report,
# timeout or out-of-memory input is written to <build>/artifacts/<target>/ and
# fails the script. Each run ends with a line "fuzz: <target>: N runs in S s
# (E exec/s)".
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
BUILD="${MODYN_FUZZ_BUILD_DIR:-build-fuzz}"
JOBS="${MODYN_JOBS:-2}"
TIME=10
RUNS=""
BUILD_ONLY=0
CONFIGURE=1
TARGETS=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --time) TIME="$2"; shift 2 ;;
    --runs) RUNS="$2"; shift 2 ;;
    --build-only) BUILD_ONLY=1; shift ;;
    --no-configure) CONFIGURE=0; shift ;;
    -h|--help) sed -n '2,23p' "${BASH_SOURCE[0]}"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) TARGETS+=("$1"); shift ;;
  esac
done
if [[ ${#TARGETS[@]} -eq 0 ]]; then
  for src in fuzz/fuzz_*.cpp; do
    TARGETS+=("$(basename "$src" .cpp)")
  done
fi
for t in "${TARGETS[@]}"; do
  if [[ ! -f "fuzz/$t.cpp" ]]; then
    echo "fuzz.sh: no fuzz/$t.cpp" >&2
    exit 2
  fi
done

# The library is instrumented too (MODYN_BUILD_FUZZ adds coverage and the
# sanitizers to everything); nothing else is built (the tool's directory is
# configured for its parsers library, which the JSON targets link). -O1: about twice the
# executions per second of -O0, and line numbers stay usable.
if [[ $CONFIGURE == 1 ]]; then
  mkdir -p "$BUILD"
  cmake -S . -B "$BUILD" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DMODYN_BUILD_FUZZ=ON -DMODYN_BUILD_TESTS=OFF \
    -DMODYN_BUILD_TOOLS=ON -DMODYN_BUILD_EXAMPLES=OFF -DMODYN_BUILD_BENCH=OFF \
    -DMODYN_BUILD_PYTHON=OFF > "$BUILD/configure.log" || { cat "$BUILD/configure.log"; exit 1; }
elif [[ ! -f "$BUILD/build.ninja" ]]; then
  echo "fuzz.sh: --no-configure, but $BUILD is not a configured build directory" >&2
  exit 2
fi
cmake --build "$BUILD" -j "$JOBS" --target "${TARGETS[@]}"
[[ $BUILD_ONLY == 1 ]] && exit 0

# Largest input libFuzzer makes: above the largest seed (3.8 KB), small enough
# that every execution stays cheap.
MAX_LEN=4096

export ASAN_OPTIONS="halt_on_error=1:abort_on_error=0:detect_leaks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
for t in "${TARGETS[@]}"; do
  exe="$BUILD/fuzz/$t"
  work="$BUILD/corpus/$t"
  artifacts="$BUILD/artifacts/$t"
  mkdir -p "$work" "$artifacts"
  # MODYN_FUZZ_SEED (default 0: libFuzzer picks one): a fixed seed with --runs
  # makes a run repeatable, as CI's smoke run is.
  common=(-max_len="$MAX_LEN" -timeout=10 -rss_limit_mb=2048 -artifact_prefix="$artifacts/"
          -seed="${MODYN_FUZZ_SEED:-0}")
  dict="fuzz/dict/${t#fuzz_}.dict"
  [[ -f "$dict" ]] && common+=(-dict="$dict")

  # Inputs that once failed: each must now run cleanly.
  if compgen -G "fuzz/regressions/$t/*" > /dev/null; then
    echo "fuzz: $t: replaying $(ls "fuzz/regressions/$t" | wc -l) regression inputs"
    "$exe" "${common[@]}" fuzz/regressions/"$t"/* > "$BUILD/$t.regressions.log" 2>&1 ||
      { cat "$BUILD/$t.regressions.log"; echo "fuzz: $t: a regression input fails" >&2; exit 1; }
  fi

  seeds=()
  [[ -d "fuzz/corpus/$t" ]] && seeds=("fuzz/corpus/$t")
  if [[ -n "$RUNS" ]]; then
    limit=(-runs="$RUNS")
  else
    limit=(-max_total_time="$TIME")
  fi
  log="$BUILD/$t.log"
  start=$(date +%s.%N)
  if ! "$exe" "${common[@]}" "${limit[@]}" -print_final_stats=1 "$work" "${seeds[@]}" > "$log" 2>&1; then
    tail -n 60 "$log"
    echo "fuzz: $t: FAILED (input saved in $artifacts/; full log $log)" >&2
    exit 1
  fi
  end=$(date +%s.%N)
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 || true)
  printf 'fuzz: %s: %s runs in %.0f s (%s exec/s), %s, corpus %s files\n' "$t" "$runs" \
    "$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')" "$rate" "${cov:-cov: ?}" "$(ls "$work" | wc -l)"
done
