"""`instruct2act bench dirt`: the dirt finder (``perception.dirt``) as the wipe leaf uses it.

Per trial (``--split dev|test``; seeds from ``worlds.splits``): the ``tabletop_wide`` table with
the sponge and 3-6 other objects anywhere, the spill anywhere on the free table in one of its
shapes and colours. The arm takes the wipe leaf's views in turn (``Wipe.VIEWS``, put there
directly: this measures seeing, not moving) until one shows dirt, then the view from above the
spill (``Wipe.spill``), as the leaf does. Figures, against the spill's true marks: found (any dirt
seen), recall (marks with a dirt cell within 1.5 cm), stray cells (dirt cells farther than 2 cm
from every mark), the spill's centre error, and cover (marks inside the area the leaf would wipe).
"""
from __future__ import annotations

import argparse
import json
import statistics
from pathlib import Path

import numpy as np


class BenchError(ValueError):
    exit_code = 2


def run_one(seed: int, rng, backend: str = "yolo") -> dict:
    from instruct2act.perception.analyzer import EnvironmentAnalyzer, observation_pose
    from instruct2act.worlds.errors import SceneError, UnreachableError
    from instruct2act.worlds.scene import OBJECT_NAMES
    from instruct2act.worlds.world import World

    from .builtin import Wipe

    others = [n for n in OBJECT_NAMES if n != "sponge"]
    for _ in range(40):
        only = ["sponge", *map(str, rng.choice(others, size=int(rng.integers(3, 7)), replace=False))]
        try:
            w = World("tabletop_wide", seed=seed, overrides={"only": only})
            break
        except SceneError:
            seed = int(rng.integers(1 << 30))
    else:
        raise BenchError("no table could be laid")
    with w:
        an = EnvironmentAnalyzer.for_world(w, backend)
        marks = np.array(w.layout.dirt_marks)

        def look(xy):
            try:
                q = observation_pose(w.robot.kin, tuple(xy), q0=w.robot.q, **Wipe.VIEW)
            except UnreachableError:
                return False
            w.robot.reset(q)
            an.remember_dirt()
            return True
        views = 0
        for xy in Wipe.VIEWS:
            views += look(xy)
            if len(an.dirt_seen()):
                break
        row = {"seed": seed, "shape": w.layout.dirt_shape, "colour": w.layout.dirt_colour, "marks": len(marks), "views": views,
               "found": bool(len(an.dirt_seen()))}
        if row["found"]:
            look(Wipe.spill(an.dirt_seen()).mean(axis=0))
            cells = Wipe.spill(an.dirt_seen())
        else:
            cells = np.zeros((0, 2))
        if len(cells):
            d = np.linalg.norm(marks[:, None] - cells[None], axis=-1)
            lo, hi = cells.min(axis=0) - Wipe.MARGIN, cells.max(axis=0) + Wipe.MARGIN
            row.update(recall=float((d.min(axis=1) <= 0.015).mean()), stray=float((d.min(axis=0) > 0.02).mean()),
                       centre_err_cm=100 * float(np.linalg.norm(cells.mean(axis=0) - marks.mean(axis=0))),
                       cover=float(((marks >= lo) & (marks <= hi)).all(axis=1).mean()))
        else:
            row.update(recall=0.0, stray=0.0, centre_err_cm=None, cover=0.0)
    return row


def summarise(rows: list[dict]) -> dict:
    found = [r for r in rows if r["found"]]
    errs = [r["centre_err_cm"] for r in found]
    return {"trials": len(rows), "found": len(found),
            "recall_mean": statistics.mean(r["recall"] for r in rows),
            "stray_mean": statistics.mean(r["stray"] for r in found) if found else None,
            "centre_err_cm_median": statistics.median(errs) if errs else None,
            "centre_err_cm_p95": float(np.percentile(errs, 95)) if errs else None,
            "cover_mean": statistics.mean(r["cover"] for r in rows),
            "views_median": statistics.median(r["views"] for r in rows)}


def main(argv: list[str], prog: str) -> int:
    from tqdm import tqdm

    from instruct2act.worlds.splits import split_rng

    ap = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=40, help="tables to look at (default 40)")
    ap.add_argument("--split", choices=("dev", "test"), default="dev",
                    help="dev (default: tune on it) or test (the published figures)")
    ap.add_argument("--backend", choices=("yolo", "oracle"), default="oracle",
                    help="the object detector the analyzer carries (the dirt finder does not use it; default oracle)")
    ap.add_argument("--json", metavar="OUT", help="also write the figures and every trial as JSON")
    ap.add_argument("--no-progress", action="store_true")
    a = ap.parse_args(argv)
    if a.trials < 1:
        raise BenchError(f"--trials must be at least 1 (got {a.trials})")
    rows = []
    for k in tqdm(range(a.trials), desc=f"bench dirt ({a.split})", unit="table", disable=a.no_progress):
        rng = split_rng(a.split, 7, k)
        rows.append(run_one(int(rng.integers(1 << 30)), rng, a.backend))
    res = {"split": a.split, **summarise(rows)}
    print(f"split: {res['split']}, {res['trials']} tables of tabletop_wide")
    print(f"found {res['found']}/{res['trials']}; recall {res['recall_mean']:.3f}; stray cells "
          f"{res['stray_mean'] if res['stray_mean'] is None else round(res['stray_mean'], 3)}; centre error median "
          f"{res['centre_err_cm_median']} cm, p95 {res['centre_err_cm_p95']} cm; cover {res['cover_mean']:.3f}; "
          f"views median {res['views_median']}")
    by = {}
    for r in rows:
        by.setdefault(r["colour"], []).append(r["recall"])
    print("recall by colour: " + ", ".join(f"{c} {statistics.mean(v):.2f} ({len(v)})" for c, v in sorted(by.items())))
    by = {}
    for r in rows:
        by.setdefault(r["shape"], []).append(r["recall"])
    print("recall by shape: " + ", ".join(f"{c} {statistics.mean(v):.2f} ({len(v)})" for c, v in sorted(by.items())))
    if a.json:
        Path(a.json).parent.mkdir(parents=True, exist_ok=True)
        Path(a.json).write_text(json.dumps({**res, "runs": rows}, indent=1) + "\n")
    return 0
