#!/usr/bin/env python3
"""The include direction of revisit's modules (DESIGN.md §8): every #include "revisit/…" of a
file in src/ or include/ must name a module its own module may use, so that dependencies point
one way, down. Prints each upward include and exits 1 if there is one; --self-test checks that
a planted upward include is caught.

A module is a folder of src/ and include/revisit/ (revisit/revisit.h is the front door's,
api), except io/, whose folders are modules of their own: files (user files read, outputs
written) and plan (plan.json), which planning and sim build on, geodesy, map (the map reader),
import, mission (the export) and layers (GeoJSON, SVG)."""
import pathlib
import re
import sys

# What each module may include (itself always). cli, the executable, may include anything.
ALLOWED = {
    "core": set(),
    "files": {"core"},
    "plan": {"core", "files"},
    "geometry": {"core"},
    "sensor": {"core", "geometry"},
    "registration": {"core", "geometry", "sensor"},
    "motion": {"core", "geometry", "sensor", "registration"},
    "planning": {"core", "geometry", "sensor", "registration", "motion", "files", "plan"},
    "interval": {"core"},
    "check": {"core", "geometry", "sensor", "registration", "motion", "interval", "files", "plan"},
    "sim": {"core", "files", "plan"},
    "geodesy": {"core"},
    "map": {"core", "geometry", "files", "geodesy"},
    "layers": {"core", "files", "geodesy"},
    "import": {"core", "files", "geodesy"},
    "mission": {"core", "files", "plan", "sim"},
    "viz": {"core"},
    # The front door (include/revisit/revisit.h, src/api): plain values over every module that
    # plans, simulates, imports charts and writes (viewer pages too); the Python module sees
    # nothing else.
    "api": {"core", "geometry", "sensor", "registration", "motion", "planning", "files", "plan", "sim",
            "geodesy", "map", "layers", "mission", "import", "viz"},
    "python": {"api", "core", "files", "plan"},
}

# The modules of io/: one folder each.
IO_MODULES = {"files", "plan", "geodesy", "map", "layers", "import", "mission"}


def module_of(path: pathlib.PurePosixPath) -> str:
    """The module of a file given relative to the project (src/…, include/revisit/…, or an
    include target revisit/…)."""
    parts = path.parts
    if parts[:2] == ("include", "revisit") and len(parts) == 3 or parts[0] == "revisit" and len(parts) == 2:
        return "api"  # revisit/revisit.h
    if parts[0] == "src":
        folder = parts[1]
    elif parts[0] == "include":
        folder = parts[2]
    elif parts[0] == "revisit":
        folder = parts[1]
    elif parts[0] == "viz":
        return "viz"
    else:
        raise ValueError(f"not a module file: {path}")
    if folder == "io":
        sub = parts[-2]
        if sub not in IO_MODULES:
            raise ValueError(f"io file outside the modules of io/: {path}")
        return sub
    return folder


INCLUDE = re.compile(r'^\s*#\s*include\s+"(revisit/[^"]+)"', re.M)


def violations(files):
    """(file, include, why) for every include of `files` ({relative path: text}) that points
    up or sideways."""
    found = []
    for rel, text in sorted(files.items()):
        mine = module_of(pathlib.PurePosixPath(rel))
        if mine == "cli":
            continue
        for target in INCLUDE.findall(text):
            theirs = module_of(pathlib.PurePosixPath(target))
            if theirs != mine and theirs not in ALLOWED.get(mine, set()):
                found.append((rel, target, f"{mine} may not include {theirs}"))
    return found


def project_files(root: pathlib.Path):
    files = {}
    for top in ("src", "include"):
        for p in sorted((root / top).rglob("*")):
            if p.suffix in (".h", ".cpp", ".in") and p.is_file():
                files[p.relative_to(root).as_posix()] = p.read_text(encoding="utf-8")
    return files


def main() -> int:
    root = pathlib.Path(__file__).resolve().parents[2]
    files = project_files(root)
    if "--self-test" in sys.argv:
        # A planted upward include (the simulator reaching into the planner) must be caught,
        # and the tree as it is must pass.
        planted = dict(files)
        planted["src/sim/dive.cpp"] += '\n#include "revisit/planning/planner.h"\n'
        caught = any(f == "src/sim/dive.cpp" and "planning" in why for f, _, why in violations(planted))
        clean = not violations(files)
        print(f"planted upward include caught: {caught}; tree clean: {clean}")
        return 0 if caught and clean else 1
    bad = violations(files)
    for rel, target, why in bad:
        print(f"{rel}: #include \"{target}\": {why}")
    print(f"{len(files)} files, {len(bad)} upward includes")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
