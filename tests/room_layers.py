#!/usr/bin/env python3
"""The rooms of src/dppo/ (its first-level folders) include each other without a cycle: config/ is
the assembly above the parts, and no part includes a room that includes it back (docs/design.md).
Prints the cycle and the files that make it when there is one.
    tests/room_layers.py SOURCE_DIR"""
import collections
import pathlib
import re
import sys


def room_edges(src):
    """{room: {included room: [files of room that include it]}}"""
    edges = collections.defaultdict(lambda: collections.defaultdict(list))
    for path in sorted(src.rglob("*")):
        if path.suffix not in (".h", ".cc") or len(path.relative_to(src).parts) < 2:
            continue
        room = path.relative_to(src).parts[0]
        for other in re.findall(r'^#include "dppo/([a-z_]+)/', path.read_text(), re.M):
            name = str(path.relative_to(src))
            if other != room and name not in edges[room][other]:
                edges[room][other].append(name)
    return edges


def find_cycle(edges):
    """A list of rooms [a, b, ..., a] that include each other in a circle, or None."""
    state = {}  # room -> "open" while on the path, "done" after

    def visit(room, path):  # path: the rooms from the start to room
        state[room] = "open"
        for other in sorted(edges.get(room, {})):
            if state.get(other) == "open":
                return path[path.index(other):] + [other]
            if other not in state:
                found = visit(other, path + [other])
                if found:
                    return found
        state[room] = "done"
        return None

    for room in sorted(edges):
        if room not in state:
            found = visit(room, [room])
            if found:
                return found
    return None


def main():
    src = pathlib.Path(sys.argv[1]) / "src" / "dppo"
    edges = room_edges(src)
    if len(edges) < 5:
        raise SystemExit("found %d rooms under %s: not dppo's source" % (len(edges), src))
    cycle = find_cycle(edges)
    if cycle:
        print("a cycle of rooms: " + " -> ".join(cycle))
        for a, b in zip(cycle, cycle[1:]):
            print("  %s -> %s: %s" % (a, b, ", ".join(edges[a][b][:3])))
        raise SystemExit(1)
    print("%d rooms, no cycle" % len(edges))


if __name__ == "__main__":
    main()
