"""The environment analyzer: where is object ``o`` in the robot's base frame?

``locate(o)`` runs the detector on the current wrist frame and, for a
detection of ``o`` with enough confidence, takes the robust depth at the box
centre, back-projects it with the camera intrinsics (the paper's equation) and
carries it to the base frame through ``Frame.T_base_cam`` (the camera pose from
the kinematics). The result is the visible surface point under the box centre;
the object's centre lies behind it, so a per-class correction
``centre = surface + alpha_k * ray + beta_k * up`` (fitted on training renders,
see :func:`fit_centre_offsets`) moves it there. Pixels that back-project onto
the table plane (z = 0 of the base frame) are left out of the depth, so thin
objects do not read the table's depth.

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
    found: bool = True


@dataclass(frozen=True)
class NotFound:
    """``o`` not seen (with enough confidence) anywhere the analyzer looked."""

    name: str
    reason: str
    views: int = 1
    found: bool = False


def load_centre_offsets(path: str | Path = OFFSETS_FILE) -> dict[str, tuple[float, float]]:
    """Per-class ``(alpha, beta)`` surface-to-centre correction; empty when none is shipped."""
    p = Path(path)
    if not p.is_file():
        return {}
    return {k: (float(v[0]), float(v[1])) for k, v in json.loads(p.read_text())["offsets"].items()}


class EnvironmentAnalyzer:
    """Detector + depth + kinematics -> object positions in the base frame.

    ``capture`` returns the current wrist ``Frame`` (e.g. ``world.camera.capture``);
    ``detector`` is a :class:`~.detector.YoloDetector` (or, for tests and
    ablations, the :class:`~.detector.OracleDetector`). ``conf`` is the
    confidence a detection needs to count.
    """

    def __init__(self, capture: Callable[[], object], detector, conf: float = 0.5,
                 centre_offsets: dict[str, tuple[float, float]] | None = None, patch: float = 0.3):
        self.capture = capture
        self.detector = detector
        self.conf = conf
        self.offsets = load_centre_offsets() if centre_offsets is None else centre_offsets
        self.patch = patch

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
        """Back-project one detection; None when its box has no valid depth."""
        K, T = frame.intrinsics.K, frame.T_base_cam
        rows, cols = g.central_patch(det.box, frame.depth.shape, self.patch)
        # leave out pixels on the table plane: a thin object's box centre often shows the table
        sub = np.zeros(frame.depth.shape, bool)
        pts = g.depth_to_points(frame.depth[rows, cols], K, T, origin=(rows.start, cols.start))
        sub[rows, cols] = np.nan_to_num(pts[..., 2], nan=-1.0) > TABLE_CLEARANCE
        d = g.robust_depth(frame.depth, det.box, self.patch, mask=sub)
        if d is None:
            d = g.robust_depth(frame.depth, det.box, self.patch)  # object flat on the table
        if d is None:
            return None
        u, v = g.box_centre(det.box)
        surface = g.to_base(g.back_project(u, v, d, K), T)
        ray = T[:3, :3] @ g.pixel_ray(u, v, K)
        alpha, beta = self.offsets.get(det.name, (0.0, 0.0))
        centre = surface + alpha * ray + beta * np.array([0.0, 0.0, 1.0])
        return Located(det.name, centre, surface, det.confidence, det.box, d, T)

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

    # -- scan ----------------------------------------------------------------
    def scan_steps(self, o: str, robot, poses: Sequence[np.ndarray], dt: float,
                   hint: np.ndarray | None = None, settle_s: float = 0.25) -> Iterator[Located | NotFound | None]:
        """Non-blocking scan: a generator the caller advances once per physics step.

        Looks in the current view first, then moves through ``poses`` with
        ruckig joint trajectories (position commands along the trajectory) and
        looks again after each. Yields None while moving; its last item is
        the :class:`Located` or the :class:`NotFound`.
        """
        views = 1
        hit = self.locate(o, hint=hint)
        if hit.found:
            yield hit
            return
        for q_goal in poses:
            for q in joint_move(robot.q, np.asarray(q_goal, float), robot.kin.velocity_limit, dt):
                robot.command_positions(q)
                yield None
            for _ in range(max(1, int(round(settle_s / dt)))):
                yield None
            views += 1
            hit = self.locate(o, hint=hint)
            if hit.found:
                yield hit
                return
        yield NotFound(o, f"{o} not found in the wrist camera view after scanning {views} views", views)

    def scan(self, world, o: str, poses: Sequence[np.ndarray] | None = None,
             hint: np.ndarray | None = None) -> Located | NotFound:
        """Blocking scan that steps ``world`` itself (benchmarks, tests, scripts)."""
        poses = observation_poses(world.robot) if poses is None else poses
        result = None
        for result in self.scan_steps(o, world.robot, poses, world.dt, hint):
            if result is None:
                world.step()
        return result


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


def observation_poses(robot, pans: Sequence[float] = (0.45, -0.45, 0.9, -0.9)) -> list[np.ndarray]:
    """Observation poses: the home pose panned about the base joint, so the camera sweeps the table."""
    from instruct2act.worlds.robot import HOME

    poses = []
    for pan in pans:
        q = np.array(HOME, float)
        q[0] += pan
        poses.append(q)
    return poses
