"""`instruct2act bench tasks`: the paper's experiment, end to end, on tables the robot was never tuned on.

Every trial is a real run of ``instruct2act run``'s logic (:func:`.run.run_mission`). Its split
(``--split dev|test``; the split's name is part of each seed's derivation, ``worlds.splits``)
draws, uniformly, a variant of the task over every object it supports (plans.md's sensible
arguments: each graspable object onto each destination that fits it, pours into the glass, mug
and bowl, stirs of the bowl, mug and glass with the spoon or the marker, chains of two or three
of these), the table (``--layout wide``, the default: ``tabletop_wide``, the task's objects and
3-6 distractors anywhere the arm works, any yaw, gaps down to 1 cm, the spill anywhere in one
of several shapes and colours, the person's hand anywhere along the table's +y edge;
``--layout tabletop``: the old draw, +-6 cm around the usual spots) and a sentence from the
split's own hand-written phrasings (``executive/data/bench_phrasings.yaml``, never parser
training material). The shipped parser predicts the plan; the YOLO detector on the noisy wrist
camera locates; the leaves move the arm; friction grasps; success is the world's checks of the
*gold* plan, no arm collision and no collateral (an object the plan does not name moved more
than 3 cm or toppled). ``--plan-given`` runs the same trials from the gold plan.

Each failure is attributed: ``planning`` (the plan differs from the gold one), ``perception``
(an object not found or located wrongly), ``motion`` (a missed grasp, a slip, a drop, out of
reach, a collision, a check that failed after the tree ran), ``collateral`` or ``system`` (a
timeout, an error). Failed trials keep their run directory for ``instruct2act replay``.
Rendering, detection and IK take no simulated time: the simulated times are the arm's.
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

import yaml

DATA = Path(__file__).resolve().parent / "data" / "bench_phrasings.yaml"
TASKS = ("pick_place", "pick_pour", "table_cleaning", "pick_give", "stir", "pick_up", "chain2", "chain3")
SINGLE = TASKS[:6]
LAYOUTS = {"wide": "tabletop_wide", "tabletop": "tabletop"}
# the paper's real-arm table (Instruct2Act, Table: task execution): successes of 20, task time
PAPER = {"pick_place": (18, "35-70 s"), "pick_pour": (18, "35-70 s"), "table_cleaning": (19, "35-70 s"),
         "pick_give": (17, "35-70 s")}
PAPER_PREDICT_S = "2.5-3.8 s"
SPREAD = 0.06               # m each way around an object's usual spot (layout tabletop)
ROUND = {"can", "bottle", "glass", "bowl", "plate", "apple"}   # any yaw: the grasp does not depend on it
DISTRACTORS = (3, 6)        # layout wide: how many objects the plan does not name stand on the table
HAND_X = (0.0, 0.45)
LAYOUT_TRIES = 40        # layout wide: the person's hand anywhere along the table's +y edge
# plans.md's templates; {o} the object, {d} a destination, {c} a container, {t} a tool
PLANS = {
    "pick_place": ("reach({o})", "grasp({o})", "lift({o})", "move({o}, {d})", "place({o}, {d})", "release({o})",
                   "retract()"),
    "pick_pour": ("reach({o})", "grasp({o})", "lift({o})", "move({o}, {c})", "tilt({o}, {c})", "place({o}, table)",
                  "release({o})", "retract()"),
    "table_cleaning": ("reach({t})", "grasp({t})", "wipe(table)", "release({t})", "retract()"),
    "pick_give": ("reach({o})", "grasp({o})", "lift({o})", "move({o}, person)", "give({o}, person)", "release({o})",
                  "retract()"),
    "stir": ("reach({t})", "grasp({t})", "lift({t})", "move({t}, {c})", "stir({c})", "release({t})", "retract()"),
    "pick_up": ("reach({o})", "grasp({o})", "lift({o})"),
}
# what a sentence may leave unsaid: it is drawn only for variants where that placeholder is the default
DEFAULTS = {"pick_pour": {"o": "bottle"}, "table_cleaning": {"t": "sponge"}, "stir": {"t": "spoon"}}
# the gripper closes across these (the bowl, plate, tray and box are wider than its 85 mm opening)
GRASPABLE = ("bottle", "glass", "mug", "can", "apple", "marker", "spoon", "sponge")
DESTINATIONS = ("tray", "plate", "box", "bowl", "table")
KEYWORDS = (
    ("perception", ("not found", "not in view", "lost sight", "cannot see", "no detection", "located", "no dirt seen")),
    ("system", ("did not finish within", "error", "exception", "timed out after")),
    ("motion", ("unreachable", "no joint configuration", "missed", "slip", "fell", "drop", "collision",
                "stall", "between the pads", "did not take", "not in the gripper", "short of its goal", "in the way")),
)


def fits(o: str, d: str) -> bool:
    """``o`` can stand on or in ``d``: its footprint inside ``d``'s support or opening (plans.md:
    a spoon or marker also goes into a mug or glass)."""
    from instruct2act.worlds.objects import CATALOGUE, FOOTPRINT

    if o == d:
        return False
    if d in ("mug", "glass"):
        return o in ("spoon", "marker")
    if d == "table":
        return True
    m = CATALOGUE[d]
    half = m.support if m.support is not None else m.inner.half
    return FOOTPRINT[o] <= min(half)


def variants(task: str) -> list[dict]:
    """Every variant of a single task (its placeholders' values)."""
    if task == "pick_place":
        return [{"o": o, "d": d} for o in GRASPABLE for d in DESTINATIONS + ("mug", "glass") if fits(o, d)]
    if task == "pick_pour":
        return [{"o": "bottle", "c": c} for c in ("glass", "mug", "bowl")]
    if task == "table_cleaning":
        return [{"t": "sponge"}]
    if task in ("pick_give", "pick_up"):
        return [{"o": o} for o in GRASPABLE]
    if task == "stir":
        return [{"t": t, "c": c} for t in ("spoon", "marker") for c in ("bowl", "mug", "glass")]
    raise KeyError(task)


def _named(variant: dict) -> set[str]:
    return {v for v in variant.values() if v not in ("table", "person")}


INTO = ("in", "into", "inside")          # said of a box, bowl, mug or glass
ONTO = ("on", "onto", "ontop")           # said of a tray, plate or the table


def _says(s: str, variant: dict, defaults: dict) -> bool:
    """Phrasing ``s`` says every placeholder whose value is not the default, with a preposition that fits."""
    if not all("{" + k + "}" in s for k, v in variant.items() if defaults.get(k) != v):
        return False
    d = variant.get("d")
    if d is not None and "{d}" in s:
        before = s[:s.index("{d}")].split()
        word = before[-2].lower() if len(before) >= 2 else ""
        if word in INTO and d in ("tray", "plate", "table") or word in ONTO and d in ("box", "bowl", "mug", "glass"):
            return False
    return True


def _phrasing(rng, options: list[str], task: str, variant: dict) -> str:
    """A phrasing that says every placeholder whose value is not the task's default, filled in."""
    defaults = DEFAULTS.get(task, {})
    ok = [s for s in options if _says(s, variant, defaults)]
    return ok[int(rng.integers(len(ok)))].format(**variant)


def load_tasks(path: Path = DATA) -> dict:
    return yaml.safe_load(path.read_text())


def sentences(spec: dict | None = None) -> list[tuple[str, str, str]]:
    """(split, task, text) of every hand-written phrasing, filled with the first variant it fits
    (a chain's frame with the first clause form of each of its first kinds): what the near-twin
    check compares with the parser's material."""
    spec = load_tasks() if spec is None else spec
    out = []
    for split in ("dev", "test"):
        for task in SINGLE:
            for ph in spec[task][split]:
                v = next(v for v in variants(task) if _says(ph, v, DEFAULTS.get(task, {})))
                out.append((split, task, ph.format(**v)))
            for ph in spec["clauses"][task][split]:
                v = next(v for v in variants(task) if _says(ph, v, DEFAULTS.get(task, {})))
                out.append((split, f"clause:{task}", ph.format(**v)))
        for task in ("chain2", "chain3"):
            kinds = ("pick_place", "pick_give", "table_cleaning")
            fill = {}
            for slot, kind in zip("ABC", kinds):
                ph = spec["clauses"][kind][split][0]
                v = next(v for v in variants(kind) if _says(ph, v, DEFAULTS.get(kind, {})))
                fill[slot] = ph.format(**v)
            for ph in spec[task][split]:
                out.append((split, task, ph.format(**fill)))
    return out


def draw(task: str, rng, spec: dict, split: str) -> tuple[list[str], str, set[str]]:
    """(gold plan, instruction, objects named) of one draw of ``task`` from ``split``'s phrasings."""
    if task in SINGLE:
        v = variants(task)[int(rng.integers(len(variants(task))))]
        gold = [s.format(**v) for s in PLANS[task]]
        return gold, _phrasing(rng, spec[task][split], task, v), _named(v)
    n = int(task[-1])
    for _ in range(100):
        # templates of different kinds; a pick-up, which keeps the object held, only last
        kinds = list(rng.choice(SINGLE[:5], size=n - 1, replace=False))
        last = [k for k in SINGLE if k not in kinds]
        kinds.append(last[int(rng.integers(len(last)))])
        vs = [variants(k)[int(rng.integers(len(variants(k))))] for k in kinds]
        named = [_named(v) for v in vs]
        if sum(len(x) for x in named) == len(set().union(*named)):     # no object in two templates
            break
    gold = [s.format(**v) for k, v in zip(kinds, vs) for s in PLANS[k]]
    clauses = {k: _phrasing(rng, spec["clauses"][k][split], k, v) for k, v in zip(kinds, vs)}
    frame = spec[task][split][int(rng.integers(len(spec[task][split])))]
    text = frame.format(**dict(zip("ABC", (clauses[k] for k in kinds))))
    return gold, text[0].upper() + text[1:], set().union(*named)


def trial(task: str, k: int, seed: int, spec: dict, split: str = "dev", layout: str = "wide") -> dict:
    """Trial ``k`` of ``task``: its world overrides, instruction and gold plan (all from the split's seed)."""
    from instruct2act.worlds.objects import FOOTPRINT
    from instruct2act.worlds.scene import OBJECT_NAMES, load_scene
    from instruct2act.worlds.splits import split_rng

    rng = split_rng(split, seed, TASKS.index(task), k)
    gold, text, used = draw(task, rng, spec, split)
    if layout == "wide":
        from instruct2act.worlds.errors import SceneError

        others = [n for n in OBJECT_NAMES if n not in used]
        base = load_scene(LAYOUTS[layout])
        for _ in range(LAYOUT_TRIES):
            # a draw whose table cannot be laid (too much on it) is drawn again from the stream
            n = int(rng.integers(DISTRACTORS[0], DISTRACTORS[1] + 1))
            keep = sorted(used) + [str(x) for x in rng.choice(others, size=n, replace=False)]
            hand = [round(float(rng.uniform(*HAND_X)), 4), *base.hand_over.centre[1:]]
            overrides = {"only": keep, "hand_over": {"centre": hand}}
            world_seed = int(rng.integers(1 << 30))
            try:
                load_scene(LAYOUTS[layout], overrides).sample(world_seed)
                break
            except SceneError:
                continue
        else:
            raise BenchError(f"{task} trial {k}: no table with {', '.join(sorted(used))} and {DISTRACTORS[0]} "
                             f"distractors could be laid in {LAYOUT_TRIES} draws")
    else:
        base = load_scene("tabletop")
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
        overrides = {"objects": objects}
        world_seed = int(rng.integers(1 << 30))
    return {"task": task, "trial": k, "split": split, "layout": layout, "world_seed": world_seed,
            "instruction": text, "gold": gold, "overrides": overrides}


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
    if not bad and summary.get("collateral"):
        return "collateral", "disturbed what the plan does not name: " + ", ".join(summary["collateral"])
    why = "the tree succeeded; the world's checks did not: " + ", ".join(bad)
    if summary.get("collisions"):
        why += "; collision: " + ", ".join(summary["collisions"])
    return "motion", why


class BenchError(ValueError):
    exit_code = 2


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
    mission = Mission(path=DATA, name=name, scene=LAYOUTS[t.get("layout", "wide")], seed=t["world_seed"],
                      overrides=t["overrides"],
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
    row = {k: t[k] for k in ("task", "trial", "split", "layout", "world_seed", "instruction", "gold")}
    row.update(success=bool(summary["success"]), plan=summary.get("plan"), parse_s=summary.get("parse_s", 0.0),
               sim_s=summary.get("sim_s", 0.0), wall_s=summary.get("wall_s", 0.0), checks=summary.get("checks", {}),
               collisions=summary.get("collisions", []), collateral=summary.get("collateral", []))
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
    lines = [f"mode: {res['mode']}, split: {res.get('split', 'dev')}, layout: {res.get('layout', 'wide')}", head]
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
    ap.add_argument("--split", choices=("dev", "test"), default="dev",
                    help="dev (default: tune and debug on it) or test (the published figures; never tune on it): "
                         "disjoint seeds and phrasings")
    ap.add_argument("--layout", choices=tuple(LAYOUTS), default="wide",
                    help="wide (default: tabletop_wide, objects anywhere the arm works) or tabletop (the old "
                         "+-6 cm around the usual spots)")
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
    trials = [trial(task, k, a.seed, spec, a.split, a.layout) for task in tasks for k in range(a.trials)]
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
    res["split"], res["layout"] = a.split, LAYOUTS[a.layout]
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
