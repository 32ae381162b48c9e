"""`instruct2act bench leaves`: every template of the plan grammar done by the built-in leaves.

Per template and seed (``--split dev|test``: seeds from disjoint streams, ``worlds.splits``; tune on
dev, publish test): the tabletop world (PyBullet, friction grasps), the template's plan
with the paper's perception order (source and goal located by the wrist camera before the
grasp), ticked by the plain loop of :mod:`.loop` with the shipped YOLO detector (``--backend
oracle`` for the ground-truth ablation), then the world's success checks, which alone say
whether it succeeded. Prints a table (template, seeds, successes, simulated and wall time)
and, with ``--json OUT``, the figures and each run's failure.
"""
from __future__ import annotations

import argparse
import json
import statistics
from pathlib import Path

from .base import PrimitiveError

# template -> (plan, checks); the plans are plans.md's, with locate steps before the grasp
TEMPLATES: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "pick_up": (("locate(can)", "reach(can)", "grasp(can)", "lift(can)"), ("held(can)", "lifted(can) >= 0.05")),
    "pick_place": (("locate(can)", "locate(tray)", "reach(can)", "grasp(can)", "lift(can)", "move(can, tray)",
                    "place(can, tray)", "release(can)", "retract()"), ("on(can, tray)", "upright(can)")),
    "give": (("locate(can)", "reach(can)", "grasp(can)", "lift(can)", "move(can, person)", "give(can, person)",
              "release(can)", "retract()"), ("given(can)",)),
    "clean": (("locate(sponge)", "reach(sponge)", "grasp(sponge)", "wipe(table)", "release(sponge)", "retract()"),
              ("wiped(table) >= 0.9",)),
    "stir": (("locate(spoon)", "locate(bowl)", "reach(spoon)", "grasp(spoon)", "lift(spoon)", "move(spoon, bowl)",
              "stir(bowl)", "release(spoon)", "retract()"), ("stirred(bowl) >= 2", "upright(bowl)")),
    "pour": (("locate(bottle)", "locate(glass)", "survey(glass)", "reach(bottle)", "grasp(bottle)", "lift(bottle)",
              "move(bottle, glass)", "tilt(bottle, glass)", "place(bottle, table)", "release(bottle)", "retract()"),
             ("poured(bottle, glass) >= 0.8", "upright(bottle)", "on(bottle, table)")),
}


class BenchError(ValueError):
    exit_code = 2


def run_one(template: str, seed: int, backend: str = "yolo", timeout_s: float = 240.0) -> dict:
    """One template on one seed: the tree's outcome and the world's checks."""
    from instruct2act.worlds.scripted import evaluate
    from instruct2act.worlds.world import World

    from .interface import RobotIO
    from .loop import plan_tree, tick

    steps, checks = TEMPLATES[template]
    named = {a.strip() for s in steps for a in s[s.index("(") + 1:-1].split(",") if a.strip()}
    with World("tabletop", seed=seed) as w:
        io = RobotIO(w, backend=backend)
        out = tick(plan_tree(list(steps)), w, io, timeout_s=timeout_s)
        w.step(int(0.5 / w.dt))                 # let things settle before the checks
        values = evaluate(w, checks)
        collisions = w.arm_collisions()
        collateral = w.disturbed(named)
    ok = all(values[c] is True for c in checks) and not collisions and not collateral
    return {"template": template, "seed": seed, "success": ok, "tree": out.status.value, "failed": out.failed,
            "checks": values, "collisions": collisions, "collateral": collateral, "sim_s": round(out.sim_s, 2),
            "wall_s": round(out.wall_s, 2)}


def table(rows: list[dict], templates: list[str]) -> str:
    from instruct2act.worlds.scripted import unmet

    lines = [f"{'template':12s}{'seeds':>6s}{'successes':>11s}{'sim s (median)':>16s}{'wall s (median)':>17s}"]
    for t in templates:
        r = [x for x in rows if x["template"] == t]
        if not r:
            continue
        lines.append(f"{t:12s}{len(r):6d}{sum(x['success'] for x in r):11d}"
                     f"{statistics.median(x['sim_s'] for x in r):16.1f}{statistics.median(x['wall_s'] for x in r):17.1f}")
    fails = [x for x in rows if not x["success"]]
    if fails:
        lines += ["", "failures:"]
        for x in fails:
            bad = {k: x["checks"][k] for k in unmet(x["checks"])}
            if x["failed"]:
                why = x["failed"]
            elif bad:
                why = "the tree succeeded; the world's checks did not: " + ", ".join(f"{k} = {v}" for k, v in bad.items())
            else:
                why = "the tree succeeded and the world's checks hold, but"
            if x.get("collisions"):
                why += ("; " if x["failed"] or bad else " ") + "collision: " + ", ".join(x["collisions"])
            if x.get("collateral"):
                why += "; collateral: " + ", ".join(x["collateral"])
            lines.append(f"  {x['template']} seed {x['seed']}: {why}")
    return "\n".join(lines)


def main(argv: list[str], prog: str) -> int:
    from tqdm import tqdm

    from .registry import discover

    ap = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0] + " The world's checks decide.")
    ap.add_argument("--template", action="append", choices=list(TEMPLATES),
                    help="a template to run (repeatable; default: every one whose leaves are registered)")
    ap.add_argument("--seeds", type=int, default=5, help="seeds per template (default 5)")
    ap.add_argument("--split", choices=("dev", "test"), default="dev",
                    help="dev (default: tune and debug on it) or test (the published figures; never tune on it)")
    ap.add_argument("--backend", choices=("yolo", "oracle"), default="yolo",
                    help="detector: the shipped YOLO weights (default) or the segmentation oracle (ablation)")
    ap.add_argument("--json", metavar="OUT", help="also write every run as JSON to OUT")
    ap.add_argument("--no-progress", action="store_true")
    args = ap.parse_args(argv)
    if args.seeds < 1:
        raise BenchError(f"--seeds must be at least 1 (got {args.seeds})")
    reg = discover()
    templates = args.template or list(TEMPLATES)
    runnable = []
    for t in templates:
        missing = sorted({s.split("(")[0] for s in TEMPLATES[t][0]} - set(reg.primitives))
        if missing and args.template:
            raise PrimitiveError(f"template {t}: no registered primitive {', '.join(missing)}")
        if not missing:
            runnable.append(t)
        else:
            print(f"{t}: skipped, no registered primitive {', '.join(missing)}")
    from instruct2act.worlds.splits import split_seed

    rows = []
    bar = tqdm(total=len(runnable) * args.seeds, desc=f"bench leaves ({args.split})", unit="run",
               disable=args.no_progress)
    for t in runnable:
        for k in range(args.seeds):
            seed = split_seed(args.split, list(TEMPLATES).index(t), k)
            bar.set_postfix_str(f"{t} seed {seed}")
            row = run_one(t, seed, args.backend)
            row["split"] = args.split
            rows.append(row)
            bar.update()
    bar.close()
    print(f"split: {args.split}")
    print(table(rows, runnable))
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps({"backend": args.backend, "split": args.split, "runs": rows}, indent=1))
        print(f"json: {args.json}")
    return 0
