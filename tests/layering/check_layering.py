#!/usr/bin/env python3
"""The folders of src/ as layers: no two folders include each other (directly or round a longer
cycle), and the engines (dem, fluid) include nothing from io. Exit 1 naming the offending
includes.

    tests/layering/check_layering.py SRC_DIR
"""
import pathlib
import re
import sys

ENGINES = ("dem", "fluid")
INCLUDE = re.compile(r'^\s*#\s*include\s+"([a-z_]+)/[^"]+"', re.M)


def graph(src):
    edges = {}  # (from, to) -> [file, ...]
    for f in sorted(src.rglob("*")):
        if f.suffix not in (".hpp", ".cpp"):
            continue
        here = f.relative_to(src).parts[0]
        for there in INCLUDE.findall(f.read_text()):
            if there != here and (src / there).is_dir():
                edges.setdefault((here, there), []).append(str(f.relative_to(src)))
    return edges


def cycles(edges):
    """Every folder that reaches itself, with one path round."""
    out = {}
    nodes = {a for a, _ in edges} | {b for _, b in edges}
    succ = {n: sorted(b for a, b in edges if a == n) for n in nodes}
    for start in sorted(nodes):
        stack, seen = [(start, [start])], set()
        while stack:
            node, path = stack.pop()
            for nxt in succ[node]:
                if nxt == start:
                    out.setdefault(start, path + [start])
                elif nxt not in seen:
                    seen.add(nxt)
                    stack.append((nxt, path + [nxt]))
    return out


def main():
    src = pathlib.Path(sys.argv[1])
    edges = graph(src)
    bad = []
    for engine in ENGINES:
        for f in edges.get((engine, "io"), []):
            bad.append(f"{f} includes from io/: the engines ({', '.join(ENGINES)}) must not")
    for start, path in cycles(edges).items():
        steps = [f"{a} -> {b} ({edges[(a, b)][0]})" for a, b in zip(path, path[1:])]
        bad.append(f"folders in a cycle: {'; '.join(steps)}")
    for line in bad:
        print(line)
    print(f"layering: {len(edges)} folder dependencies, {len(bad)} violations")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
