"""`instruct2act bench perception`: the environment analyzer on held-out renders.

Scenes are drawn from a seed the training data never used, so the detector has
seen none of them. Figures:

- ``map50``, ``map50_95``: ultralytics' box mAP of the detector on those renders;
- ``loc_err_cm_median``, ``loc_err_cm_p95``: 3-D distance between ``locate(o)``
  and the object's true centre (half its height above its bottom centre), for
  every object wholly in view whose detection ``locate`` accepted;
  ``locate_recall`` is the share of such objects it found at all. Wholly in
  view: its box clear of the image border and none of its pixels next to the
  robot's own gripper (both from the ground-truth segmentation). Objects the
  gripper partly covers are counted apart (``partial_*``): their visible part
  is not centred on them, the analyzer flags them ``partial`` and ``scan``
  looks again from a pose aimed at them; ``partial_flagged`` is the share of
  them the analyzer flagged from its own self-filter;
- ``detect_ms_median``, ``detect_ms_p95``: wall time of one ``detect`` call on a
  320 x 240 frame (pre-processing, network, NMS) on this CPU;
- ``empty_views``, ``empty_false_positives``: views with no object in them (the
  arm near its home pose seeing the white background, the bare table), and how
  many detections at or above ``--conf`` the detector reported in them;
  ``distractor_views``, ``distractor_false_positives``: the same for views whose only
  things are distractor blocks (coloured boxes and cylinders of no class);
- the same localisation figures with the segmentation ORACLE instead of the
  detector (``oracle_*``), which isolates the geometry's own error.

Every available inference backend (``--backends``: torch, onnx, openvino) runs on
the same views in the same pass, interleaved, so their times share the machine's
state and their figures the renders: per backend (``backends.<name>``) the time
per frame, the localisation figures, the empty-view false positives, and
``map50_at_conf``: box mAP50 of the detections the backend returns at its own
threshold (0.25), matched to the labels by ultralytics' own matcher, the same for
every backend. ``map50`` / ``map50_95`` are ultralytics' validation of the torch
weights (the model card's figure). The processor and thread counts are recorded; the
ONNX Runtime session runs on one thread, as the detector always runs it.

A PNG grid of example detections is written beside the JSON (or to ``--png``).
"""
from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

import numpy as np

from .analyzer import EnvironmentAnalyzer, box_inside
from .selfmask import SelfFilter
from .detector import DEFAULT_WEIGHTS, OracleDetector, YoloDetector
from .offline import DATA_DIR

BENCH_SEED = 1000  # training renders use seeds 0 (train) and 1 (val)


def build_parser(prog: str) -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0])
    p.add_argument("--weights", default=str(DEFAULT_WEIGHTS), help="detector weights (local file)")
    p.add_argument("--scenes", type=int, default=60, help="held-out scenes")
    p.add_argument("--views", type=int, default=4, help="views per scene (at least 200 views in all by default)")
    p.add_argument("--seed", type=int, default=BENCH_SEED)
    p.add_argument("--conf", type=float, default=0.5, help="confidence locate needs")
    p.add_argument("--backends", default="all", help="comma-separated inference backends to compare "
                   "(torch, onnx, openvino; default: every one installed)")
    p.add_argument("--empty-views", type=int, default=40, help="object-free views for the false-positive count")
    p.add_argument("--no-depth-noise", action="store_true",
                   help="localise on the renderer's exact depth instead of the wrist sensor's noisy one")
    p.add_argument("--png", default=None, help="grid of example detections (default: beside --json, else data dir)")
    p.add_argument("--json", metavar="OUT", help="also write the figures as JSON to OUT")
    return p


def _percentiles(errs: list[float]) -> tuple[float, float]:
    if not errs:
        return float("nan"), float("nan")
    a = np.asarray(errs) * 100.0
    return float(np.median(a)), float(np.percentile(a, 95))


def cpu_name() -> str:
    import platform

    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _map50(records) -> float:
    """Box mAP50 of ``records`` [(predictions (n, 6: box, conf, cls), labels (m, 5: cls, box))]
    with ultralytics' own matcher and AP (the validator's, at the detector's threshold)."""
    import torch

    from .offline import configure

    configure()
    from ultralytics.models.yolo.detect import DetectionValidator
    from ultralytics.utils.metrics import ap_per_class, box_iou

    v = DetectionValidator.__new__(DetectionValidator)
    v.iouv = torch.linspace(0.5, 0.95, 10)
    tps, confs, pcls, tcls = [], [], [], []
    for pred, lab in records:
        pred = torch.as_tensor(pred, dtype=torch.float32).reshape(-1, 6)
        lab = torch.as_tensor(lab, dtype=torch.float32).reshape(-1, 5)
        tcls.append(lab[:, 0].numpy())
        if len(pred) == 0:
            continue
        if len(lab):
            correct = v.match_predictions(pred[:, 5], lab[:, 0], box_iou(lab[:, 1:], pred[:, :4])).numpy()
        else:
            correct = np.zeros((len(pred), 10), bool)
        tps.append(correct)
        confs.append(pred[:, 4].numpy())
        pcls.append(pred[:, 5].numpy())
    if not tps:
        return 0.0
    out = ap_per_class(np.concatenate(tps), np.concatenate(confs), np.concatenate(pcls), np.concatenate(tcls))
    ap = out[5]
    return float(ap[:, 0].mean()) if len(ap) else 0.0


def _empty_views(n: int, seed: int, world) -> tuple[list, list]:
    """Frames with no object of a class in them, from the training data's own view sampler with
    another seed: ``n`` that show only the background, the table, its dirt and the arm (the
    home pose's white view, the bare table), and up to ``n`` that also show distractor blocks."""
    from .dataset import iter_views

    bare, blocks = [], []
    for _, view in iter_views(8 * n, 2, seed, world=world, negatives=True):
        if view.boxes or not (view.kind == "home" or not view.centres):
            continue
        f = view.frame
        f.rgb = view.rgb
        if (np.unique(f.seg) >= world.static_bodies).any():
            if len(blocks) < n:
                blocks.append(f)
        elif len(bare) < n:
            bare.append(f)
        if len(bare) >= n and len(blocks) >= n:
            break
    return bare, blocks


def evaluate(weights: str | Path = DEFAULT_WEIGHTS, scenes: int = 60, views: int = 4, seed: int = BENCH_SEED,
             conf: float = 0.5, png: str | Path | None = None, progress: bool = True,
             backends: list[str] | None = None, empty_views: int = 40, depth_noise: bool = True) -> dict:
    """Run the benchmark and return its figures (the JSON object)."""
    import cv2
    import torch
    from tqdm import tqdm

    from .dataset import RenderWorld, write_view, class_names, iter_views
    from .detector import available_backends

    backends = backends or available_backends()
    dets = {b: YoloDetector(weights, backend=b) for b in backends}
    det = dets.get("torch") or YoloDetector(weights, backend="torch")
    names = class_names()
    per = {b: dict(errs=[], times=[], found=0, records=[], fp=0, fp_blocks=0) for b in backends}
    oerrs, perrs, rerrs, shown = [], [], [], []
    wanted = cut = flagged = false_flags = 0
    with tempfile.TemporaryDirectory(prefix="i2a-bench-") as tmp:
        root = Path(tmp)
        for sub in ("images/val", "labels/val"):
            (root / sub).mkdir(parents=True)
        k = 0
        world = RenderWorld()
        if depth_noise:             # the wrist sensor's depth, as World's camera gives it
            from instruct2act.worlds.camera import DepthNoise
            world.camera.noise = DepthNoise(seed=seed)
        sf = SelfFilter(world.robot.kin)
        for _, view in tqdm(iter_views(scenes, views, seed, world=world), total=scenes * views,
                            desc="held-out views", unit="view", disable=not progress):
            f = view.frame
            f.rgb = view.rgb  # the jittered image is what the detector sees
            write_view(root, "val", f"v{k:05d}", view)
            k += 1
            got = {}
            for b in backends[k % len(backends):] + backends[:k % len(backends)]:   # rotate the order
                t0 = time.perf_counter()
                got[b] = dets[b].detect(f)
                per[b]["times"].append(time.perf_counter() - t0)
                per[b]["records"].append((
                    [[*d.box, d.confidence, names.index(d.name)] for d in got[b]],
                    [[c, x1, y1, x2, y2] for c, x1, y1, x2, y2 in view.boxes]))
            an = {b: EnvironmentAnalyzer(lambda: f, dets[b], conf=conf, self_filter=sf) for b in backends}
            first = backends[0]
            oracle = EnvironmentAnalyzer(lambda: f, OracleDetector(view.names.get), conf=0.0, self_filter=sf)
            odets = oracle.detector.detect(f)
            near_robot = cv2.dilate((f.seg == view.robot_id).astype(np.uint8), np.ones((5, 5), np.uint8)) > 0
            body = {n: b for b, n in view.names.items()}
            for od in odets:
                if od.name not in view.centres or not box_inside(od.box, f.intrinsics.width, f.intrinsics.height):
                    continue
                truth = view.centres[od.name]
                if (near_robot & (f.seg == body[od.name])).any():  # partly under the gripper
                    cut += 1
                    hit = an[first].choose(od.name, got[first], f)
                    if hit is not None:
                        flagged += hit.partial
                        perrs.append(float(np.linalg.norm(hit.position - truth)))
                        if hit.partial:
                            again = _look_again(world, an[first], od.name, hit)
                            if again is not None:
                                rerrs.append(float(np.linalg.norm(again.position - truth)))
                    continue
                o = oracle.choose(od.name, odets, f)
                if o is not None:
                    oerrs.append(float(np.linalg.norm(o.position - truth)))
                wanted += 1
                for b in backends:
                    hit = an[b].choose(od.name, got[b], f)
                    if hit is not None:
                        per[b]["found"] += 1
                        if b == first:
                            false_flags += hit.partial
                        per[b]["errs"].append(float(np.linalg.norm(hit.position - truth)))
            if len(shown) < 16 and (k % 3 == 0):
                shown.append((view.rgb, got[first]))
        empties, blocks = _empty_views(empty_views, seed + 500, world)
        for frames, key in ((empties, "fp"), (blocks, "fp_blocks")):
            for f in frames:
                for b in backends:
                    per[b][key] += sum(d.confidence >= conf for d in dets[b].detect(f))
        world.close()
        (root / "data.yaml").write_text(f"path: {root}\ntrain: images/val\nval: images/val\nnames:\n"
                                        + "".join(f"  {i}: {n}\n" for i, n in enumerate(names)))
        metrics = det.model.val(data=str(root / "data.yaml"), imgsz=det.imgsz, batch=16, device="cpu",
                                plots=False, verbose=False, project=str(root / "runs"), name="val", workers=0)
    first = backends[0]
    med, p95 = _percentiles(per[first]["errs"])
    omed, op95 = _percentiles(oerrs)
    pmed, pp95 = _percentiles(perrs)
    rmed, rp95 = _percentiles(rerrs)
    table = {}
    for b in backends:
        bm, bp = _percentiles(per[b]["errs"])
        t = np.asarray(per[b]["times"]) * 1000.0
        table[b] = {"detect_ms_median": float(np.median(t)), "detect_ms_p95": float(np.percentile(t, 95)),
                    "map50_at_conf": _map50(per[b]["records"]),
                    "located": per[b]["found"], "loc_err_cm_median": bm, "loc_err_cm_p95": bp,
                    "empty_false_positives": per[b]["fp"], "distractor_false_positives": per[b]["fp_blocks"]}
    out = {
        "backend": first,
        "map50": float(metrics.box.map50), "map50_95": float(metrics.box.map),
        "loc_err_cm_median": med, "loc_err_cm_p95": p95,
        "detect_ms_median": table[first]["detect_ms_median"], "detect_ms_p95": table[first]["detect_ms_p95"],
        "views": k, "objects_in_view": wanted, "located": per[first]["found"],
        "locate_recall": per[first]["found"] / wanted if wanted else float("nan"),
        "empty_views": len(empties), "empty_false_positives": per[first]["fp"],
        "distractor_views": len(blocks), "distractor_false_positives": per[first]["fp_blocks"],
        "oracle_loc_err_cm_median": omed, "oracle_loc_err_cm_p95": op95,
        "whole_flagged_partial": false_flags,
        "partial_objects": cut, "partial_located": len(perrs),
        "partial_flagged": flagged / len(perrs) if perrs else float("nan"),
        "partial_loc_err_cm_median": pmed, "partial_loc_err_cm_p95": pp95,
        "reobserved": len(rerrs), "reobserved_loc_err_cm_median": rmed, "reobserved_loc_err_cm_p95": rp95,
        "conf": conf, "seed": seed, "weights": str(Path(weights).name), "depth_noise": depth_noise,
        "cpu": cpu_name(), "torch_threads": torch.get_num_threads(),
        "backends": table,
    }
    if png is not None:
        save_grid(png, shown)
        out["png"] = str(png)
    return out


def _look_again(world, an: EnvironmentAnalyzer, name: str, hit):
    """What ``scan`` does with a partly seen object: one more look from a pose aimed at its estimate.

    The render world has no physics, so the arm is put at that pose (the scan
    gets there with a ruckig joint move) and then back, leaving the view
    sequence unchanged. None when the pose is out of reach or nothing is seen.
    """
    from instruct2act.worlds.errors import UnreachableError

    from .analyzer import observation_pose

    robot = world.robot
    q0, opening = robot.q.copy(), robot.gripper.opening
    try:
        robot.reset(observation_pose(robot.kin, tuple(hit.position[:2]), q0=q0))
    except UnreachableError:
        return None
    try:
        again = an.look_again(name, hit, frame=world.camera.capture())
    finally:
        robot.reset(q0, opening=opening)
    return None if again is hit else again


def save_grid(path: str | Path, shown, cols: int = 4) -> None:
    """Example detections, drawn with OpenCV (no font download), 4 per row."""
    import cv2

    tiles = []
    for rgb, dets in shown:
        im = np.ascontiguousarray(rgb[..., ::-1])
        for d in dets:
            x1, y1, x2, y2 = (int(round(v)) for v in d.box)
            cv2.rectangle(im, (x1, y1), (x2, y2), (0, 255, 0), 1)
            cv2.putText(im, f"{d.name} {d.confidence:.2f}", (x1 + 1, max(9, y1 + 9)), cv2.FONT_HERSHEY_SIMPLEX,
                        0.32, (0, 0, 255), 1, cv2.LINE_AA)
        tiles.append(im)
    if not tiles:
        return
    while len(tiles) % cols:
        tiles.append(np.zeros_like(tiles[0]))
    grid = np.vstack([np.hstack(tiles[i:i + cols]) for i in range(0, len(tiles), cols)])
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    cv2.imwrite(str(path), grid)


def main(argv: list[str], prog: str) -> int:
    a = build_parser(prog).parse_args(argv)
    png = a.png or (str(Path(a.json).with_suffix(".png")) if a.json else str(DATA_DIR / "bench" / "detections.png"))
    from .detector import BACKENDS, DetectorError, available_backends

    chosen = None
    if a.backends != "all":
        chosen = [b.strip() for b in a.backends.split(",") if b.strip()]
        bad = [b for b in chosen if b not in BACKENDS]
        if bad or not chosen:
            raise DetectorError(f"--backends: unknown {', '.join(bad) or 'empty list'} (choose from {', '.join(BACKENDS)})")
        missing = [b for b in chosen if b not in available_backends()]
        if missing:
            raise DetectorError(f"--backends: {', '.join(missing)} not installed (available: {', '.join(available_backends())})")
    out = evaluate(a.weights, a.scenes, a.views, a.seed, a.conf, png, backends=chosen, empty_views=a.empty_views,
                   depth_noise=not a.no_depth_noise)
    width = max(len(k) for k in out)
    for key, value in out.items():
        if key == "backends":
            continue
        print(f"{key.ljust(width)}  {value:.4g}" if isinstance(value, float) else f"{key.ljust(width)}  {value}")
    cols = ("detect_ms_median", "detect_ms_p95", "map50_at_conf", "located", "loc_err_cm_median",
            "loc_err_cm_p95", "empty_false_positives", "distractor_false_positives")
    print(f"\nbackends on {out['cpu']} ({out['torch_threads']} torch threads; onnx one thread, as the detector runs it; "
          f"openvino its runtime's default):")
    print("  " + "backend".ljust(10) + "".join(c.rjust(len(c) + 2) for c in cols))
    for b, row in out["backends"].items():
        print("  " + b.ljust(10) + "".join((f"{row[c]:.4g}" if isinstance(row[c], float) else str(row[c]))
                                         .rjust(len(c) + 2) for c in cols))
    if a.json:
        Path(a.json).parent.mkdir(parents=True, exist_ok=True)
        Path(a.json).write_text(json.dumps(out, indent=1) + "\n")
    return 0
