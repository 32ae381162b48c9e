"""`instruct2act bench tasks`: the paper's experiment, end to end, on randomised tables.

Every trial is a real run of ``instruct2act run``'s logic (:func:`.run.run_mission`): a fresh
seed draws the table (the task's objects anywhere within +-6 cm of their usual spots, any
yaw the object's grasp allows, a random half of the other objects as distractors, no two
overlapping); a natural instruction is drawn from the hand-written phrasings in
``executive/data/bench_tasks.yaml`` (never parser training material); the shipped parser
predicts the plan; the YOLO detector on the noisy wrist camera locates; the leaves move the
arm with DATRN and the PD loop; friction grasps; success is the world's checks of the
*gold* plan (a wrong plan cannot pass its own checks). ``--plan-given`` runs the same
trials from the gold plan, so motion and perception are measured apart from the parser.

Each failure is attributed as the paper does: ``planning`` (the plan differs from the gold
one), ``perception`` (an object not found or located wrongly), ``motion`` (a missed grasp,
a slip, a drop, out of reach, a collision, a check that failed after the tree ran) or
``system`` (a timeout, an error). Failed trials keep their run directory for
``instruct2act replay``.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import statistics
import time
from pathlib import Path

import numpy as np
import yaml

DATA = Path(__file__).resolve().parent / "data" / "bench_tasks.yaml"
TASKS = ("pick_place", "pick_pour", "table_cleaning", "pick_give", "stir", "pick_up", "chain2", "chain3")
# the paper's real-arm table (Instruct2Act, Table: task execution): successes of 20, task time
PAPER = {"pick_place": (18, "35-70 s"), "pick_pour": (18, "35-70 s"), "table_cleaning": (19, "35-70 s"),
         "pick_give": (17, "35-70 s")}
PAPER_PREDICT_S = "2.5-3.8 s"
SPREAD = 0.06               # m each way around an object's usual spot
ROUND = {"can", "bottle", "glass", "bowl", "plate", "apple"}   # any yaw: the grasp does not depend on it
KEYWORDS = (
    ("perception", ("not found", "not in view", "lost sight", "cannot see", "no detection", "located")),
    ("system", ("did not finish within", "error", "exception", "timed out after")),
    ("motion", ("unreachable", "no joint configuration", "missed", "slip", "fell", "drop", "collision",
                "stall", "between the pads", "did not take", "not in the gripper", "short of its goal", "in the way")),
)


class BenchError(ValueError):
    exit_code = 2


def load_tasks(path: Path = DATA) -> dict:
    return yaml.safe_load(path.read_text())


def trial(task: str, k: int, seed: int, spec: dict) -> dict:
    """Trial ``k`` of ``task``: its world overrides, instruction and gold plan (all from the seed)."""
    from instruct2act.worlds.objects import FOOTPRINT
    from instruct2act.worlds.scene import load_scene

    rng = np.random.default_rng([seed, TASKS.index(task), k])
    variant = spec["variants"][int(rng.integers(len(spec["variants"])))]
    gold = [s.format(**variant) for s in spec["plan"]]
    text = spec["phrasings"][int(rng.integers(len(spec["phrasings"])))].format(**variant)
    base = load_scene("tabletop")
    used = {a.strip() for s in gold for a in s[s.index("(") + 1:-1].split(",") if a.strip()}
    objects: dict = {}
    for name, o in base.objects.items():
        if name not in used and rng.random() < 0.5:
            objects[name] = None                       # a random half of the others are absent
            continue
        cx, cy = (o.x.lo + o.x.hi) / 2, (o.y.lo + o.y.hi) / 2
        yaw = [-math.pi, math.pi] if name in ROUND else [o.yaw.lo - 0.3, o.yaw.hi + 0.3]
        r = FOOTPRINT[name] + 0.002                 # the scene's own rule: the footprint stays on the table
        (x0, x1), (y0, y1) = base.table.x_range, base.table.y_range
        objects[name] = {"x": [round(max(cx - SPREAD, x0 + r), 4), round(min(cx + SPREAD, x1 - r), 4)],
                         "y": [round(max(cy - SPREAD, y0 + r), 4), round(min(cy + SPREAD, y1 - r), 4)],
                         "yaw": [round(v, 4) for v in yaw]}
    # the dirt patch stays in the scene's own range: it is the area the person means by "the
    # table", and the wipe leaf is told that area (the detector has no class for dirt)
    overrides = {"objects": objects}
    return {"task": task, "trial": k, "world_seed": int(rng.integers(1 << 30)), "instruction": text,
            "gold": gold, "overrides": overrides}


def attribute(summary: dict, gold: list[str]) -> tuple[str, str]:
    """(reason, detail) of a failed trial."""
    if summary.get("plan") != gold:
        return "planning", f"plan {summary.get('plan')} instead of the gold plan"
    why = summary.get("halted") or ""
    if why:
        low = why.lower()
        for reason, words in KEYWORDS:
            if any(w in low for w in words):
                return reason, why
        return "motion", why
    from instruct2act.worlds.scripted import unmet

    bad = unmet(summary.get("checks", {}))
    if not bad and summary.get("collisions"):
        return "motion", "collision: the arm pressed on what it should not: " + ", ".join(summary["collisions"])
    why = "the tree succeeded; the world's checks did not: " + ", ".join(bad)
    if summary.get("collisions"):
        why += "; collision: " + ", ".join(summary["collisions"])
    return "motion", why


_PARSER = None


def _parser():
    global _PARSER
    if _PARSER is None:
        import torch

        from instruct2act.parser.inference import Parser
        _PARSER = Parser(threads=torch.get_num_threads())  # a worker's one thread stays one
    return _PARSER


def run_trial(t: dict, plan_given: bool, out_dir: Path, detector: str = "yolo", timeout: float = 400.0) -> dict:
    """One trial, in this process; returns its row (the run directory kept only if it failed)."""
    from instruct2act.primitives.registry import discover

    from .compile import default_checks
    from .mission import Mission

    registry = discover()
    name = f"{t['task']}-{t['trial']:02d}"
    mission = Mission(path=DATA, name=name, scene="tabletop", seed=t["world_seed"], overrides=t["overrides"],
                      instruction=None if plan_given else t["instruction"],
                      plan=list(t["gold"]) if plan_given else None, expect=default_checks(t["gold"]))
    log = out_dir / name
    parser = None if plan_given else _parser()
    # the person confirms an uncertain plan only when it is what they meant
    confirm = "yes"
    if not plan_given:
        r = parser.parse(t["instruction"])
        confirm = "yes" if r.plan == t["gold"] else "no"
    from .run import run_mission

    try:
        code, summary = run_mission(mission, {"confirm": confirm}, registry, log, detector=detector,
                                    timeout=timeout, view="quiet", parser=parser, interactive=False)
    except Exception as exc:  # noqa: BLE001 - a trial's crash is a system failure, not the bench's
        summary = {"success": False, "halted": f"error: {type(exc).__name__}: {exc}", "plan": [],
                   "parse_s": 0.0, "sim_s": 0.0, "wall_s": 0.0, "checks": {}}
        if plan_given:
            summary["plan"] = list(t["gold"])
    row = {k: t[k] for k in ("task", "trial", "world_seed", "instruction")}
    row.update(success=bool(summary["success"]), plan=summary.get("plan"), parse_s=summary.get("parse_s", 0.0),
               sim_s=summary.get("sim_s", 0.0), wall_s=summary.get("wall_s", 0.0), checks=summary.get("checks", {}))
    if row["success"]:
        shutil.rmtree(log, ignore_errors=True)
    else:
        row["reason"], row["detail"] = attribute(summary, t["gold"])
        row["run_dir"] = str(log)
    return row


def _work(args):
    t, plan_given, out_dir, detector = args
    import torch
    torch.set_num_threads(1)               # one process per core: no oversubscription
    return run_trial(t, plan_given, Path(out_dir), detector)


def summarise(rows: list[dict], tasks: list[str], mode: str) -> dict:
    out = {"mode": mode, "tasks": {}}
    for task in tasks:
        r = [x for x in rows if x["task"] == task]
        if not r:
            continue
        fails: dict[str, int] = {}
        for x in r:
            if not x["success"]:
                fails[x["reason"]] = fails.get(x["reason"], 0) + 1
        out["tasks"][task] = {
            "trials": len(r), "successes": sum(x["success"] for x in r),
            "parse_s_max": max(x["parse_s"] for x in r),
            "sim_s_median": statistics.median(x["sim_s"] for x in r),
            "wall_s_median": statistics.median(x["wall_s"] for x in r),
            "failures": fails,
        }
    return out


def table(res: dict) -> str:
    head = (f"{'task':15s}{'ok/trials':>10s}{'rate':>7s}{'predict s':>11s}{'sim s':>8s}{'wall s':>8s}"
            f"{'wall/sim':>9s}   {'paper (real arm)':18s}failures")
    lines = [f"mode: {res['mode']}", head]
    for task, r in res["tasks"].items():
        paper = PAPER.get(task)
        ptxt = f"{paper[0]}/20, {paper[1]}" if paper else "-"
        fails = ", ".join(f"{k} {v}" for k, v in sorted(r["failures"].items())) or "-"
        ratio = r["wall_s_median"] / r["sim_s_median"] if r["sim_s_median"] else float("nan")
        lines.append(f"{task:15s}{r['successes']:>4d}/{r['trials']:<5d}{r['successes'] / r['trials']:7.0%}"
                     f"{r['parse_s_max']:11.3f}{r['sim_s_median']:8.1f}{r['wall_s_median']:8.1f}{ratio:9.2f}   "
                     f"{ptxt:18s}{fails}")
    lines.append(f"(predict s: the slowest sub-action prediction of the task's trials; the paper: {PAPER_PREDICT_S})")
    return "\n".join(lines)


def main(argv: list[str], prog: str) -> int:
    ap = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=20, help="trials per task (default 20)")
    ap.add_argument("--task", action="append", choices=TASKS, default=None,
                    help="run only this task (repeatable; default all eight)")
    ap.add_argument("--plan-given", action="store_true", help="start every trial from the gold plan (no parser)")
    ap.add_argument("--seed", type=int, default=0, help="the benchmark's seed (each trial derives its own)")
    ap.add_argument("--jobs", type=int, default=1, help="trials run in parallel processes (at most the cores)")
    ap.add_argument("--detector", choices=("yolo", "oracle"), default="yolo",
                    help="yolo (default) or the ground-truth segmentation ORACLE (ablation)")
    ap.add_argument("--out", type=Path, default=None, help="folder for failed trials' run directories "
                                                           "(default runs/bench_tasks-<time>)")
    ap.add_argument("--json", metavar="OUT", help="also write the figures (interfaces.md) and every trial as JSON")
    a = ap.parse_args(argv)
    if a.trials < 1:
        raise BenchError("--trials must be at least 1")
    cores = os.cpu_count() or 1
    if not 1 <= a.jobs <= cores:
        raise BenchError(f"--jobs must be between 1 and the machine's {cores} cores")
    from datetime import datetime, timezone

    from tqdm import tqdm

    spec = load_tasks()
    tasks = a.task or list(TASKS)
    out_dir = a.out or Path("runs") / f"bench_tasks-{datetime.now(timezone.utc):%Y%m%d-%H%M%S}"
    out_dir.mkdir(parents=True, exist_ok=True)
    trials = [trial(task, k, a.seed, spec[task]) for task in tasks for k in range(a.trials)]
    mode = "plan_given" if a.plan_given else "instruction"
    t0 = time.perf_counter()
    rows = []
    bar = tqdm(total=len(trials), desc=f"bench tasks ({mode})", unit="trial")
    if a.jobs == 1:
        for t in trials:
            rows.append(run_trial(t, a.plan_given, out_dir, a.detector))
            bar.set_postfix_str(f"{sum(r['success'] for r in rows)}/{len(rows)} ok")
            bar.update(1)
    else:
        import multiprocessing as mp

        with mp.get_context("spawn").Pool(a.jobs) as pool:
            for row in pool.imap_unordered(_work, [(t, a.plan_given, str(out_dir), a.detector) for t in trials]):
                rows.append(row)
                bar.set_postfix_str(f"{sum(r['success'] for r in rows)}/{len(rows)} ok")
                bar.update(1)
    bar.close()
    rows.sort(key=lambda r: (TASKS.index(r["task"]), r["trial"]))
    res = summarise(rows, tasks, mode)
    res["jobs"], res["wall_s_total"] = a.jobs, round(time.perf_counter() - t0, 1)
    print(table(res))
    fails = [r for r in rows if not r["success"]]
    if fails:
        print("\nfailed trials (instruct2act replay RUN_DIR):")
        for r in fails:
            print(f"  {r['task']} #{r['trial']} [{r['reason']}] {r['detail']}  {r['run_dir']}")
    if a.json:
        Path(a.json).parent.mkdir(parents=True, exist_ok=True)
        Path(a.json).write_text(json.dumps({**res, "trials": rows}, indent=1) + "\n")
    return 0
