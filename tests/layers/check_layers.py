#!/usr/bin/env python3
"""The include direction of revisit's modules (DESIGN.md §8): every #include "revisit/…" of a
file in src/ or include/ must name a module its own module may use, so that dependencies point
one way, down. Prints each upward include and exits 1 if there is one; --self-test checks that
a planted upward include is caught.

A module is a folder of src/ and include/revisit/ (revisit/revisit.h is the front door's,
api), except in io/, whose files are five modules: the plain formats (plan.json, user files) that planning and sim build on, geodesy,
the mission export, the importers, and the rest of io (the map reader, layers, SVG, outputs)."""
import pathlib
import re
import sys

# What each module may include (itself always). cli, the executable, may include anything.
ALLOWED = {
    "core": set(),
    "formats": {"core"},
    "geometry": {"core"},
    "sensor": {"core", "geometry"},
    "registration": {"core", "geometry", "sensor"},
    "motion": {"core", "geometry", "sensor", "registration"},
    "planning": {"core", "geometry", "sensor", "registration", "motion", "formats"},
    "interval": {"core"},
    "check": {"core", "geometry", "sensor", "registration", "motion", "interval", "formats"},
    "sim": {"core", "formats"},
    "geodesy": {"core"},
    "io": {"core", "geometry", "formats", "geodesy"},
    "import": {"core", "formats", "geodesy"},
    "mission": {"core", "formats", "sim"},
    "viz": {"core"},
    # The front door (include/revisit/revisit.h, src/api): plain values over every module that
    # plans, simulates, imports charts and writes (viewer pages too); the Python module sees
    # nothing else.
    "api": {"core", "geometry", "sensor", "registration", "motion", "planning", "formats", "sim",
            "geodesy", "io", "mission", "import", "viz"},
    "python": {"api", "core", "formats"},
}

IO_MODULES = {
    "plan_file": "formats",
    "user_file": "formats",
    "moos": "mission",
    "import": "import",
    "chart": "import",
    "csv_points": "import",
    "geojson_areas": "import",
    "imported_map": "import",
    "geo": "geodesy",
}


def module_of(path: pathlib.PurePosixPath) -> str:
    """The module of a file given relative to the project (src/…, include/revisit/…, or an
    include target revisit/…)."""
    parts = path.parts
    if parts[:2] == ("include", "revisit") and len(parts) == 3 or parts[0] == "revisit" and len(parts) == 2:
        return "api"  # revisit/revisit.h
    if parts[0] == "src":
        folder, name = parts[1], path.stem
    elif parts[0] == "include":
        folder, name = parts[2], path.stem
    elif parts[0] == "revisit":
        folder, name = parts[1], path.stem
    elif parts[0] == "viz":
        return "viz"
    else:
        raise ValueError(f"not a module file: {path}")
    if folder == "io":
        return IO_MODULES.get(name, "io")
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
