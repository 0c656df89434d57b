#!/usr/bin/env bash
# Style checks run by scripts/test.sh: clang-format 14 (.clang-format) and
# clang-tidy 14 (.clang-tidy).
#
#   scripts/check_style.sh [--all] [--write-tidy-baseline]
#
# By default each looks only at what changed since its baseline commit
# (committed, staged, unstaged and new files): clang-format since the commit in
# scripts/style-baseline (most files of that commit predate the checks),
# clang-tidy since the commit in scripts/tidy-baseline (at which every
# translation unit was analysed and found clean; all of them take about 12
# CPU-minutes). clang-format: every changed .cpp/.hpp must be formatted.
# clang-tidy: the changed .cpp files of src/ and tools/ and those that directly include a
# changed header of include/, src/ or tools/ are analysed; a finding not listed
# in scripts/clang-tidy-baseline.txt fails (findings are matched by file, check
# and message, not line).
#   --all                  every file instead of the changed ones
#   --write-tidy-baseline  analyse every file and record its findings as the baseline
#
# Environment: MODYN_JOBS=N (default 2) parallel clang-tidy processes;
# MODYN_TIDY=0 skips clang-tidy; MODYN_TIDY_BUILD_DIR=dir (default build-tidy)
# for the compile database.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
JOBS="${MODYN_JOBS:-2}"
TIDY_BUILD="${MODYN_TIDY_BUILD_DIR:-build-tidy}"
ALL=0
WRITE=0
for arg in "$@"; do
  case "$arg" in
    --all) ALL=1 ;;
    --write-tidy-baseline) ALL=1; WRITE=1 ;;
    *) echo "check_style.sh: unknown argument $arg" >&2; exit 2 ;;
  esac
done

for tool in clang-format clang-tidy; do
  if ! "$tool" --version | grep -q 'version 14\.'; then
    echo "check_style.sh: $tool 14 is needed ($($tool --version | grep version))" >&2
    exit 1
  fi
done

# The commit recorded in $1 (a scripts/ file), which must be in this clone.
baseOf() {
  local base
  base="$(grep -v '^#' "$1" | head -1)"
  if ! git cat-file -e "$base^{commit}" 2>/dev/null; then
    echo "check_style.sh: baseline commit $base ($1) is not in this clone" \
      "(a shallow clone?); fetch the history or run with --all" >&2
    return 1
  fi
  echo "$base"
}
# The files changed since commit $1, including new files.
changedSince() {
  { git diff --name-only --diff-filter=d "$1" --; git ls-files --others --exclude-standard; } | sort -u
}
if [[ $ALL == 1 ]]; then
  mapfile -t changed < <(git ls-files)
  tidy_changed=("${changed[@]}")
else
  format_base="$(baseOf scripts/style-baseline)"
  tidy_base="$(baseOf scripts/tidy-baseline)"
  mapfile -t changed < <(changedSince "$format_base")
  mapfile -t tidy_changed < <(changedSince "$tidy_base")
fi
sources=()
for f in "${changed[@]}"; do
  [[ -f "$f" && "$f" =~ \.(cpp|hpp)$ ]] && sources+=("$f")
done

# clang-format.
unformatted=()
for f in "${sources[@]}"; do
  clang-format --dry-run -Werror "$f" > /dev/null 2>&1 || unformatted+=("$f")
done
if [[ ${#unformatted[@]} -gt 0 ]]; then
  echo "clang-format: not formatted (run clang-format -i on them):" >&2
  printf '  %s\n' "${unformatted[@]}" >&2
  for f in "${unformatted[@]}"; do
    diff -u "$f" <(clang-format "$f") | head -n 40 >&2 || true
  done
  exit 1
fi
echo "clang-format: ${#sources[@]} changed files formatted"

if [[ "${MODYN_TIDY:-1}" == "0" ]]; then
  echo "clang-tidy: skipped (MODYN_TIDY=0)"
  exit 0
fi

# clang-tidy: the translation units to analyse.
units=()
if [[ $ALL == 1 ]]; then
  mapfile -t units < <(git ls-files 'src/*.cpp' 'tools/*.cpp')
else
  for f in "${tidy_changed[@]}"; do
    [[ -f "$f" ]] || continue
    if [[ "$f" =~ ^(src|tools)/.*\.cpp$ ]]; then
      units+=("$f")
    elif [[ "$f" =~ ^(include|src|tools)/.*\.hpp$ ]]; then
      # Included as "modyn/x.hpp" from include/, by its own name within src/ and tools/.
      name="${f#include/}"
      [[ "$f" == include/* ]] || name="$(basename "$f")"
      mapfile -t -O "${#units[@]}" units < <(git grep -l -F "$name\"" -- 'src/*.cpp' 'tools/*.cpp' || true)
    fi
  done
fi
if [[ ${#units[@]} -eq 0 ]]; then
  echo "clang-tidy: no changed translation unit in src/ or tools/"
  exit 0
fi
mapfile -t units < <(printf '%s\n' "${units[@]}" | sort -u)

# A compile database without precompiled headers (clang cannot read GCC's), for
# the library and the tool only: configuring takes seconds and builds nothing.
mkdir -p "$TIDY_BUILD"
cmake -S . -B "$TIDY_BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_DISABLE_PRECOMPILE_HEADERS=ON \
  -DMODYN_BUILD_TESTS=OFF -DMODYN_BUILD_EXAMPLES=OFF -DMODYN_BUILD_BENCH=OFF \
  -DMODYN_BUILD_PYTHON=OFF > "$TIDY_BUILD/configure.log" || { cat "$TIDY_BUILD/configure.log"; exit 1; }
args=(-p "$TIDY_BUILD" -j "$JOBS")
[[ $WRITE == 1 ]] && args+=(--write-baseline)
echo "clang-tidy: ${#units[@]} translation units, $JOBS at a time"
python3 scripts/clang_tidy_check.py "${args[@]}" "${units[@]}"
