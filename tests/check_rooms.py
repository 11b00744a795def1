#!/usr/bin/env python3
"""The rooms of src/dppo/ (its first-level folders) include each other without a cycle, and each
includes only the rooms its row of docs/design.md's table ("The rooms") names. Prints the cycle,
or the files whose includes the table does not allow.
    tests/check_rooms.py SOURCE_DIR"""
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


def allowed_includes(design):
    """{room: set of rooms it may include}, from the table of docs/design.md"""
    allowed = {}
    for line in design.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        room = re.fullmatch(r"`([a-z_]+)/`", cells[0]) if len(cells) == 3 else None
        if room:
            allowed[room.group(1)] = set(re.findall(r"`([a-z_]+)`", cells[2]))
    return allowed


def undeclared(edges, rooms, allowed):
    """Lines naming every room the table lacks and every include it does not allow."""
    problems = ["%s/ has no row in docs/design.md's table" % r for r in sorted(rooms - set(allowed))]
    problems += ["docs/design.md names %s/, which is not a room" % r for r in sorted(set(allowed) - rooms)]
    for room in sorted(edges):
        for other in sorted(set(edges[room]) - allowed.get(room, set())):
            problems.append("%s/ includes %s/, which its row does not allow: %s" % (
                room, other, ", ".join(edges[room][other][:3])))
    return problems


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
    rooms = {p.name for p in src.iterdir() if p.is_dir()}
    problems = undeclared(edges, rooms, allowed_includes(src.parent.parent / "docs" / "design.md"))
    if problems:
        print("\n".join(problems))
        raise SystemExit(1)
    print("%d rooms, no cycle, every include as docs/design.md's table allows" % len(rooms))


if __name__ == "__main__":
    main()
