"""`instruct2act train detector`: YOLOv8-n from its architecture file on the world's own renders.

No pretrained weights: the network starts from ``yolov8n.yaml`` (random
initialisation, fixed seed), so nothing is fetched. Runs on the CPU with fp32
(``amp=False``: the AMP check would download a model), plots off, and can be
resumed (``--resume``) after an interruption or continued from earlier weights
(``--init``) for a longer schedule. The best checkpoint is copied to
``perception/weights/`` and its figures written to the model card.
"""
from __future__ import annotations

import argparse
import json
import shutil
import time
from pathlib import Path

from .detector import DEFAULT_WEIGHTS, DetectorError
from .offline import DATA_DIR

RUN_NAME = "detector"


def build_parser(prog: str) -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0])
    p.add_argument("--data", default=str(DATA_DIR / "detector"), help="dataset folder (rendered there if missing)")
    p.add_argument("--scenes", type=int, default=300, help="training scenes to render (each gives several views)")
    p.add_argument("--val-scenes", type=int, default=40, help="validation scenes (never in training)")
    p.add_argument("--views", type=int, default=4, help="views per scene")
    p.add_argument("--render", action="store_true", help="render the dataset again even if it exists")
    p.add_argument("--epochs", type=int, default=40)
    p.add_argument("--minutes", type=float, default=None,
                   help="wall-clock budget; ultralytics then fits the epochs and the schedule to it")
    p.add_argument("--imgsz", type=int, default=320)
    p.add_argument("--batch", type=int, default=16)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--device", default="cpu")
    p.add_argument("--resume", action="store_true", help="continue the interrupted run from its last.pt")
    p.add_argument("--init", default=None, help="start from these local weights instead of random (longer schedules)")
    p.add_argument("--out", default=str(DEFAULT_WEIGHTS), help="where the best weights are copied")
    p.add_argument("--run", default=str(DATA_DIR / "runs" / RUN_NAME), help="ultralytics run directory (checkpoints)")
    p.add_argument("--calib-scenes", type=int, default=60, help="scenes for the analyzer's centre correction")
    p.add_argument("--no-card", action="store_true", help="do not rewrite MODEL_CARD.md beside --out")
    return p


def train(data_yaml: Path, *, epochs: int, imgsz: int = 320, batch: int = 16, workers: int = 2, seed: int = 0,
          device: str = "cpu", minutes: float | None = None, resume: bool = False, init: str | None = None,
          project: Path = DATA_DIR / "runs", name: str = RUN_NAME) -> Path:
    """Train and return the run directory (``weights/best.pt`` inside)."""
    from .offline import yolo_class

    YOLO = yolo_class()
    project = Path(project).resolve()  # ultralytics nests a relative project under its runs dir
    run_dir = project / name
    last = run_dir / "weights" / "last.pt"
    if resume:
        if not last.is_file():
            raise DetectorError(f"nothing to resume: {last} does not exist (train without --resume first)")
        YOLO(str(last)).train(resume=True)
        return run_dir
    if init is not None:
        if not Path(init).is_file():
            raise DetectorError(f"--init weights not found: {init}")
        model = YOLO(str(Path(init).resolve()), task="detect")
    else:
        model = YOLO("yolov8n.yaml", task="detect")  # architecture only: random weights
    args = dict(
        data=str(data_yaml), epochs=epochs, imgsz=imgsz, batch=batch, workers=workers, seed=seed,
        # pretrained=False would make ultralytics rebuild random weights and ignore --init
        deterministic=True, device=device, amp=False, plots=False,
        pretrained=str(Path(init).resolve()) if init is not None else False,
        project=str(project), name=name, exist_ok=True, cache="ram", patience=1000,
        # short schedules from scratch: one warm-up epoch, an optimiser step every batch
        warmup_epochs=1.0, nbs=batch, close_mosaic=max(1, min(10, epochs // 5)), verbose=True,
    )
    if minutes is not None:
        args["time"] = minutes / 60.0
    model.train(**args)
    return run_dir


def _metrics(run_dir: Path) -> dict:
    """The last epoch's row of ultralytics' results.csv."""
    import csv

    rows = list(csv.DictReader(open(run_dir / "results.csv")))
    if not rows:
        return {}
    row = {k.strip(): v for k, v in rows[-1].items()}
    return {"epochs": len(rows),
            "map50": float(row["metrics/mAP50(B)"]), "map50_95": float(row["metrics/mAP50-95(B)"]),
            "precision": float(row["metrics/precision(B)"]), "recall": float(row["metrics/recall(B)"])}


def main(argv: list[str], prog: str) -> int:
    a = build_parser(prog).parse_args(argv)
    from . import dataset

    root = Path(a.data)
    if a.render or not (root / "data.yaml").is_file():
        dataset.render_dataset(root, n_scenes=a.scenes, n_val_scenes=a.val_scenes, views=a.views, seed=a.seed)
    info = json.loads((root / "info.json").read_text())
    t0 = time.time()
    run_dir = train(root / "data.yaml", epochs=a.epochs, imgsz=a.imgsz, batch=a.batch, workers=a.workers,
                    seed=a.seed, device=a.device, minutes=a.minutes, resume=a.resume, init=a.init,
                    project=Path(a.run).parent, name=Path(a.run).name)
    wall = time.time() - t0
    best = run_dir / "weights" / "best.pt"
    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(best, out)
    m = _metrics(run_dir)
    if not a.no_card:
        # the analyzer's per-class centre correction: geometry only (oracle boxes on training scenes)
        from .analyzer import OFFSETS_FILE, calibrate_centre_offsets

        calibrate_centre_offsets(n_scenes=a.calib_scenes, views=4, seed=a.seed, path=out.parent / OFFSETS_FILE.name)
    print(f"weights: {out} ({out.stat().st_size / 1e6:.1f} MB); val mAP50 {m.get('map50', float('nan')):.3f}, "
          f"mAP50-95 {m.get('map50_95', float('nan')):.3f} after {m.get('epochs')} epochs, {wall / 60:.1f} min")
    if not a.no_card:
        cmd = " ".join(["instruct2act train detector"] + argv)
        write_card(out.parent / "MODEL_CARD.md", out, info, m, cmd, a, wall)
    return 0


def write_card(path: Path, weights: Path, info: dict, m: dict, cmd: str, a: argparse.Namespace, wall: float) -> None:
    """The model card: data, schedule, command, seed, validation figures."""
    text = f"""# YOLOv8-n for the tabletop world (`{weights.name}`)

Detects the {len(info['names'])} object classes of the tabletop scenes in the Gen3 wrist camera's
320 x 240 RGB frames. Trained from the architecture file `yolov8n.yaml` (random
initialisation, no pretrained weights) on renders of this project's own world.

| | |
| --- | --- |
| classes | {', '.join(info['names'])} |
| training data | {info['train_images']} images from {info['train_scenes']} randomised scenes |
| validation data | {info['val_images']} images from {info['val_scenes']} other scenes |
| render seed | {info['seed']} |
| image size | {a.imgsz}, batch {a.batch}, fp32, CPU |
| epochs run | {m.get('epochs')} ({wall / 60:.1f} min wall on this machine) |
| training seed | {a.seed} |
| val mAP50 | {m.get('map50', float('nan')):.3f} |
| val mAP50-95 | {m.get('map50_95', float('nan')):.3f} |
| val precision / recall | {m.get('precision', float('nan')):.3f} / {m.get('recall', float('nan')):.3f} |
| size | {weights.stat().st_size / 1e6:.1f} MB |

Command (regenerates these weights and `centre_offsets.json`, the analyzer's per-class
centre correction; the data are rendered first if missing):

    {cmd}

The held-out figures (other scenes again, plus 3-D localisation error and
time per frame) come from `instruct2act bench perception`.

Data: each scene draws a random subset of the objects with random poses, light
direction and colour jitter, distractor blocks, and the arm in poses it really
takes (observation poses, approaches from above, close-ups with the fingers in
view). Boxes come from the segmentation mask; scenes never cross the split.
"""
    path.write_text(text)
