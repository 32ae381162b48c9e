"""A probe of two-task chains said plainly: ``python -m instruct2act.parser.research.plain_chains [MODEL ...]``.

Every pair of templates (a pick-up only last, as the grammar has it) in two or three short
phrasings each, joined by "then", "and then", ", then" and "and": 552 sentences such as
"wipe the table then put the can on the tray". Hand-written here, not drawn by the generator
and not a split: a diagnostic of one weakness (short sentences that hold two tasks read as
one), never used to choose the default. Prints the exact-plan share overall and by the first
task, and the first wrong plans; ``--no-clause-check`` scores the whole-sentence readings alone
(the clause check, :mod:`instruct2act.parser.clauses`, reads these clause by clause).
"""
from __future__ import annotations

import argparse
import itertools
import sys

from instruct2act.parser.grammar import Frame, chain_steps

CLAUSES: dict[str, list[tuple[str, Frame]]] = {
    "clean": [("wipe the table", Frame("clean", {"t": "sponge"})),
              ("wipe the desk", Frame("clean", {"t": "sponge"})),
              ("clean the counter", Frame("clean", {"t": "sponge"}))],
    "pick_place": [("put the can on the tray", Frame("pick_place", {"o": "can", "d": "tray"})),
                   ("put the apple in the bowl", Frame("pick_place", {"o": "apple", "d": "bowl"})),
                   ("place the mug on the plate", Frame("pick_place", {"o": "mug", "d": "plate"}))],
    "give": [("give me the marker", Frame("give", {"o": "marker"})),
             ("hand me the cup", Frame("give", {"o": "mug"}))],
    "stir": [("stir the tea in the glass", Frame("stir", {"t": "spoon", "c": "glass"})),
             ("stir the bowl", Frame("stir", {"t": "spoon", "c": "bowl"}))],
    "pour": [("pour the bottle into the glass", Frame("pour", {"o": "bottle", "c": "glass"})),
             ("pour the water into the mug", Frame("pour", {"o": "bottle", "c": "mug"}))],
    "pick_up": [("pick up the apple", Frame("pick_up", {"o": "apple"})),
                ("pick up the can", Frame("pick_up", {"o": "can"}))],
}
LINKS = [" then ", " and then ", ", then ", " and "]


def rows() -> list[tuple[str, str, list[str]]]:
    """(first task, sentence, plan) for every pair of distinct templates."""
    out = []
    for a, b in itertools.permutations(CLAUSES, 2):
        if a == "pick_up":  # the object stays in the gripper: a pick-up only last
            continue
        for (ta, fa), (tb, fb), link in itertools.product(CLAUSES[a], CLAUSES[b], LINKS):
            out.append((a, ta + link + tb, chain_steps([fa, fb])))
    return out


def score(parser, probe: list[tuple[str, str, list[str]]]) -> tuple[float, dict[str, float], list]:
    """Exact-plan share, the share by first task, and the (sentence, plan) of the wrong ones."""
    res = parser.parse_many([s for _, s, _ in probe])
    ok = [list(x.plan) == plan for (_, _, plan), x in zip(probe, res)]
    by: dict[str, list[bool]] = {}
    for (first, _, _), good in zip(probe, ok):
        by.setdefault(first, []).append(good)
    wrong = [(s, list(x.plan)) for (_, s, _), x, good in zip(probe, res, ok) if not good]
    return sum(ok) / len(ok), {k: sum(v) / len(v) for k, v in by.items()}, wrong


def main(argv: list[str] | None = None) -> int:
    from instruct2act.parser.inference import Parser

    ap = argparse.ArgumentParser(prog="python -m instruct2act.parser.research.plain_chains",
                                 description=__doc__.split("\n\n")[1])
    ap.add_argument("models", nargs="*", help="model names in parser/weights, .pt or .ens.json files "
                    "(default: the default model)")
    ap.add_argument("--show", type=int, default=5, help="wrong plans to print per model")
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--no-clause-check", action="store_true", help="the models' whole-sentence readings alone")
    args = ap.parse_args(argv)
    probe = rows()
    for m in args.models or [None]:
        parser = Parser(model=m, threads=args.threads, clause_check=not args.no_clause_check)
        exact, by, wrong = score(parser, probe)
        print(f"{parser.name}: {100 * exact:.1f} % of {len(probe)} exact; first task: "
              + ", ".join(f"{k} {100 * v:.0f} %" for k, v in by.items()))
        for s, plan in wrong[:args.show]:
            print(f"   {s!r} -> {', '.join(plan) or 'unsupported'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
