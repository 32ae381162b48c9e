"""Object detectors over wrist-camera frames.

Two backends with one interface, ``detect(frame) -> list[Detection]``:

- :class:`YoloDetector`: the project's YOLOv8-n, trained on the world's own
  renders (``instruct2act train detector``), loaded from a local file only;
- :class:`OracleDetector`: boxes read off the simulator's segmentation mask.
  It is an ORACLE (ground truth no real camera has), for tests and for
  ablations that separate detection errors from geometry errors.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Protocol, Sequence

import numpy as np

from .geometry import Box

WEIGHTS_DIR = Path(__file__).resolve().parent / "weights"
DEFAULT_WEIGHTS = WEIGHTS_DIR / "yolov8n_tabletop.pt"


class DetectorError(ValueError):
    """Bad detector input (missing weights file, unknown class); exit code 2."""

    exit_code = 2


@dataclass(frozen=True)
class Detection:
    """One detected object: class name, confidence in [0, 1], box (x1, y1, x2, y2) in pixels."""

    name: str
    confidence: float
    box: Box

    @property
    def area(self) -> float:
        return max(0.0, self.box[2] - self.box[0]) * max(0.0, self.box[3] - self.box[1])


class Detector(Protocol):
    names: tuple[str, ...]

    def detect(self, frame) -> list[Detection]: ...


def _rgb(frame) -> np.ndarray:
    return frame.rgb if hasattr(frame, "rgb") else np.asarray(frame)


class YoloDetector:
    """YOLOv8-n from a local weights file; never downloads.

    ``detect`` takes a ``worlds.camera.Frame`` or an (H, W, 3) RGB uint8 array
    and returns the detections above ``conf``, most confident first.
    """

    def __init__(self, weights: str | Path = DEFAULT_WEIGHTS, conf: float = 0.25, iou: float = 0.6,
                 imgsz: int = 320, device: str = "cpu"):
        path = Path(weights).expanduser().resolve()
        if not path.is_file():
            # ultralytics would treat a missing "*.pt" name as a download request: refuse before it can
            raise DetectorError(f"detector weights not found: {path} "
                                f"(ship them in {WEIGHTS_DIR} or run 'instruct2act train detector')")
        from .offline import yolo_class

        self.weights = path
        self.model = yolo_class()(str(path), task="detect")
        self.names = tuple(self.model.names[i] for i in sorted(self.model.names))
        self.conf, self.iou, self.imgsz, self.device = conf, iou, imgsz, device

    def detect(self, frame) -> list[Detection]:
        return self.detect_batch([frame])[0]

    def detect_batch(self, frames: Sequence) -> list[list[Detection]]:
        # ultralytics reads numpy images as BGR (OpenCV's order); the camera gives RGB
        imgs = [np.ascontiguousarray(_rgb(f)[..., ::-1]) for f in frames]
        results = self.model.predict(imgs, imgsz=self.imgsz, conf=self.conf, iou=self.iou,
                                     device=self.device, verbose=False)
        out = []
        for r in results:
            xyxy = r.boxes.xyxy.cpu().numpy()
            conf = r.boxes.conf.cpu().numpy()
            cls = r.boxes.cls.cpu().numpy().astype(int)
            dets = [Detection(self.names[c], float(p), tuple(float(x) for x in b))
                    for b, p, c in zip(xyxy, conf, cls)]
            out.append(sorted(dets, key=lambda d: -d.confidence))
        return out


class OracleDetector:
    """ORACLE backend: exact boxes from the segmentation mask, confidence 1.

    ``name_of`` maps a PyBullet body id to a name or None (e.g.
    ``World.name_of``); only names in ``names`` (default: the scene's object
    classes) count, so the robot, the table and the person are ignored, as
    are masks smaller than ``min_pixels``.
    """

    def __init__(self, name_of: Callable[[int], str | None], names: Sequence[str] | None = None,
                 min_pixels: int = 12):
        if names is None:
            from instruct2act.worlds.scene import OBJECT_NAMES as names
        self.name_of = name_of
        self.names = tuple(names)
        self.min_pixels = min_pixels

    def detect(self, frame) -> list[Detection]:
        seg = frame.seg
        dets = []
        for body in np.unique(seg):
            if body < 0:
                continue
            name = self.name_of(int(body))
            if name is None or name not in self.names:
                continue
            box = mask_box(seg == body)
            if box is not None and int((seg == body).sum()) >= self.min_pixels:
                dets.append(Detection(name, 1.0, box))
        return sorted(dets, key=lambda d: -d.area)


def mask_box(mask: np.ndarray) -> Box | None:
    """Tight box (x1, y1, x2, y2) around a boolean mask, pixel edges included; None if empty."""
    rows = np.flatnonzero(mask.any(axis=1))
    cols = np.flatnonzero(mask.any(axis=0))
    if rows.size == 0:
        return None
    return float(cols[0]), float(rows[0]), float(cols[-1] + 1), float(rows[-1] + 1)
