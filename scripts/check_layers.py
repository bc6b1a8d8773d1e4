#!/usr/bin/env python3
"""Fails if a source file or a test includes a header of a layer above its own.

Layers, lowest first: model < solvers < sim < io < study < cli. A file under src/<layer>/ may include
"<other>/..." only when <other> is at or below <layer>; io, which only reads and writes files, sees
the integrators through sim and never includes solvers. A test under tests/<layer>/ links
lvsim_<layer> only, so it too includes nothing above <layer> (it may reach below io into solvers).
Usage: check_layers.py SRC_DIR [TESTS_DIR]
"""
import pathlib
import re
import sys

LAYERS = ["model", "solvers", "sim", "io", "study", "cli"]
FORBIDDEN = {("io", "solvers")}
INCLUDE = re.compile(r'^\s*#\s*include\s+"lvsim/([a-z_]+)/[^"]+"')


def violations(src: pathlib.Path, forbidden=FORBIDDEN):
    for path in sorted(src.rglob("*")):
        if path.suffix not in (".hpp", ".cpp", ".h") or path.parent == src:
            continue
        layer = path.relative_to(src).parts[0]
        if layer not in LAYERS:
            continue
        for lineno, line in enumerate(path.read_text().splitlines(), 1):
            m = INCLUDE.match(line)
            if not m or m.group(1) not in LAYERS:
                continue
            if LAYERS.index(m.group(1)) > LAYERS.index(layer):
                yield f"{path}:{lineno}: {layer} includes {m.group(1)}, a layer above it: {line.strip()}"
            elif (layer, m.group(1)) in forbidden:
                yield f"{path}:{lineno}: {layer} includes {m.group(1)} (it goes through sim): {line.strip()}"


def main() -> int:
    if len(sys.argv) not in (2, 3):
        print("usage: check_layers.py SRC_DIR [TESTS_DIR]", file=sys.stderr)
        return 2
    found = list(violations(pathlib.Path(sys.argv[1])))
    if len(sys.argv) == 3:
        found += violations(pathlib.Path(sys.argv[2]), forbidden=set())
    for v in found:
        print(v)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
