"""A probe of two-task chains said plainly: ``python -m instruct2act.parser.research.plain_chains [MODEL ...]``.

Every pair of templates (a pick-up only last, as the grammar has it) in two or three short
phrasings each, joined by "then", "and then", ", then" and "and": 552 sentences such as
"wipe the table then put the can on the tray". Hand-written here, not drawn by the generator
and not a split: a diagnostic of one weakness (short sentences that hold two tasks read as
one), never used to choose the default. Prints the exact-plan share overall and by the first
task, and the first wrong plans; ``--no-clause-check`` scores the whole-sentence readings alone
(the clause check, :mod:`instruct2act.parser.clauses`, reads these clause by clause).

``--it``: 88 chains of two and three tasks whose later clauses say "it" for the container
stirred or poured into ("pour the water into the glass, stir it, then give it to me"; "wipe
the table, stir the bowl, then give it to me"), which the whole readings shorten by a task.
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


# chains whose later clauses say "it" for the container stirred or poured into (the clause check
# resolves it, ``clauses.IT_AFTER``): "pour the water into the glass, stir it, then give it to me"
IT_FIRST = {"pour": [("pour the water into the glass", Frame("pour", {"o": "bottle", "c": "glass"})),
                     ("pour some milk into the bowl", Frame("pour", {"o": "bottle", "c": "bowl"})),
                     ("fill the mug with juice", Frame("pour", {"o": "bottle", "c": "mug"}))],
            "stir": [("stir the tea in the mug", Frame("stir", {"t": "spoon", "c": "mug"})),
                     ("stir the bowl", Frame("stir", {"t": "spoon", "c": "bowl"}))]}
IT_LATER = {"stir": ["stir it"], "give": ["give it to me", "hand it to me"], "pick_place": ["put it on the tray"]}
LINKS3 = [(", ", ", then "), (", ", " and then "), (" then ", " then "), (", then ", ", then ")]


def _it(task: str, c: str) -> Frame:
    return {"stir": Frame("stir", {"t": "spoon", "c": c}), "give": Frame("give", {"o": c}),
            "pick_place": Frame("pick_place", {"o": c, "d": "tray"})}[task]


def it_rows() -> list[tuple[str, str, list[str]]]:
    """(first task, sentence, plan): two and three tasks, the later ones on "it"."""
    out = []
    for first, clauses in IT_FIRST.items():
        # after a pour, a put of "it" is the pour-then-put template and a give of "it" may mean
        # either vessel (the parser asks): left out
        nexts = ["stir"] if first == "pour" else ["give", "pick_place"]
        for (ta, fa), task in itertools.product(clauses, nexts):
            fb = _it(task, fa.args["c"])
            for tb, link in itertools.product(IT_LATER[task], LINKS):
                out.append((first, ta + link + tb, chain_steps([fa, fb])))
    for (ta, fa), last in itertools.product(IT_FIRST["pour"], ["give", "pick_place"]):
        c = fa.args["c"]
        for tc, (l1, l2) in itertools.product(IT_LATER[last], LINKS3):
            out.append(("pour", ta + l1 + "stir it" + l2 + tc, chain_steps([fa, _it("stir", c), _it(last, c)])))
    wipe = Frame("clean", {"t": "sponge"})
    for (tb, fb), tc, (l1, l2) in itertools.product(IT_FIRST["stir"], IT_LATER["give"], LINKS3):
        out.append(("clean", "wipe the table" + l1 + tb + l2 + tc, chain_steps([wipe, fb, _it("give", fb.args["c"])])))
    return out


def score(parser, probe: list[tuple[str, str, list[str]]]) -> tuple[float, dict[str, list[bool]], list]:
    """Exact-plan share, which rows are right by group (the probe rows' first field), and the
    (sentence, plan given, plan wanted) of the wrong ones."""
    res = parser.parse_many([s for _, s, _ in probe])
    ok = [list(x.plan) == plan for (_, _, plan), x in zip(probe, res)]
    by: dict[str, list[bool]] = {}
    for (group, _, _), good in zip(probe, ok):
        by.setdefault(group, []).append(good)
    wrong = [(s, list(x.plan), plan) for (_, s, plan), x, good in zip(probe, res, ok) if not good]
    return sum(ok) / len(ok), by, wrong


def probe_args(module: str, doc: str, show: int) -> argparse.ArgumentParser:
    """The command line of a hand-written probe ``python -m instruct2act.parser.research.<module>``."""
    ap = argparse.ArgumentParser(prog=f"python -m instruct2act.parser.research.{module}",
                                 description=doc.split("\n\n")[1])
    ap.add_argument("models", nargs="*", help="model names in parser/weights, .pt or .ens.json files "
                    "(default: the default model)")
    ap.add_argument("--show", type=int, default=show, help="wrong plans to print per model")
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--no-clause-check", action="store_true", help="the models' whole-sentence readings alone")
    return ap


def main(argv: list[str] | None = None) -> int:
    from instruct2act.parser.inference import Parser

    ap = probe_args("plain_chains", __doc__, show=5)
    ap.add_argument("--it", action="store_true", help="the chains whose later clauses say \"it\" for the container "
                    "stirred or poured into (\"pour the water into the glass, stir it, then give it to me\")")
    args = ap.parse_args(argv)
    probe = it_rows() if args.it else rows()
    for m in args.models or [None]:
        parser = Parser(model=m, threads=args.threads, clause_check=not args.no_clause_check)
        exact, by, wrong = score(parser, probe)
        print(f"{parser.name}: {100 * exact:.1f} % of {len(probe)} exact; first task: "
              + ", ".join(f"{k} {100 * sum(v) / len(v):.0f} %" for k, v in by.items()))
        for s, plan, _ in wrong[:args.show]:
            print(f"   {s!r} -> {', '.join(plan) or 'unsupported'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
