#!/usr/bin/env python3
"""Check that modyn's includes follow the pipeline, one way:

    base (math, errors) -> joint -> describe (model/) -> layout (Model, Data)
    -> closure -> compile -> evaluate (algorithms/) -> facade (Manipulator)
    -> use (io, ik, codegen; then modular, analysis, calibration; then design) -> umbrella (modyn.hpp) -> applications

A file may include files of its own layer or of a lower one; two packages of
the same rank (io and ik) may not include each other. Applications (tools/,
python/, examples/, bench/, fuzz/) may include public headers (include/modyn/)
only, never the library's private headers under src/; tests/ may (white-box
tests of the joint layer and the kernels).
docs/architecture.md explains the layers. Exit status 1 lists every violation.
"""
import os
import re
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))

# (rank, package, patterns); the first matching pattern wins, so specific
# files come before their folder.
LAYERS = [
    (0, "base", [r"include/modyn/errors\.hpp", r"src/errors\.cpp", r"include/modyn/math/", r"src/math/"]),
    (1, "joint", [r"include/modyn/joint/", r"src/joint/"]),
    (2, "describe", [r"include/modyn/model/", r"src/model/"]),
    (3, "layout", [r"include/modyn/compile/(model|data)\.hpp", r"src/compile/(model|data)\.cpp",
                   r"src/compile/model_joints\.hpp", r"src/compile/support_path\.hpp"]),
    (4, "closure", [r"src/closure/"]),
    (5, "compile", [r"include/modyn/compile/", r"src/compile/"]),
    (6, "evaluate", [r"include/modyn/algorithms/", r"src/algorithms/"]),
    (7, "facade", [r"include/modyn/manipulator\.hpp", r"src/manipulator\.cpp"]),
    (8, "io", [r"include/modyn/io/", r"src/io/"]),
    (8, "ik", [r"include/modyn/ik/", r"src/ik/"]),
    (8, "codegen", [r"include/modyn/codegen/", r"src/codegen/"]),
    (9, "modular", [r"include/modyn/modular/", r"src/modular/"]),
    (9, "analysis", [r"include/modyn/analysis/", r"src/analysis/"]),
    (9, "calibration", [r"include/modyn/calibration/", r"src/calibration/"]),
    (10, "design", [r"include/modyn/design/", r"src/design/"]),
    (11, "umbrella", [r"include/modyn/modyn\.hpp"]),
    (12, "application", [r"tools/", r"python/", r"examples/", r"bench/", r"tests/", r"fuzz/"]),
]
SOURCE_DIRS = ["include", "src", "tools", "python", "examples", "bench", "tests", "fuzz"]
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def layer_of(rel):
    for rank, package, patterns in LAYERS:
        if any(re.match(p, rel) for p in patterns):
            return rank, package
    return None


def resolve(rel_file, inc):
    """The repository path an include names, or None for system/other headers."""
    if inc.startswith("modyn/"):
        return "include/" + inc
    local = os.path.normpath(os.path.join(os.path.dirname(rel_file), inc))
    if os.path.exists(os.path.join(ROOT, local)):
        return local
    private = "src/" + inc  # the library's private include directory
    if os.path.exists(os.path.join(ROOT, private)):
        return private
    return None


def main():
    violations = []
    unknown = []
    checked = 0
    for top in SOURCE_DIRS:
        for dirpath, _, files in os.walk(os.path.join(ROOT, top)):
            for name in files:
                if not name.endswith((".hpp", ".cpp", ".h")):
                    continue
                rel = os.path.relpath(os.path.join(dirpath, name), ROOT)
                if rel.startswith("tests/consumer") or "/build" in rel:
                    continue
                own = layer_of(rel)
                if own is None:
                    unknown.append(rel)
                    continue
                text = open(os.path.join(ROOT, rel), encoding="utf-8", errors="replace").read()
                for line_no, inc in ((text.count("\n", 0, m.start()) + 1, m.group(1)) for m in INCLUDE.finditer(text)):
                    target = resolve(rel, inc)
                    if target is None:
                        continue
                    checked += 1
                    other = layer_of(target)
                    if other is None:
                        unknown.append(target)
                        continue
                    where = f"{rel}:{line_no}: includes {inc}"
                    if own[1] == "application":
                        if target.startswith("src/") and not rel.startswith("tests/"):
                            violations.append(f"{where}: an application may use public headers only")
                        continue
                    if other[0] > own[0]:
                        violations.append(f"{where}: layer '{own[1]}' may not include the higher layer '{other[1]}'")
                    elif other[0] == own[0] and other[1] != own[1]:
                        violations.append(f"{where}: '{own[1]}' and '{other[1]}' are side by side; neither includes the other")
    for u in sorted(set(unknown)):
        violations.append(f"{u}: in no layer (add it to LAYERS in scripts/check_layers.py)")
    for v in violations:
        print(v)
    print(f"check_layers: {checked} includes checked, {len(violations)} violations")
    return 1 if violations else 0


if __name__ == "__main__":
    sys.exit(main())
