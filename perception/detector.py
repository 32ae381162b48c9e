"""Object detectors over wrist-camera frames.

Two detectors with one interface, ``detect(frame) -> list[Detection]``:

- :class:`YoloDetector`: the project's YOLOv8-n, trained on the world's own
  renders (``instruct2act train detector``), loaded from a local file only. It
  runs on one of three inference backends, the same weights each time:
  ``openvino`` or ``onnx`` (ONNX Runtime), exported from the shipped ``.pt`` by
  ultralytics' own ``export`` once, offline, into a cache keyed by the weights'
  hash, or ``torch`` (the ``.pt`` itself). ``auto`` takes the first available in
  ``BACKENDS``, fastest first as ``bench perception`` measured them;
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
BACKENDS = ("onnx", "openvino", "torch")     # auto's order: fastest first as bench perception measured them
FRAME_SHAPE = (240, 320)                      # the wrist camera's frames (h, w)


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


def _runtime(backend: str) -> bool:
    import importlib.util

    need = {"openvino": ("openvino",), "onnx": ("onnxruntime", "onnx"), "torch": ("torch",)}[backend]
    return all(importlib.util.find_spec(m) is not None for m in need)


def available_backends() -> list[str]:
    """The backends whose runtime is installed, in ``auto``'s order."""
    return [b for b in BACKENDS if _runtime(b)]


def _letterbox_shape(imgsz: int, frame: tuple[int, int] = FRAME_SHAPE) -> tuple[int, int]:
    """The network input ultralytics' rectangular letterbox gives a frame (the longer side to
    ``imgsz``, the other padded to a multiple of 32): an export of this fixed shape sees
    exactly the pixels the ``.pt`` sees."""
    h, w = frame
    r = imgsz / max(h, w)
    return (int(-(-round(h * r) // 32) * 32), int(-(-round(w * r) // 32) * 32))


def exported_model(weights: Path, backend: str, imgsz: int = 320) -> Path:
    """The ``backend`` export of ``weights``, made once with ultralytics' ``export`` into a cache
    beside the project's other generated data (keyed by the weights' hash and the input shape)."""
    import hashlib
    import os
    import shutil
    import tempfile

    from .offline import DATA_DIR, _writable, yolo_class

    digest = hashlib.sha256(weights.read_bytes()).hexdigest()[:16]
    shape = _letterbox_shape(imgsz)
    cache = _writable(DATA_DIR / "exports") / f"{weights.stem}-{digest}-{shape[0]}x{shape[1]}"
    target = cache / (f"{weights.stem}_openvino_model" if backend == "openvino" else f"{weights.stem}.onnx")
    if target.exists():
        return target
    cache.mkdir(parents=True, exist_ok=True)
    # exported in a private folder, then renamed into place: processes that start together
    # (bench tasks --jobs) may all export, and none reads a half-written model
    work = Path(tempfile.mkdtemp(prefix="export-", dir=cache))
    src = work / weights.name
    shutil.copyfile(weights, src)                 # ultralytics writes its export beside the source
    kwargs = dict(format=backend, imgsz=list(shape), device="cpu", verbose=False)
    if backend == "onnx":
        kwargs.update(simplify=True, dynamic=False)
    try:
        import contextlib
        import io

        YOLO = yolo_class()
        with contextlib.redirect_stdout(io.StringIO()), _quiet():
            out = Path(YOLO(str(src), task="detect").export(**kwargs))
        try:
            os.replace(out, target)
        except OSError:
            if not target.exists():
                raise
    except Exception as exc:        # noqa: BLE001 - an exporter's failure is one line for the user
        raise DetectorError(f"cannot export {weights.name} for {backend}: {exc}".splitlines()[0]) from None
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return target


class _quiet:
    """Ultralytics' info lines ("Loading ... for OpenVINO inference") off while a model loads."""

    def __enter__(self):
        import logging

        self.log = logging.getLogger("ultralytics")
        self.level = self.log.level
        self.log.setLevel(logging.WARNING)

    def __exit__(self, *exc):
        self.log.setLevel(self.level)


class YoloDetector:
    """YOLOv8-n from a local weights file; never downloads.

    ``detect`` takes a ``worlds.camera.Frame`` or an (H, W, 3) RGB uint8 array
    and returns the detections above ``conf``, most confident first. ``backend``:
    ``auto`` (default), ``openvino``, ``onnx`` or ``torch``; the exports have the
    fixed input shape of a 320 x 240 frame's letterbox, so other frame sizes use ``torch``.
    """

    def __init__(self, weights: str | Path = DEFAULT_WEIGHTS, conf: float = 0.25, iou: float = 0.6,
                 imgsz: int = 320, device: str = "cpu", backend: str = "auto"):
        path = Path(weights).expanduser().resolve()
        if not path.is_file():
            # ultralytics would treat a missing "*.pt" name as a download request: refuse before it can
            raise DetectorError(f"detector weights not found: {path} "
                                f"(ship them in {WEIGHTS_DIR} or run 'instruct2act train detector')")
        if backend not in ("auto", *BACKENDS):
            raise DetectorError(f"unknown detector backend '{backend}' (choose auto, {', '.join(BACKENDS)})")
        if backend != "auto" and not _runtime(backend):
            raise DetectorError(f"the {backend} backend's runtime is not installed "
                                f"(available: {', '.join(available_backends())})")
        from .offline import yolo_class

        self.weights = path
        self.backend = next(b for b in BACKENDS if _runtime(b)) if backend == "auto" else backend
        if device != "cpu" and backend == "auto":
            self.backend = "torch"                # the exports are CPU models
        model_path = path if self.backend == "torch" else exported_model(path, self.backend, imgsz)
        YOLO = yolo_class()                   # imported first: the import resets its logger's level
        with _quiet():
            self.model = YOLO(str(model_path), task="detect")
            names = self.model.names          # an exported model's names load a predictor on every read
            self.names = tuple(names[i] for i in sorted(names))
            self.conf, self.iou, self.imgsz, self.device = conf, iou, imgsz, device
            if self.backend != "torch":       # the predictor loads on the first call: do it here, quietly
                self.detect(np.zeros((*FRAME_SHAPE, 3), np.uint8))
            if self.backend == "onnx":
                self._one_thread(model_path)

    def _one_thread(self, model_path: Path) -> None:
        # ONNX Runtime's default pool spins a thread per core between runs: on two cores that
        # doubles the detector's CPU time for no gain in latency (28 ms either way) and takes a
        # core from the physics of a second trial running beside it
        import onnxruntime as ort

        so = ort.SessionOptions()
        so.intra_op_num_threads = 1
        so.add_session_config_entry("session.intra_op.allow_spinning", "0")
        self.model.predictor.model.backend.session = ort.InferenceSession(
            str(model_path), so, providers=["CPUExecutionProvider"])

    def detect(self, frame) -> list[Detection]:
        return self.detect_batch([frame])[0]

    def detect_batch(self, frames: Sequence) -> list[list[Detection]]:
        # ultralytics reads numpy images as BGR (OpenCV's order); the camera gives RGB
        imgs = [np.ascontiguousarray(_rgb(f)[..., ::-1]) for f in frames]
        if self.backend != "torch" and any(im.shape[:2] != FRAME_SHAPE for im in imgs):
            raise DetectorError(f"the {self.backend} export takes {FRAME_SHAPE[1]} x {FRAME_SHAPE[0]} frames, "
                                f"not {imgs[0].shape[1]} x {imgs[0].shape[0]} (use backend='torch')")
        imgsz = self.imgsz if self.backend == "torch" else list(_letterbox_shape(self.imgsz))
        results = self.model.predict(imgs, imgsz=imgsz, conf=self.conf, iou=self.iou,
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
