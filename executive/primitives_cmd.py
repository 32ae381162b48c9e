"""`instruct2act primitives`: what the entry-point group provides, and what failed to load.

Loads only the plugins' own modules (never PyBullet, torch or a world); always exits 0,
since a broken plugin is information here, not an error.
"""
from __future__ import annotations

import argparse
import json

DESCRIPTION = """\
List every primitive registered in the entry-point group 'instruct2act.primitives':
its name, its arguments with their kinds (o:object, d:location ...), the distribution
(and version) that provides it, and its one-line help. The built-ins register there
too, through instruct2act's own pyproject.toml; a third-party package adds a leaf by
declaring an entry point 'name = "module:Class"' in that group and being installed.

A plugin that fails to import or breaks the primitive contract is listed under
'not loaded:' with the reason, and the others still work. A name provided by two
distributions is listed under 'clashes:' (instruct2act's own wins; between two
third parties the first in sorted distribution order wins). Exit status 0."""


def _rows(reg) -> list[dict]:
    rows = []
    for name, cls in sorted(reg.primitives.items()):
        e = reg.entry(name)
        rows.append({"name": name,
                     "args": [{"name": a.name, "kind": a.kind} for a in cls.ARGS],
                     "pre": list(cls.PRE), "post": list(cls.POST), "help": cls.HELP.strip(),
                     "distribution": e.dist, "version": e.version})
    return rows


def _table(rows: list[dict]) -> list[str]:
    head = ("NAME", "ARGUMENTS", "DISTRIBUTION", "HELP")
    body = [(r["name"], ", ".join(f"{a['name']}:{a['kind']}" for a in r["args"]) or "-",
             f"{r['distribution']}=={r['version']}", r["help"]) for r in rows]
    widths = [max(len(x[i]) for x in [head, *body]) for i in range(3)]
    return ["  ".join(c.ljust(w) for c, w in zip(row[:3], widths)) + "  " + row[3] for row in [head, *body]]


def main(argv: list[str], prog: str) -> int:
    parser = argparse.ArgumentParser(prog=prog, description=DESCRIPTION,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--json", action="store_true",
                        help='print one JSON object {"primitives": [...], "broken": [...], "clashes": [...]}')
    args = parser.parse_args(argv)

    from instruct2act.primitives.registry import discover

    reg = discover()
    rows = _rows(reg)
    broken = [{"name": e.name, "distribution": e.dist, "reason": e.error} for e in reg.broken]
    if args.json:
        print(json.dumps({"primitives": rows, "broken": broken, "clashes": list(reg.clashes)}, indent=2))
        return 0
    print("\n".join(_table(rows)) if rows else "no primitives registered")
    if reg.broken:
        print("\nnot loaded:")
        for e in reg.broken:
            print(f"  {e.name} ({e.provider}): {e.error}")
    if reg.clashes:
        print("\nclashes:")
        for c in reg.clashes:
            print(f"  {c}")
    return 0
