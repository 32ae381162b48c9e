"""Rendering the detector's data set from randomised tabletop worlds.

A *scene* is one arrangement of the table: a random subset of the objects,
either drawn from the tabletop scene's own ranges (what the robot faces in a
mission) or spread over the whole reachable table with random yaw, plus 0-3
distractor blocks of no class. Each scene is seen from several wrist-camera
views the arm really takes:

- ``observe``: the home pose panned about the base joint, with joint noise;
- ``above``: the camera 0.22-0.45 m above a point of the table, tilted up to
  35 degrees (the start of an approach);
- ``close``: 0.10-0.22 m from one object with the gripper at a random opening,
  so the fingers partly hide the view (the end of an approach).

Light and colour are jittered per view (object tints in the renderer, gain,
gamma and noise on the image). Boxes are read off the segmentation mask.
Whole scenes go to one split, never both. On disk: the YOLO layout
(``images/{train,val}/*.png``, ``labels/{train,val}/*.txt``, ``data.yaml``)
plus ``info.json`` and, for the localisation benchmark, ``truth/*.json``
(camera pose, intrinsics, object centres).
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

import numpy as np

from .detector import mask_box

WIDE_X = (0.22, 0.78)      # reachable part of the table used for spread-out scenes, m
WIDE_Y = (-0.48, 0.48)
MIN_PIXELS = 40            # smaller visible parts of an object get no label
VIEW_KINDS = ("observe", "above", "close")
VIEW_WEIGHTS = (0.3, 0.4, 0.3)


@dataclass
class View:
    """One labelled render: RGB, boxes (class index, x1, y1, x2, y2), and the ground truth."""

    rgb: np.ndarray
    boxes: list[tuple[int, float, float, float, float]]
    frame: object             # the worlds.camera.Frame (depth, seg, intrinsics, pose)
    centres: dict[str, np.ndarray]
    kind: str


def class_names() -> tuple[str, ...]:
    from instruct2act.worlds.scene import OBJECT_NAMES

    return tuple(OBJECT_NAMES)


# ------------------------------------------------------------------ scenes
class SceneRandomiser:
    """Re-arranges one live World per scene (cheaper than building a world each time).

    Absent objects are parked far below the table; present ones get new
    (x, y, yaw) at their resting height, non-overlapping by their footprints.
    """

    def __init__(self, world, rng: np.random.Generator):
        import pybullet as p

        from instruct2act.worlds.scene import FOOTPRINT, load_scene

        self.p, self.w, self.rng = p, world, rng
        self.footprint = FOOTPRINT
        self.spec = load_scene("tabletop")
        c = world.client
        self.rest = {n: p.getBasePositionAndOrientation(b, physicsClientId=c) for n, b in world.objects.items()}
        self.colours = {}
        for n, b in world.objects.items():
            self.colours[n] = [(s[1], s[7]) for s in p.getVisualShapeData(b, physicsClientId=c)]
        self.distractors: list[int] = []

    def arrange(self) -> dict[str, np.ndarray]:
        """A new arrangement; returns the present objects' centres (base frame)."""
        p, rng, c = self.p, self.rng, self.w.client
        names = list(self.w.objects)
        k = int(rng.integers(2, len(names) + 1))
        present = set(rng.choice(names, size=k, replace=False).tolist())
        layout = None
        if rng.random() < 0.4:  # the scene's own ranges, as a mission draws them
            layout = self.spec.sample(int(rng.integers(1 << 30))).poses
        placed: list[tuple[float, float, float]] = []
        for n in names:
            b = self.w.objects[n]
            pos0, orn0 = self.rest[n]
            if n not in present:
                p.resetBasePositionAndOrientation(b, [0, 0, -5.0 - len(placed)], orn0, physicsClientId=c)
                continue
            r = self.footprint[n]
            for _ in range(100):
                if layout is not None and n in layout:
                    x, y, yaw = layout[n]
                    x, y = x + rng.normal(0, 0.01), y + rng.normal(0, 0.01)
                    yaw = yaw + rng.normal(0, 0.2)
                else:
                    x, y, yaw = rng.uniform(*WIDE_X), rng.uniform(*WIDE_Y), rng.uniform(-math.pi, math.pi)
                if math.hypot(x, y) > 0.2 + r and all(math.hypot(x - a, y - b2) > r + rr + 0.01
                                                      for a, b2, rr in placed):
                    break
            else:
                p.resetBasePositionAndOrientation(b, [0, 0, -5.0 - len(placed)], orn0, physicsClientId=c)
                present.discard(n)
                continue
            placed.append((x, y, r))
            # keep the resting tilt, add the yaw about +z
            qz = p.getQuaternionFromEuler([0, 0, yaw])
            _, orn = p.multiplyTransforms([0, 0, 0], qz, [0, 0, 0], orn0)
            p.resetBasePositionAndOrientation(b, [x, y, pos0[2]], orn, physicsClientId=c)
            self._tint(n)
        self._distractors(placed)
        return {n: np.asarray(self.w.pose(n)[0]) for n in present}

    def _tint(self, n: str) -> None:
        # colour jitter of the object's own colour: same object, other paint batch / light
        p, c, b = self.p, self.w.client, self.w.objects[n]
        for link, rgba in self.colours[n]:
            col = np.clip(np.asarray(rgba[:3]) * self.rng.uniform(0.8, 1.2, 3) + self.rng.normal(0, 0.03, 3), 0, 1)
            p.changeVisualShape(b, link, rgbaColor=[*col, rgba[3]], physicsClientId=c)

    def _distractors(self, placed) -> None:
        p, c, rng = self.p, self.w.client, self.rng
        for b in self.distractors:
            p.removeBody(b, physicsClientId=c)
        self.distractors = []
        for _ in range(int(rng.integers(0, 4))):
            half = rng.uniform(0.012, 0.03, 3)
            for _ in range(30):
                x, y = rng.uniform(*WIDE_X), rng.uniform(*WIDE_Y)
                if all(math.hypot(x - a, y - b2) > rr + 0.04 for a, b2, rr in placed):
                    break
            else:
                continue
            col = [*rng.uniform(0, 1, 3), 1.0]
            if rng.random() < 0.5:
                vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half.tolist(), rgbaColor=col, physicsClientId=c)
                z = half[2]
            else:
                vis = p.createVisualShape(p.GEOM_CYLINDER, radius=float(half[0]), length=float(2 * half[2]),
                                          rgbaColor=col, physicsClientId=c)
                z = half[2]
            body = p.createMultiBody(baseMass=0, baseVisualShapeIndex=vis, basePosition=[x, y, float(z)],
                                     baseOrientation=p.getQuaternionFromEuler([0, 0, rng.uniform(-3, 3)]),
                                     physicsClientId=c)
            self.distractors.append(body)
            placed.append((x, y, float(np.linalg.norm(half[:2]))))


# ------------------------------------------------------------------ views
def look_rotation(forward: np.ndarray, rng: np.random.Generator, roll_sd: float = 0.5) -> np.ndarray:
    """Optical-frame rotation (z = ``forward``) whose image 'up' points roughly away from the robot."""
    z = forward / np.linalg.norm(forward)
    away = np.array([1.0, 0.0, 0.0])
    y = -(away - z * (away @ z))  # image y is down: opposite the 'away' direction
    if np.linalg.norm(y) < 1e-6:
        y = np.array([0.0, 1.0, 0.0])
    y /= np.linalg.norm(y)
    x = np.cross(y, z)
    R = np.column_stack([x, y, z])
    a = rng.normal(0, roll_sd)
    Rz = np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
    return R @ Rz


def sample_view(world, rng: np.random.Generator, centres: dict[str, np.ndarray], kind: str) -> np.ndarray | None:
    """Joint angles for a view of ``kind``; None when the arm cannot take it."""
    from instruct2act.worlds.errors import UnreachableError
    from instruct2act.worlds.robot import HOME

    kin = world.robot.kin
    if kind == "observe":
        q = np.array(HOME, float) + rng.normal(0, 0.08, 7)
        q[0] += rng.uniform(-1.0, 1.0)
        return kin.clip(q) if hasattr(kin, "clip") else q
    names = list(centres)
    if kind == "above" or not names:
        target = np.array([rng.uniform(0.25, 0.75), rng.uniform(-0.4, 0.4), 0.0])
        if names and rng.random() < 0.7:
            target = centres[names[int(rng.integers(len(names)))]].copy()
        dist = rng.uniform(0.22, 0.45)
        tilt = rng.uniform(0.0, math.radians(35))
    else:
        target = centres[names[int(rng.integers(len(names)))]].copy()
        dist = rng.uniform(0.10, 0.22)
        tilt = rng.uniform(0.0, math.radians(30))
    az = math.atan2(target[1], target[0]) + math.pi + rng.normal(0, 0.4)  # lean back toward the robot
    back = np.array([math.cos(az) * math.sin(tilt), math.sin(az) * math.sin(tilt), math.cos(tilt)])
    eye = target + dist * back
    R = look_rotation(target - eye, rng)
    try:
        return kin.ik(eye, R, q0=HOME, frame="camera", tol=2e-3, rot_tol=2e-2, restarts=2, max_iter=100)
    except UnreachableError:
        return None


def jitter_image(rgb: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Light and sensor jitter: overall gain, per-channel white balance, gamma, noise."""
    x = rgb.astype(np.float32) / 255.0
    x = x * rng.uniform(0.7, 1.25) * rng.uniform(0.92, 1.08, 3)
    x = np.clip(x, 0, 1) ** rng.uniform(0.8, 1.25)
    x = x + rng.normal(0, rng.uniform(0, 0.015), x.shape)
    return (np.clip(x, 0, 1) * 255 + 0.5).astype(np.uint8)


def label_frame(frame, name_of, names: tuple[str, ...], min_pixels: int = MIN_PIXELS
                ) -> list[tuple[int, float, float, float, float]]:
    """Boxes of every named object with enough visible pixels, from the segmentation mask."""
    seg = frame.seg
    out = []
    for body in np.unique(seg):
        if body < 0:
            continue
        n = name_of(int(body))
        if n is None or n not in names:
            continue
        m = seg == body
        if int(m.sum()) < min_pixels:
            continue
        x1, y1, x2, y2 = mask_box(m)
        if x2 - x1 < 3 or y2 - y1 < 3:
            continue
        out.append((names.index(n), x1, y1, x2, y2))
    return out


def iter_views(n_scenes: int, views: int, seed: int, world=None) -> Iterator[tuple[int, View]]:
    """``(scene index, View)`` for ``n_scenes`` random scenes of ``views`` views each (seeded)."""
    from instruct2act.worlds.world import World

    rng = np.random.default_rng(seed)
    names = class_names()
    own = world is None
    world = World(scene="tabletop", seed=seed) if own else world
    try:
        rnd = SceneRandomiser(world, rng)
        for s in range(n_scenes):
            centres = rnd.arrange()
            got, tries = 0, 0
            while got < views and tries < 4 * views:
                tries += 1
                kind = str(rng.choice(VIEW_KINDS, p=VIEW_WEIGHTS))
                q = sample_view(world, rng, centres, kind)
                if q is None:
                    continue
                opening = world.robot.gripper.max_opening * (rng.uniform(0, 1) if kind == "close" else 1.0)
                try:
                    world.robot.reset(q, opening=opening)
                except TypeError:
                    world.robot.reset(q)
                frame = world.camera.capture()
                valid = frame.depth[frame.depth > 0]
                if valid.size < 0.5 * frame.depth.size or np.percentile(valid, 2) < 0.04:
                    continue  # camera inside or against something
                boxes = label_frame(frame, world.name_of, names)
                if not boxes and rng.random() < 0.7:
                    continue  # keep a few empty views (negatives), not many
                got += 1
                yield s, View(jitter_image(frame.rgb, rng), boxes, frame, centres, kind)
    finally:
        if own:
            world.close()


def _write_view(root: Path, split: str, stem: str, view: View) -> None:
    import cv2

    h, w = view.rgb.shape[:2]
    cv2.imwrite(str(root / "images" / split / f"{stem}.png"), view.rgb[..., ::-1])
    lines = [f"{c} {(x1 + x2) / 2 / w:.6f} {(y1 + y2) / 2 / h:.6f} {(x2 - x1) / w:.6f} {(y2 - y1) / h:.6f}"
             for c, x1, y1, x2, y2 in view.boxes]
    (root / "labels" / split / f"{stem}.txt").write_text("".join(s + "\n" for s in lines))


def render_dataset(root: str | Path, n_scenes: int, n_val_scenes: int, views: int = 4, seed: int = 0,
                   progress: bool = True) -> dict:
    """Render train and val splits in YOLO format under ``root``; returns (and writes) ``info.json``.

    Train scenes come from ``seed``, val scenes from ``seed + 1``: different
    arrangements, never shared between the splits.
    """
    from tqdm import tqdm

    root = Path(root)
    for split in ("train", "val"):
        for sub in ("images", "labels"):
            d = root / sub / split
            d.mkdir(parents=True, exist_ok=True)
            for f in d.iterdir():
                f.unlink()
    names = class_names()
    counts = {}
    for split, n, s in (("train", n_scenes, seed), ("val", n_val_scenes, seed + 1)):
        k = 0
        bar = tqdm(total=n * views, desc=f"render {split}", unit="img", disable=not progress)
        for scene, view in iter_views(n, views, s):
            _write_view(root, split, f"s{scene:04d}_{k:05d}", view)
            k += 1
            bar.update(1)
        bar.close()
        counts[split] = k
    (root / "data.yaml").write_text(
        f"path: {root.resolve()}\ntrain: images/train\nval: images/val\nnames:\n"
        + "".join(f"  {i}: {n}\n" for i, n in enumerate(names)))
    info = {"names": list(names), "seed": seed, "views": views, "train_scenes": n_scenes,
            "val_scenes": n_val_scenes, "train_images": counts["train"], "val_images": counts["val"]}
    (root / "info.json").write_text(json.dumps(info, indent=1))
    return info
