"""Rendering the detector's data set from randomised tabletop worlds.

A *scene* is one arrangement of the table: a random subset of the objects,
either drawn from the tabletop scene's own ranges (what the robot faces in a
mission) or spread over the whole reachable table with random yaw, plus 0-3
distractor blocks of no class. Each scene is seen from several wrist-camera
views the arm really takes:

- ``observe``: the camera 0.40-0.62 m from a point of the table, tilted 20-50
  degrees from the vertical (like the scan's observation poses);
- ``above``: the camera 0.22-0.42 m above a point of the table or an object,
  tilted up to 35 degrees (the start of an approach);
- ``close``: 0.10-0.22 m from one object with the gripper at a random opening,
  so the fingers partly hide the view (the end of an approach);
- ``home``: the arm near its home or retract pose, where the camera sees the
  white background, the table's edge and the finger tips (a negative view: the
  detector must report nothing there).

A share of the scenes hold no object at all (the bare table with its dirt and
distractor blocks), so empty views teach the detector what is not an object.

Light and colour are jittered per view (object tints in the renderer, gain,
gamma and noise on the image). Boxes are read off the segmentation mask.
Whole scenes go to one split, never both. On disk: the YOLO layout
(``images/{train,val}/*.png``, ``labels/{train,val}/*.txt``, ``data.yaml``)
plus ``info.json``. :func:`iter_views` yields the same views in memory with
their depth, segmentation, camera pose and true object centres (benchmark).
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

import numpy as np

from .detector import mask_box
from .geometry import look_at

WIDE_X = (0.22, 0.78)      # reachable part of the table used for spread-out scenes, m
WIDE_Y = (-0.48, 0.48)
MIN_PIXELS = 40            # smaller visible parts of an object get no label
VIEW_KINDS = ("observe", "above", "close")
VIEW_WEIGHTS = (0.3, 0.4, 0.3)
EMPTY_SCENES = 0.10        # share of scenes with no object at all: the bare table and distractors
HOME_VIEWS = 0.15          # share of views taken near the home pose: white background, finger tips


@dataclass
class View:
    """One labelled render: RGB, boxes (class index, x1, y1, x2, y2), and the ground truth."""

    rgb: np.ndarray
    boxes: list[tuple[int, float, float, float, float]]
    frame: object             # the worlds.camera.Frame (depth, seg, intrinsics, pose)
    centres: dict[str, np.ndarray]
    kind: str
    names: dict[int, str]     # segmentation body id -> object name, for this view's world
    robot_id: int = 0         # the robot's segmentation body id (ground truth for the benchmark)


def class_names() -> tuple[str, ...]:
    from instruct2act.worlds.scene import OBJECT_NAMES

    return tuple(OBJECT_NAMES)


# ------------------------------------------------------------------ scenes
class RenderWorld:
    """A static tabletop for rendering, built from ``worlds``' own parts.

    The Gen3 with its wrist camera, the table, all twelve objects, the dirt
    marks and the person's hand, in one headless PyBullet client; nothing is
    simulated (views only need poses), which keeps thousands of renders cheap.
    Offers the part of ``World``'s interface that rendering needs:
    ``client, robot, camera, objects, pose(name), name_of(body), close()``.
    """

    def __init__(self, camera: tuple[int, int] = (320, 240)):
        import pybullet as p

        from instruct2act.worlds import objects as wo
        from instruct2act.worlds.camera import Intrinsics, WristCamera
        from instruct2act.worlds.robot import Gen3
        from instruct2act.worlds.scene import DIRT_COLOURS, load_scene

        self.p = p
        self.client = p.connect(p.DIRECT)
        spec = load_scene("tabletop")
        self.robot = Gen3(self.client)
        wo.build_table(self.client, spec.table.size, spec.table.centre, spec.table.friction)
        self.objects = {n: wo.build_object(self.client, n, 0.3, 0.0, 0.0) for n in class_names()}
        # the bottle's water, as World builds it; offsets from the bottle's bottom centre move with it
        self.particles = wo.build_particles(self.client, (0.3, 0.0), 0.0,
                                            wo.CATALOGUE["bottle"].extra.get("particles", 30))
        self.particle_offsets = [np.asarray(p.getBasePositionAndOrientation(b, physicsClientId=self.client)[0])
                                 - [0.3, 0.0, 0.0] for b in self.particles]
        self._com = {n: np.asarray(wo.CATALOGUE[n].com) for n in self.objects}
        marks, rad, colour, _ = spec.dirt.marks((0.35, 0.0), np.random.default_rng(0))
        self.dirt = wo.build_marks(self.client, marks, rad, DIRT_COLOURS[colour])
        self.hand = wo.build_hand(self.client, spec.hand_over.centre)
        self.camera = WristCamera(self.client, self.robot, Intrinsics.gen3(*camera))
        self._names = {b: n for n, b in self.objects.items()}
        self.static_bodies = p.getNumBodies(physicsClientId=self.client)   # distractors come after these

    def pose(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """(bottom-centre position, quaternion xyzw) as ``World.pose`` gives them."""
        p = self.p
        pos, quat = p.getBasePositionAndOrientation(self.objects[name], physicsClientId=self.client)
        R = np.asarray(p.getMatrixFromQuaternion(quat)).reshape(3, 3)
        return np.asarray(pos) - R @ self._com[name], np.asarray(quat)

    def name_of(self, body: int) -> str | None:
        return self._names.get(int(body))

    dt = 1.0 / 240.0

    def step(self, n: int = 1) -> None:
        """Advance the (gravity-free) simulation: only the arm's motors move anything."""
        for _ in range(n):
            self.p.stepSimulation(physicsClientId=self.client)

    def close(self) -> None:
        self.p.disconnect(self.client)

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def object_centre(world, name: str) -> np.ndarray:
    """Ground-truth centre of an object: half its height above its bottom centre, along its up axis."""
    import pybullet as p

    from instruct2act.worlds.objects import CATALOGUE

    pos, quat = world.pose(name)
    R = np.asarray(p.getMatrixFromQuaternion(quat)).reshape(3, 3)
    return np.asarray(pos, float) + R[:, 2] * (0.5 * CATALOGUE[name].height)


class SceneRandomiser:
    """Re-arranges one live World per scene (cheaper than building a world each time).

    Absent objects are parked far below the table; present ones get new
    (x, y, yaw) at their resting height, non-overlapping by their footprints.
    """

    def __init__(self, world, rng: np.random.Generator):
        import pybullet as p

        from instruct2act.worlds.objects import FOOTPRINT, grip_band_link
        from instruct2act.worlds.scene import load_scene

        self.p, self.w, self.rng = p, world, rng
        self.footprint = FOOTPRINT
        self.spec = load_scene("tabletop")
        c = world.client
        self.rest = {n: p.getBasePositionAndOrientation(b, physicsClientId=c) for n, b in world.objects.items()}
        self.colours = {}
        for n, b in world.objects.items():
            band = grip_band_link(n)          # its hidden speck is not paint: the draws stay as they were
            self.colours[n] = [(s[1], s[7]) for s in p.getVisualShapeData(b, physicsClientId=c) if s[1] != band]
        self.distractors: list[int] = []

    def arrange(self, empty: bool = False) -> dict[str, np.ndarray]:
        """A new arrangement; returns the present objects' centres (base frame).

        ``empty``: no object on the table, only the dirt and distractor blocks.
        """
        p, rng, c = self.p, self.rng, self.w.client
        names = list(self.w.objects)
        k = int(rng.integers(2, len(names) + 1))
        present = set() if empty else set(rng.choice(names, size=k, replace=False).tolist())
        layout = None
        if rng.random() < 0.4:  # the scene's own ranges, as a mission draws them
            from instruct2act.worlds.errors import SceneError

            try:
                layout = self.spec.sample(int(rng.integers(1 << 30))).poses
            except SceneError:  # a crowded draw: spread this scene out instead
                layout = None
        placed: list[tuple[float, float, float]] = []
        for n in names:
            b = self.w.objects[n]
            pos0, orn0 = self.rest[n]
            if n not in present:
                p.resetBasePositionAndOrientation(b, [0, 0, -5.0 - len(placed)], orn0, physicsClientId=c)
                if n == "bottle":
                    self._water(np.array([0.0, 0.0, -8.0]), 0.0)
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
                if n == "bottle":
                    self._water(np.array([0.0, 0.0, -8.0]), 0.0)
                present.discard(n)
                continue
            placed.append((x, y, r))
            self._place(n, x, y, yaw)
            self._tint(n)
        self._move_dirt(placed)
        self._distractors(placed)
        # in the scene's own order: a set's order changes with the hash seed, and views draw from it
        return {n: object_centre(self.w, n) for n in names if n in present}

    def _place(self, n: str, x: float, y: float, yaw: float) -> None:
        # PyBullet's base pose is the centre of mass; the object frame is the bottom centre
        from instruct2act.worlds.objects import CATALOGUE

        com = np.asarray(CATALOGUE[n].com)
        c, s = math.cos(yaw), math.sin(yaw)
        pos = [x + c * com[0] - s * com[1], y + s * com[0] + c * com[1], com[2]]
        self.p.resetBasePositionAndOrientation(self.w.objects[n], pos, [0, 0, math.sin(yaw / 2), math.cos(yaw / 2)],
                                               physicsClientId=self.w.client)
        if n == "bottle":
            self._water(np.array([x, y, 0.0]), yaw)

    def _water(self, base: np.ndarray, yaw: float) -> None:
        offsets = getattr(self.w, "particle_offsets", None)
        if not offsets:
            return
        c, s = math.cos(yaw), math.sin(yaw)
        R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
        for b, off in zip(self.w.particles, offsets):
            self.p.resetBasePositionAndOrientation(b, (base + R @ off).tolist(), [0, 0, 0, 1],
                                                   physicsClientId=self.w.client)

    def _move_dirt(self, placed) -> None:
        dirt = getattr(self.w, "dirt", None)
        if not dirt:
            return
        p, c = self.p, self.w.client
        x0 = np.mean([p.getBasePositionAndOrientation(b, physicsClientId=c)[0][0] for b in dirt])
        y0 = np.mean([p.getBasePositionAndOrientation(b, physicsClientId=c)[0][1] for b in dirt])
        dx, dy = self.rng.uniform(0.28, 0.6) - x0, self.rng.uniform(-0.3, 0.3) - y0
        for b in dirt:
            pos, orn = p.getBasePositionAndOrientation(b, physicsClientId=c)
            p.resetBasePositionAndOrientation(b, [pos[0] + dx, pos[1] + dy, pos[2]], orn, physicsClientId=c)

    def _tint(self, n: str) -> None:
        # colour jitter of the object's own colour: same object, other paint batch / light
        p, c, b = self.p, self.w.client, self.w.objects[n]
        for link, rgba in self.colours[n]:
            col = np.clip(np.asarray(rgba[:3]) * self.rng.uniform(0.9, 1.1, 3) + self.rng.normal(0, 0.02, 3), 0, 1)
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
def sample_view(world, rng: np.random.Generator, centres: dict[str, np.ndarray], kind: str) -> np.ndarray | None:
    """Joint angles for a view of ``kind``; None when the arm cannot take it."""
    from instruct2act.worlds.errors import UnreachableError
    from instruct2act.worlds.robot import HOME

    kin = world.robot.kin
    names = list(centres)
    if kind == "home":
        from instruct2act.worlds.robot import RETRACT

        base = HOME if rng.random() < 0.7 else RETRACT
        return np.asarray(base, float) + rng.normal(0, 0.12, len(base))
    if kind == "close" and names:
        target = centres[names[int(rng.integers(len(names)))]].copy()
        dist, tilt = rng.uniform(0.10, 0.22), rng.uniform(0.0, math.radians(30))
    else:
        target = np.array([rng.uniform(0.3, 0.7), rng.uniform(-0.4, 0.4), 0.0])
        if names and rng.random() < 0.6:
            target = centres[names[int(rng.integers(len(names)))]].copy()
        if kind == "observe":  # overview from well above, looking down and forward
            dist, tilt = rng.uniform(0.40, 0.62), rng.uniform(math.radians(20), math.radians(50))
        else:
            dist, tilt = rng.uniform(0.22, 0.42), rng.uniform(0.0, math.radians(35))
    az = math.atan2(target[1], target[0]) + math.pi + rng.normal(0, 0.4)  # lean back toward the robot
    back = np.array([math.cos(az) * math.sin(tilt), math.sin(az) * math.sin(tilt), math.cos(tilt)])
    eye = target + dist * back
    R = look_at(target - eye, roll=rng.normal(0, 0.5))
    try:
        return kin.ik(eye, R, q0=HOME, frame="camera", tol=2e-3, rot_tol=2e-2, restarts=2, max_iter=100,
                      seed=int(rng.integers(1 << 30)))
    except UnreachableError:
        return None


def capture_lit(camera, rng: np.random.Generator):
    """A wrist ``Frame`` like ``camera.capture()``, under a random light (direction, colour, shading)."""
    import pybullet as p

    from instruct2act.worlds.camera import Frame

    T = camera.T_base_cam
    k = camera.intrinsics
    view = np.linalg.inv(T @ np.diag([1.0, -1.0, -1.0, 1.0]))  # optical -> OpenGL camera axes
    proj = k.projection(camera.near, camera.far)
    az, el = rng.uniform(-math.pi, math.pi), rng.uniform(0.3, 1.5)
    _, _, rgba, buf, seg = p.getCameraImage(
        k.width, k.height, viewMatrix=view.T.reshape(-1).tolist(), projectionMatrix=proj.T.reshape(-1).tolist(),
        lightDirection=[math.cos(az) * math.cos(el), math.sin(az) * math.cos(el), math.sin(el)],
        lightColor=rng.uniform(0.85, 1.0, 3).tolist(), lightDistance=2.0,
        lightAmbientCoeff=float(rng.uniform(0.4, 0.8)), lightDiffuseCoeff=float(rng.uniform(0.3, 0.7)),
        lightSpecularCoeff=float(rng.uniform(0.0, 0.3)), shadow=int(rng.random() < 0.5),
        renderer=p.ER_TINY_RENDERER, physicsClientId=camera.client)
    rgb = np.asarray(rgba, np.uint8).reshape(k.height, k.width, 4)[..., :3].copy()
    buf = np.asarray(buf, np.float32).reshape(k.height, k.width)
    n, f = camera.near, camera.far
    depth = (f * n / (f - (f - n) * buf)).astype(np.float32)
    depth[buf >= 1.0] = 0.0
    if getattr(camera, "noise", None) is not None:     # the sensor's noise model, where one is set
        depth = camera.noise(depth)
    return Frame(rgb=rgb, depth=depth, seg=np.asarray(seg, np.int32).reshape(k.height, k.width), intrinsics=k,
                 T_base_cam=T, joints=camera.joints())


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


def iter_views(n_scenes: int, views: int, seed: int, world=None, lit: bool = True,
               kinds: tuple[str, ...] = VIEW_KINDS, negatives: bool = False) -> Iterator[tuple[int, View]]:
    """``(scene index, View)`` for ``n_scenes`` random scenes of ``views`` views each (seeded).

    ``lit=False`` renders with the world camera's own light (as at run time).
    ``negatives``: also empty scenes (``EMPTY_SCENES``) and home views
    (``HOME_VIEWS``), whose empty views are all kept (the training data).
    """
    rng = np.random.default_rng(seed)
    names = class_names()
    own = world is None
    world = RenderWorld() if own else world
    try:
        rnd = SceneRandomiser(world, rng)
        world_names = {b: n for n, b in world.objects.items()}
        for s in range(n_scenes):
            empty = negatives and rng.random() < EMPTY_SCENES
            centres = rnd.arrange(empty=empty)
            got, tries = 0, 0
            while got < views and tries < 4 * views:
                tries += 1
                w = np.array([VIEW_WEIGHTS[VIEW_KINDS.index(k)] for k in kinds])
                kind = str(rng.choice(kinds, p=w / w.sum()))
                if negatives and rng.random() < HOME_VIEWS:
                    kind = "home"
                q = sample_view(world, rng, centres, kind)
                if q is None:
                    continue
                opening = world.robot.gripper.max_opening * (rng.uniform(0, 1) if kind == "close" else 1.0)
                try:
                    world.robot.reset(q, opening=opening)
                except TypeError:
                    world.robot.reset(q)
                frame = capture_lit(world.camera, rng) if lit else world.camera.capture()
                valid = frame.depth[frame.depth > 0]
                if kind != "home" and (valid.size < 0.5 * frame.depth.size or np.percentile(valid, 2) < 0.04):
                    continue  # camera inside or against something (a home view sees mostly background)
                boxes = label_frame(frame, world.name_of, names)
                if not boxes and not (empty or kind == "home") and rng.random() < 0.7:
                    continue  # keep a few empty views of a scene with objects, not many
                got += 1
                rgb = jitter_image(frame.rgb, rng) if lit else frame.rgb
                yield s, View(rgb, boxes, frame, centres, kind, dict(world_names), world.robot.body)
    finally:
        if own:
            world.close()


def write_view(root: Path, split: str, stem: str, view: View) -> None:
    import cv2

    h, w = view.rgb.shape[:2]
    cv2.imwrite(str(root / "images" / split / f"{stem}.png"), view.rgb[..., ::-1])
    lines = [f"{c} {(x1 + x2) / 2 / w:.6f} {(y1 + y2) / 2 / h:.6f} {(x2 - x1) / w:.6f} {(y2 - y1) / h:.6f}"
             for c, x1, y1, x2, y2 in view.boxes]
    (root / "labels" / split / f"{stem}.txt").write_text("".join(s + "\n" for s in lines))


def render_dataset(root: str | Path, n_scenes: int, n_val_scenes: int, views: int = 4, seed: int = 0,
                   progress: bool = True, negatives: bool = True) -> dict:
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
        for scene, view in iter_views(n, views, s, negatives=negatives):
            write_view(root, split, f"s{scene:04d}_{k:05d}", view)
            k += 1
            bar.update(1)
        bar.close()
        counts[split] = k
    (root / "data.yaml").write_text(
        f"path: {root.resolve()}\ntrain: images/train\nval: images/val\nnames:\n"
        + "".join(f"  {i}: {n}\n" for i, n in enumerate(names)))
    info = {"names": list(names), "seed": seed, "views": views, "negatives": negatives, "train_scenes": n_scenes,
            "val_scenes": n_val_scenes, "train_images": counts["train"], "val_images": counts["val"]}
    (root / "info.json").write_text(json.dumps(info, indent=1))
    return info
