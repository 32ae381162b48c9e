"""The environment analyzer: where is object ``o`` in the robot's base frame?

``locate(o)`` runs the detector on the current wrist frame and, for a
detection of ``o`` with enough confidence, takes the robust depth at the box
centre, back-projects it with the camera intrinsics (the paper's equation) and
carries it to the base frame through ``Frame.T_base_cam`` (the camera pose from
the kinematics): that is ``Located.surface``, the visible point under the box
centre. The object's centre lies behind and below it (and inside a hollow
glass the centre ray meets the far wall or the bottom), so ``Located.position``
comes from the object's own pixels: those of the box that are above the table
plane (z = 0 of the base frame), in the largest depth-continuous region. The
middle of their horizontal extent and the top of them, shifted by a per-class
correction fitted on training renders (:func:`calibrate_centre_offsets`),
give the centre.

The robot's own gripper is in the lower part of the view: its pixels (from the
arm model at the frame's joint angles, :mod:`.selfmask`) never count as the
object's, and an object whose pixels meet the gripper's or the image border is
only partly seen (``Located.partial``): its visible extent is not centred on
it. ``scan`` then looks again from an observation pose aimed at the estimate.

Several detections of one class: the most confident one, or, when the plan
gives a hint position, the one nearest to it (documented choice).

``scan`` looks from a few observation poses (ruckig joint moves) before
deciding; not found after the scan is a :class:`NotFound` with a reason the
executive turns into a halt. It never guesses a position.
``relocalise`` refreshes the estimate during an approach for the PD loop.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterator, Sequence

import numpy as np

from . import geometry as g
from .detector import WEIGHTS_DIR, Detection

OFFSETS_FILE = WEIGHTS_DIR / "centre_offsets.json"
TABLE_CLEARANCE = 0.004  # m; depth pixels lower than this above z = 0 belong to the table
SEEN_VOXEL = 0.01        # m: the cell of the map of what stands on the table
DIRT_CELL = 0.01         # m: the cell of the map of the dirt seen on the table
DIRT_MIN_PX = 3          # a cell is dirty once this many of a view's pixels in it are


@dataclass(frozen=True)
class Located:
    """``o`` found: its estimated centre in the base frame and how it was seen."""

    name: str
    position: np.ndarray       # (3,) estimated object centre, base frame, m
    surface: np.ndarray        # (3,) back-projected box centre (the paper's point), base frame
    confidence: float
    box: g.Box
    depth: float               # m, along the optical axis
    T_base_cam: np.ndarray = field(repr=False)
    partial: bool = False      # its pixels meet the image border or the robot's gripper: partly seen
    found: bool = True
    yaw: float | None = None   # rad: the long axis of an elongated footprint, its wider end at +x (see footprint_yaw)


@dataclass(frozen=True)
class NotFound:
    """``o`` not seen (with enough confidence) anywhere the analyzer looked."""

    name: str
    reason: str
    views: int = 1
    found: bool = False


def load_centre_offsets(path: str | Path = OFFSETS_FILE) -> dict[str, tuple[float, float]]:
    """Per-class ``(a, b)`` centre correction (see :func:`fit_centre_offsets`); empty when none is shipped."""
    p = Path(path)
    if not p.is_file():
        return {}
    return {k: (float(v[0]), float(v[1])) for k, v in json.loads(p.read_text())["offsets"].items()}


class EnvironmentAnalyzer:
    """Detector + depth + kinematics -> object positions in the base frame.

    ``capture`` returns the current wrist ``Frame`` (e.g. ``world.camera.capture``);
    ``detector`` is a :class:`~.detector.YoloDetector` (or, for tests and
    ablations, the :class:`~.detector.OracleDetector`). ``conf`` is the
    confidence a detection needs to count. ``self_filter`` (a
    :class:`~.selfmask.SelfFilter`) masks the robot's own gripper; without
    it every pixel may be an object's.
    """

    def __init__(self, capture: Callable[[], object], detector, conf: float = 0.5,
                 centre_offsets: dict[str, tuple[float, float]] | None = None, patch: float = 0.3,
                 self_filter=None):
        self.capture = capture
        self.detector = detector
        self.conf = conf
        self.offsets = load_centre_offsets() if centre_offsets is None else centre_offsets
        self.patch = patch
        self.self_filter = self_filter
        self._mask_for: tuple[int, np.ndarray] | None = None  # (id of the frame, its robot mask)
        self._depth_for: tuple[int, np.ndarray] | None = None  # (id of the frame, its filtered depth)
        self._points_for: tuple[object, np.ndarray] | None = None  # (the frame, its pixels in the base frame)
        self._seen: dict[tuple[int, int, int], np.ndarray] = {}  # voxel -> a point seen standing there
        self._looked_at: list[np.ndarray] = []  # (x, y) where each mapped view's optical axis met the table
        self._dirt: dict[tuple[int, int], np.ndarray] = {}  # 1 cm cell -> mean xy of the dirt seen in it

    @classmethod
    def for_world(cls, world, backend: str = "yolo", conf: float = 0.5, weights=None,
                  inference: str = "auto") -> "EnvironmentAnalyzer":
        """The analyzer on ``world``'s wrist camera; ``backend`` "yolo" (default) or "oracle" (ablations);
        ``inference``: the YOLO detector's runtime (auto, openvino, onnx, torch)."""
        from .detector import DEFAULT_WEIGHTS, DetectorError, OracleDetector, YoloDetector

        if backend == "yolo":
            det = YoloDetector(weights or DEFAULT_WEIGHTS, backend=inference)
        elif backend == "oracle":
            det = OracleDetector(world.name_of)
        else:
            raise DetectorError(f"unknown detector backend '{backend}' (valid: yolo, oracle)")
        from .selfmask import SelfFilter

        return cls(world.camera.capture, det, conf=conf, self_filter=SelfFilter(world.robot.kin))

    def filtered_depth(self, frame) -> np.ndarray:
        """The frame's depth after the usual RGB-D clean-up (cached for the frame): a 5 x 5
        median, which fills the sensor's isolated missing pixels and takes the grain off its
        noise, where at least half the window has a reading; elsewhere the depth as read."""
        # the cache holds the frame itself: keyed by id(), a new frame allocated where a freed
        # one lived was served the old frame's depth (runs of one seed then differed)
        if self._depth_for is None or self._depth_for[0] is not frame:
            import cv2

            d = np.ascontiguousarray(frame.depth, np.float32)
            med = cv2.medianBlur(d, 5)
            valid = cv2.blur((d > 0).astype(np.float32), (5, 5)) >= 0.5
            out = np.where(valid & (med > 0), med, d).astype(np.float32)
            self._depth_for = (frame, out)
        return self._depth_for[1]

    def frame_points(self, frame) -> np.ndarray:
        """Every pixel of the frame's filtered depth in the base frame, (H, W, 3), NaN where invalid
        (cached for the frame: the obstacle and the dirt maps read the same points)."""
        if self._points_for is None or self._points_for[0] is not frame:
            self._points_for = (frame, g.depth_to_points(self.filtered_depth(frame), frame.intrinsics.K,
                                                         frame.T_base_cam))
        return self._points_for[1]

    def robot_mask(self, frame) -> np.ndarray | None:
        """The robot's own pixels in ``frame`` (cached for the frame), or None without a self-filter."""
        if self.self_filter is None:
            return None
        if self._mask_for is None or self._mask_for[0] is not frame:
            self._mask_for = (frame, self.self_filter.mask(frame))
        return self._mask_for[1]

    def obstacle_points(self, frame=None) -> np.ndarray:
        """What stands on the table in the current (or given) frame: its pixels above the table
        that are not the robot's, back-projected to the base frame, (N, 3). A grasp checks its
        fingers' way down against them: the neighbours of an object need not be detected."""
        frame = self.capture() if frame is None else frame
        pts = self.frame_points(frame)
        keep = np.nan_to_num(pts[..., 2], nan=-1.0) > TABLE_CLEARANCE
        robot = self.robot_mask(frame)
        if robot is not None:
            keep &= ~robot
        return pts[keep]

    def remember_surroundings(self, frame=None) -> None:
        """Add what stands on the table in the current (or given) frame to :meth:`seen_points`."""
        frame = self.capture() if frame is None else frame
        pts = self.obstacle_points(frame)
        T = frame.T_base_cam
        if T[2, 2] < -1e-3:                      # the optical axis (+z) comes down to the table
            self._looked_at.append(T[:2, 3] - T[2, 3] / T[2, 2] * T[:2, 2])
        keys, first = np.unique(np.floor(pts / SEEN_VOXEL).astype(np.int64), axis=0, return_index=True)
        for k, i in zip(map(tuple, keys), first):
            self._seen.setdefault(k, pts[i])
        self.remember_dirt(frame)

    def remember_dirt(self, frame=None) -> None:
        """Map the dirt a frame shows on the table (:mod:`.dirt`), 1 cm cells: a cell seen dirty is
        added, a cell the frame showed clean is dropped (a wipe cleared it)."""
        from .dirt import dirt_mask

        frame = self.capture() if frame is None else frame
        pts = self.frame_points(frame)
        dirt_px, table_px = dirt_mask(frame.rgb, pts, self.robot_mask(frame))
        dirt, table = pts[dirt_px][:, :2], pts[table_px][:, :2]
        cells = np.floor(table / DIRT_CELL).astype(np.int64)
        dirty = np.floor(dirt / DIRT_CELL).astype(np.int64)
        seen, counts = np.unique(cells, axis=0, return_counts=True) if len(cells) else (cells, [])
        d_keys, d_inv, d_counts = (np.unique(dirty, axis=0, return_inverse=True, return_counts=True)
                                   if len(dirty) else (dirty, np.zeros(0, int), []))
        marked = {tuple(k): (n, i) for i, (k, n) in enumerate(zip(d_keys, d_counts))}
        for k, n in zip(map(tuple, seen), counts):
            hit = marked.get(k)
            if hit is not None and hit[0] >= DIRT_MIN_PX:
                self._dirt[k] = dirt[np.ravel(d_inv) == hit[1]].mean(axis=0)
            elif n >= DIRT_MIN_PX and (hit is None or hit[0] * 4 < n):
                self._dirt.pop(k, None)        # seen clean (a speck of a mark at its edge is no dirt)

    def dirt_seen(self) -> np.ndarray:
        """The xy of each 1 cm cell of table seen dirty (and not since seen clean), (N, 2)."""
        return np.array(list(self._dirt.values())).reshape(-1, 2)

    def seen_points(self) -> np.ndarray:
        """One point per 1 cm cell of everything :meth:`remember_surroundings` was shown, (N, 3):
        what the arm must keep clear of once a held object blocks the view. Things may have
        moved since (the held one has): a map, not a frame."""
        return np.array(list(self._seen.values())).reshape(-1, 3)

    def looked_near(self, xy, radius: float) -> bool:
        """Some view mapped by :meth:`remember_surroundings` looked at the table within ``radius`` of ``xy``."""
        return any(np.linalg.norm(a - np.asarray(xy)[:2]) < radius for a in self._looked_at)

    # -- one frame ---------------------------------------------------------
    def choose(self, o: str, detections: Sequence[Detection], frame, hint: np.ndarray | None = None
               ) -> Located | None:
        """The detection of ``o`` to use: most confident, or nearest to ``hint`` if given."""
        cands = [self.measure(d, frame) for d in detections if d.name == o and d.confidence >= self.conf]
        cands = [c for c in cands if c is not None]
        if not cands:
            return None
        if hint is not None:
            return min(cands, key=lambda c: float(np.linalg.norm(c.position - np.asarray(hint))))
        return max(cands, key=lambda c: c.confidence)

    def measure(self, det: Detection, frame) -> Located | None:
        """Back-project one detection; None when its box has no valid depth.

        ``surface`` is the paper's point: the robust depth at the box centre,
        back-projected. ``position`` is the object's centre: the box's pixels
        that are above the table, in their largest depth-continuous region (one
        object, not its neighbours) are back-projected; the middle of their
        horizontal extent and their top height, corrected per class
        (:func:`fit_centre_offsets`), give it. With too few such pixels the
        surface point (plus the per-class shift along the ray) stands in.
        """
        K, T = frame.intrinsics.K, frame.T_base_cam
        depth = self.filtered_depth(frame)
        h, w = depth.shape
        x1, y1 = max(0, int(np.floor(det.box[0]))), max(0, int(np.floor(det.box[1])))
        x2, y2 = min(w, int(np.ceil(det.box[2]))), min(h, int(np.ceil(det.box[3])))
        if x2 - x1 < 1 or y2 - y1 < 1:
            return None
        dep = depth[y1:y2, x1:x2]
        pts = g.depth_to_points(dep, K, T, origin=(y1, x1))                 # (h, w, 3) base frame
        above = np.nan_to_num(pts[..., 2], nan=-1.0) > TABLE_CLEARANCE      # not the table, valid depth
        robot = self.robot_mask(frame)
        own = robot[y1:y2, x1:x2] if robot is not None else np.zeros(dep.shape, bool)
        above &= ~own                                                       # the gripper is no object
        # the paper's point: robust depth at the box centre, leaving out table pixels if any remain
        sub = np.zeros(depth.shape, bool)
        sub[y1:y2, x1:x2] = above
        d = g.robust_depth(depth, det.box, self.patch, mask=sub)
        if d is None:
            d = g.robust_depth(depth, det.box, self.patch)  # object flat on the table
        if d is None:
            return None
        u, v = g.box_centre(det.box)
        surface = g.to_base(g.back_project(u, v, d, K), T)
        ray = T[:3, :3] @ g.pixel_ray(u, v, K)
        rh = ray[:2] / max(np.linalg.norm(ray[:2]), 1e-9)                 # horizontal viewing direction
        a, b = self.offsets.get(det.name, (0.0, 0.0))
        cluster = _object_pixels(dep, above)
        # a detector's box of an object cut by the border ends a few pixels short of it
        partial = not box_inside(det.box, w, h, margin=BORDER_MARGIN)
        if cluster is not None and cluster.sum() >= 8:
            p = pts[cluster]
            c_xy = _mid_extent(p[:, :2], rh)
            centre = np.array([c_xy[0] + a * rh[0], c_xy[1] + a * rh[1], np.percentile(p[:, 2], 97) + b])
            if own.any():
                import cv2

                ring = cv2.dilate(cluster.astype(np.uint8), np.ones((5, 5), np.uint8)).astype(bool)
                partial |= bool((ring & own).any())
        else:
            centre = np.array([surface[0] + a * rh[0], surface[1] + a * rh[1], surface[2] + b])
            partial |= bool(own.any())
        yaw = footprint_yaw(pts[cluster][:, :2]) if cluster is not None and not partial else None
        return Located(det.name, centre, surface, det.confidence, det.box, d, T, partial=partial, yaw=yaw)

    def features(self, det: Detection, frame) -> tuple[np.ndarray, np.ndarray] | None:
        """Uncorrected centre estimate and horizontal viewing direction (for fitting the correction)."""
        saved, self.offsets = self.offsets, {}
        try:
            m = self.measure(det, frame)
        finally:
            self.offsets = saved
        if m is None:
            return None
        u, v = g.box_centre(det.box)
        ray = frame.T_base_cam[:3, :3] @ g.pixel_ray(u, v, frame.intrinsics.K)
        return m.position, ray[:2] / max(np.linalg.norm(ray[:2]), 1e-9)

    def locate(self, o: str, frame=None, hint: np.ndarray | None = None) -> Located | NotFound:
        """``o`` in the current (or given) wrist frame, or NotFound."""
        frame = self.capture() if frame is None else frame
        hit = self.choose(o, self.detector.detect(frame), frame, hint)
        if hit is None:
            return NotFound(o, f"{o} not found in the wrist camera view")
        return hit

    def relocalise(self, o: str, previous: Located, gate: float = 0.08, frame=None) -> Located:
        """A fresh estimate during the approach, or ``previous`` when the new one is missing or jumps.

        Close to the object the box may be clipped or the object leave the
        view; a detection more than ``gate`` metres from the previous estimate
        is taken for another instance or an error and ignored.
        """
        new = self.locate(o, frame, hint=previous.position)
        if not new.found or np.linalg.norm(new.position - previous.position) > gate:
            return previous
        return new

    def look_again(self, o: str, first: Located, frame=None, same: float = 0.15) -> Located:
        """``o`` in a new (or given) view aimed at the partly seen ``first``; ``first`` if it is not
        seen again within ``same`` metres (then it is another instance or nothing)."""
        again = self.locate(o, frame, hint=first.position)
        if again.found and np.linalg.norm(again.position - first.position) < same:
            return again
        return first

    # -- scan ----------------------------------------------------------------
    def scan_steps(self, o: str, robot, poses: Sequence[np.ndarray], dt: float,
                   hint: np.ndarray | None = None, settle_s: float = 0.25) -> Iterator[Located | NotFound | None]:
        """Non-blocking scan: a generator the caller advances once per control period (``dt``).

        Looks in the current view first, then moves through ``poses`` with
        ruckig joint trajectories (position commands along the trajectory) and
        looks again after each. A partly seen object (``Located.partial``) is
        looked at once more from an observation pose aimed at its estimate,
        which brings it whole into view. Yields None while moving; its last
        item is the :class:`Located` or the :class:`NotFound`.
        """
        def move(q_goal):
            for q in joint_move(robot.q, np.asarray(q_goal, float), robot.kin.velocity_limit, dt):
                robot.command_positions(q)
                yield None
            for _ in range(max(1, int(round(settle_s / dt)))):
                yield None

        def view():
            # every view also maps what stands on the table (seen_points)
            frame = self.capture()
            self.remember_surroundings(frame)
            return frame

        views = 1
        hit = self.locate(o, view(), hint=hint)
        for q_goal in poses:
            if hit.found:
                break
            yield from move(q_goal)
            views += 1
            hit = self.locate(o, view(), hint=hint)
        if not hit.found:
            yield NotFound(o, f"{o} not found in the wrist camera view after scanning {views} views", views)
            return
        if hit.partial:
            from instruct2act.worlds.errors import UnreachableError

            try:
                q_goal = observation_pose(robot.kin, tuple(hit.position[:2]), q0=robot.q)
            except UnreachableError:
                q_goal = None
            if q_goal is not None:
                yield from move(q_goal)
                hit = self.look_again(o, hit, view())
        yield hit

    def scan(self, world, o: str, poses: Sequence[np.ndarray] | None = None,
             hint: np.ndarray | None = None) -> Located | NotFound:
        """Blocking scan that steps ``world`` itself (benchmarks, tests, scripts)."""
        poses = observation_poses(world.robot) if poses is None else poses
        result = None
        for result in self.scan_steps(o, world.robot, poses, world.dt, hint):
            if result is None:
                world.step()
        return result


def _object_pixels(depth: np.ndarray, valid: np.ndarray, step: float = 0.015) -> np.ndarray | None:
    """The largest depth-continuous region of ``valid`` pixels: the detected object, not its neighbours.

    Neighbouring pixels whose depths differ by ``step`` m or more are cut apart
    (a silhouette edge), so another object in the box, or the bottom seen
    through a glass's mouth, is a separate region; the box is mostly its
    object, so the largest region is taken.
    """
    import cv2

    d = np.where(valid, depth, np.nan)
    cut = np.zeros(valid.shape, bool)
    jx = ~(np.abs(np.diff(d, axis=1)) < step)  # NaN (an invalid neighbour) counts as a cut
    jy = ~(np.abs(np.diff(d, axis=0)) < step)
    cut[:, 1:] |= jx
    cut[:, :-1] |= jx
    cut[1:, :] |= jy
    cut[:-1, :] |= jy
    core = (valid & ~cut).astype(np.uint8)
    n, labels, stats, _ = cv2.connectedComponentsWithStats(core, connectivity=4)
    if n <= 1:
        return None
    k = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
    region = (labels == k).astype(np.uint8)
    # give back the region's own edge pixels, which the cut removed
    return cv2.dilate(region, np.ones((3, 3), np.uint8)).astype(bool) & valid


def footprint_yaw(xy: np.ndarray, min_points: int = 30, min_elongation: float = 1.3) -> float | None:
    """The yaw of an elongated footprint from its points' horizontal coordinates, or None.

    The principal axis of the points (PCA) gives the long axis up to a half turn; the end
    whose points spread wider across the axis is taken as +x (a spoon's head, the catalogue's
    convention). None when there are too few points or the footprint is not elongated
    (``min_elongation``: the ratio of the spreads along and across), where a yaw would be noise.
    """
    if len(xy) < min_points:
        return None
    c = xy - xy.mean(0)
    w, v = np.linalg.eigh(np.cov(c.T))
    if w[0] <= 0 or np.sqrt(w[1] / w[0]) < min_elongation:
        return None
    axis = v[:, 1]
    along, across = c @ axis, c @ np.array([-axis[1], axis[0]])
    # compare the two ends (the outer 40 % of each half), robustly: 10-90 % width across
    lo, hi = np.percentile(along, 2), np.percentile(along, 98)
    front, back = across[along > 0.6 * hi], across[along < 0.6 * lo]

    def width(a):
        return float(np.subtract(*np.percentile(a, [90, 10]))) if a.size >= 5 else 0.0
    if width(back) > width(front):
        axis = -axis
    return float(np.arctan2(axis[1], axis[0]))


def _mid_extent(xy: np.ndarray, rh: np.ndarray, q: float = 3.0) -> np.ndarray:
    """Middle of the robust extent of points, along and across the viewing direction ``rh``."""
    ph = np.array([-rh[1], rh[0]])
    a, b = xy @ rh, xy @ ph
    am = 0.5 * (np.percentile(a, q) + np.percentile(a, 100 - q))
    bm = 0.5 * (np.percentile(b, q) + np.percentile(b, 100 - q))
    return am * rh + bm * ph


def joint_move(q0: np.ndarray, q1: np.ndarray, vmax: np.ndarray, dt: float,
               amax: float = 2.0, jmax: float = 15.0, speed: float = 0.5) -> Iterator[np.ndarray]:
    """Time-optimal, jerk-limited joint positions from ``q0`` to ``q1`` (ruckig), one per ``dt``."""
    from ruckig import InputParameter, Result, Ruckig, Trajectory

    n = len(q0)
    otg = Ruckig(n)
    inp = InputParameter(n)
    inp.current_position, inp.target_position = list(map(float, q0)), list(map(float, q1))
    inp.current_velocity = inp.current_acceleration = [0.0] * n
    inp.target_velocity = inp.target_acceleration = [0.0] * n
    inp.max_velocity = list(map(float, speed * np.asarray(vmax)))
    inp.max_acceleration = [amax] * n
    inp.max_jerk = [jmax] * n
    traj = Trajectory(n)
    if otg.calculate(inp, traj) not in (Result.Working, Result.Finished):
        yield np.asarray(q1, float)
        return
    for k in range(1, int(np.ceil(traj.duration / dt)) + 1):
        yield np.asarray(traj.at_time(min(k * dt, traj.duration))[0])


# Table points the observation poses look at (x, y in the base frame), in visiting order:
# the middle of the workspace first, then left and right, then nearer and farther.
# the scan's views, in order; the last three look at the strip nearest the robot, which the
# others see only in part (tests/test_perception_analyzer.py checks every spot is seen)
OBSERVATION_TARGETS = ((0.50, 0.0), (0.48, 0.30), (0.48, -0.30), (0.32, 0.32), (0.32, -0.32), (0.68, 0.0),
                       (0.24, -0.40), (0.24, 0.30), (0.26, 0.0))
OBSERVATION_DISTANCE = 0.50   # m from the camera to the looked-at point
OBSERVATION_TILT = 0.6        # rad from the vertical, leaning back toward the robot


def observation_pose(kin, target_xy: tuple[float, float], distance: float = OBSERVATION_DISTANCE,
                     tilt: float = OBSERVATION_TILT, q0: np.ndarray | None = None) -> np.ndarray:
    """Joint angles that put the wrist camera ``distance`` from a table point, looking at it."""
    target = np.array([target_xy[0], target_xy[1], 0.0])
    az = np.arctan2(target[1], target[0]) + np.pi  # lean back toward the base
    back = np.array([np.cos(az) * np.sin(tilt), np.sin(az) * np.sin(tilt), np.cos(tilt)])
    eye = target + distance * back
    return kin.ik(eye, g.look_at(target - eye), q0=q0, frame="camera", tol=2e-3, rot_tol=2e-2)


_POSES: dict[object, list[np.ndarray]] = {}


def observation_poses(robot, targets: Sequence[tuple[float, float]] = OBSERVATION_TARGETS) -> list[np.ndarray]:
    """The scan's observation poses (IK once per kinematics model, then cached); unreachable ones are left out."""
    from instruct2act.worlds.errors import UnreachableError

    key = getattr(robot, "urdf_path", None) or id(robot.kin)  # same arm model, same poses
    if key not in _POSES:
        poses, q = [], None
        for t in targets:
            try:
                q = observation_pose(robot.kin, t, q0=q)
                poses.append(q)
            except UnreachableError:
                continue
        _POSES[key] = poses
    return [q.copy() for q in _POSES[key]]


# -- surface-to-centre correction -------------------------------------------------
BORDER_MARGIN = 4.0     # px: a detected box this close to the image border counts as cut by it


def box_inside(box: g.Box, width: int, height: int, margin: float = 1.0) -> bool:
    """Whether a box is clear of the image border (the object is wholly in view)."""
    return box[0] >= margin and box[1] >= margin and box[2] <= width - margin and box[3] <= height - margin


def fit_centre_offsets(samples: Sequence[tuple[str, np.ndarray, np.ndarray, np.ndarray]]
                       ) -> dict[str, tuple[float, float]]:
    """Per-class ``(a, b)`` from ``(name, estimate, rh, centre)`` samples (medians, robust to outliers).

    ``a``: how far the true centre lies beyond the uncorrected estimate along
    the horizontal viewing direction ``rh``; ``b``: how far below the top of
    the seen points (about half the class's height).
    """
    by: dict[str, list] = {}
    for name, e, rh, c in samples:
        by.setdefault(name, []).append((np.asarray(e), np.asarray(rh), np.asarray(c)))
    return {name: (float(np.median([(c - e)[:2] @ rh for e, rh, c in rows])),
                   float(np.median([(c - e)[2] for e, rh, c in rows])))
            for name, rows in sorted(by.items())}


def calibrate_centre_offsets(n_scenes: int = 40, views: int = 4, seed: int = 0,
                             path: str | Path | None = OFFSETS_FILE) -> dict[str, tuple[float, float]]:
    """Fit the correction on training renders (oracle boxes: geometry only) and save it to ``path``.

    Only objects seen whole count (the self-filter flags those the gripper or
    the border cut): a partly seen object's extent would bias the fit.
    """
    from instruct2act.worlds.kinematics import Kinematics

    from .dataset import iter_views
    from .detector import OracleDetector
    from .selfmask import SelfFilter

    samples = []
    sf = SelfFilter(Kinematics())
    for _, view in iter_views(n_scenes, views, seed):
        f = view.frame
        an = EnvironmentAnalyzer(lambda: f, OracleDetector(_NameOf(view)), conf=0.0, centre_offsets={},
                                 self_filter=sf)
        for det in an.detector.detect(f):
            if det.name not in view.centres or not box_inside(det.box, f.intrinsics.width, f.intrinsics.height):
                continue
            m = an.measure(det, f)
            if m is None or m.partial:
                continue
            feat = an.features(det, f)
            if feat is not None:
                samples.append((det.name, feat[0], feat[1], view.centres[det.name]))
    offsets = fit_centre_offsets(samples)
    if path is not None:
        Path(path).write_text(json.dumps({
            "about": "per class [a, b] (m): centre = middle of the seen extent + a along the horizontal "
                     "viewing direction, top of the seen points + b in height; fitted by "
                     "perception.analyzer.calibrate_centre_offsets on training renders",
            "samples": len(samples), "scenes": n_scenes, "views": views, "seed": seed,
            "offsets": {k: [round(a, 5), round(b, 5)] for k, (a, b) in offsets.items()}}, indent=1) + "\n")
    return offsets


class _NameOf:
    """name_of for a rendered view: the segmentation ids of its labelled objects."""

    def __init__(self, view):
        self.names = view.names

    def __call__(self, body: int) -> str | None:
        return self.names.get(int(body))
