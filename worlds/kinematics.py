"""Kinematics of the Gen3 on pinocchio, from the same URDF PyBullet simulates.

Nothing else in the project computes kinematics by hand: primitives and
perception ask this module for frame poses, Jacobians and inverse kinematics.

The public API always speaks 7 arm joint angles (rad). Pinocchio stores a URDF
``continuous`` joint as (cos q, sin q), so its configuration vector is longer;
``Kinematics.to_pin`` does the conversion. The two gripper fingers (prismatic,
metres from the tool axis) are optional arguments, fully open by default.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin

from .errors import UnreachableError, WorldError
from .urdf import ARM_JOINTS, FINGER_JOINTS, URDF_PATH

# Named configurations of gen3.yaml (exact degrees of the factory Home / Retract actions).
HOME = np.radians([0.0, 15.0, 180.0, -130.0, 0.0, 55.0, 90.0])
RETRACT = np.radians([0.0, -20.0, 180.0, -146.0, 0.0, -50.0, 90.0])

# The arm's links whose bodies must stay clear of the surface the arm stands on: the upper
# arm, the elbow and the forearm. The wrist and the gripper go down to the table by design.
CLEARANCE_LINKS = ("half_arm_1_link", "half_arm_2_link", "forearm_link", "spherical_wrist_1_link")
# The links that pass low over the table beside what the hand works on: checked against what the
# camera saw standing there (the gripper, which touches things by design, is not)
REACH_LINKS = ("half_arm_2_link", "forearm_link", "spherical_wrist_1_link", "spherical_wrist_2_link",
               "bracelet_link")


class Kinematics:
    """Forward kinematics, frame Jacobians and damped-least-squares IK of the Gen3 arm."""

    FRAMES: dict[str, str] = {
        "base": "base_link",
        "flange": "end_effector_link",
        "tool": "tool_frame",
        "camera": "camera_color_frame",
        "camera_color": "camera_color_frame",
        "camera_depth": "camera_depth_frame",
        "camera_link": "camera_link",
        "left_finger": "left_finger",
        "right_finger": "right_finger",
    }

    def __init__(self, urdf_path: str | None = None):
        self.urdf_path = str(urdf_path or URDF_PATH)
        if not Path(self.urdf_path).is_file():
            raise WorldError(f"{self.urdf_path}: no such URDF file")
        self.model = pin.buildModelFromUrdf(self.urdf_path)
        self.data = self.model.createData()
        ids = [self.model.getJointId(n) for n in ARM_JOINTS + FINGER_JOINTS]
        joints = [self.model.joints[i] for i in ids]
        self._idx_q = np.array([j.idx_q for j in joints])
        self._nq = np.array([j.nq for j in joints])
        self._idx_v = np.array([j.idx_v for j in joints[:7]])
        self.continuous = self._nq[:7] == 2
        lo, hi = self.model.lowerPositionLimit, self.model.upperPositionLimit
        self.lower = np.where(self.continuous, -np.inf, lo[self._idx_q[:7]])
        self.upper = np.where(self.continuous, np.inf, hi[self._idx_q[:7]])
        self.velocity_limit = np.array(self.model.velocityLimit[self._idx_v])
        self.effort_limit = np.array(self.model.effortLimit[self._idx_v])
        self.finger_upper = float(hi[self._idx_q[7]])
        self._frame_ids: dict[str, int] = {}
        self.body_points = _cylinder_ends(self.urdf_path, CLEARANCE_LINKS)
        self.reach_cylinders = _cylinder_ends(self.urdf_path, REACH_LINKS)

    # -- configuration --------------------------------------------------------------------------
    def to_pin(self, q, fingers=None) -> np.ndarray:
        """Pinocchio configuration for 7 joint angles and optional (left, right) finger positions."""
        q = np.asarray(q, dtype=float)
        if q.shape != (7,):
            raise WorldError(f"joint configuration must have 7 angles, got shape {q.shape}")
        f = (self.finger_upper, self.finger_upper) if fingers is None else fingers
        x = pin.neutral(self.model)
        for i, value in enumerate(list(q) + list(f)):
            k = self._idx_q[i]
            if self._nq[i] == 2:
                x[k], x[k + 1] = np.cos(value), np.sin(value)
            else:
                x[k] = value
        return x

    def frame_id(self, frame: str) -> int:
        """Pinocchio frame index of a short name (``FRAMES``) or of any URDF link name."""
        fid = self._frame_ids.get(frame)
        if fid is None:
            name = self.FRAMES.get(frame, frame)
            links = [f.name for f in self.model.frames if f.type == pin.FrameType.BODY]
            if name not in links:
                raise WorldError(f"unknown frame '{frame}'; valid: {', '.join(sorted(self.FRAMES))} "
                                 f"or a link of {Path(self.urdf_path).name} ({', '.join(links)})")
            fid = self._frame_ids[frame] = self.model.getFrameId(name, pin.FrameType.BODY)
        return fid

    def link_names(self) -> list[str]:
        return [f.name for f in self.model.frames if f.type == pin.FrameType.BODY]

    # -- forward kinematics ---------------------------------------------------------------------
    def fk(self, q, frame: str = "tool", fingers=None) -> np.ndarray:
        """(4, 4) pose of ``frame`` in the base frame."""
        fid = self.frame_id(frame)
        pin.framesForwardKinematics(self.model, self.data, self.to_pin(q, fingers))
        return self.data.oMf[fid].homogeneous.copy()

    def fk_all(self, q, fingers=None) -> dict[str, np.ndarray]:
        """Poses of every link, by URDF link name."""
        pin.framesForwardKinematics(self.model, self.data, self.to_pin(q, fingers))
        return {f.name: self.data.oMf[i].homogeneous.copy()
                for i, f in enumerate(self.model.frames) if f.type == pin.FrameType.BODY}

    def jacobian(self, q, frame: str = "tool") -> np.ndarray:
        """(6, 7) Jacobian [v; w] of ``frame``, LOCAL_WORLD_ALIGNED (origin of the frame, base axes)."""
        fid = self.frame_id(frame)
        J = pin.computeFrameJacobian(self.model, self.data, self.to_pin(q), fid,
                                     pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        return J[:, self._idx_v]

    def body_heights(self, q) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The ends of the :data:`CLEARANCE_LINKS`' collision cylinders: their heights (n,) in the
        base frame, the cylinders' radii (n,) and d height / dq (n, 7)."""
        x = self.to_pin(q)
        pin.computeJointJacobians(self.model, self.data, x)
        pin.updateFramePlacements(self.model, self.data)
        z, J = [], []
        for link, pts, _ in self.body_points:
            fid = self.frame_id(link)
            M = self.data.oMf[fid]
            Jf = pin.getFrameJacobian(self.model, self.data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:, self._idx_v]
            for p in pts:
                r = M.rotation @ p
                z.append(M.translation[2] + r[2])
                # a point of the link moves at v + w x r; its height at v_z + w_x r_y - w_y r_x
                J.append(Jf[2] + r[1] * Jf[3] - r[0] * Jf[4])
        radii = np.array([rad for _, pts, rad in self.body_points for _ in pts])
        return np.array(z), radii, np.array(J)

    def link_segments(self, q) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The :data:`REACH_LINKS`' collision cylinders at ``q`` as segments in the base frame:
        their axes' ends (n, 3) and (n, 3) and their radii (n,)."""
        x = self.to_pin(q)
        pin.framesForwardKinematics(self.model, self.data, x)
        a, b = [], []
        for link, (p0, p1), _ in self.reach_cylinders:
            M = self.data.oMf[self.frame_id(link)]
            a.append(M.translation + M.rotation @ p0)
            b.append(M.translation + M.rotation @ p1)
        return np.array(a), np.array(b), np.array([r for *_, r in self.reach_cylinders])

    # -- inverse kinematics ---------------------------------------------------------------------
    def clip(self, q) -> np.ndarray:
        return np.clip(q, self.lower, self.upper)

    def ik(self, position, rotation=None, q0=None, frame: str = "tool", tol: float = 1e-4, *,
           rot_tol: float = 1e-3, restarts: int = 30, max_iter: int = 150, damping: float = 0.02,
           seed: int = 0) -> np.ndarray:
        """Joint angles that put ``frame`` at ``position`` (and ``rotation``, a 3x3 matrix, if given).

        Damped least squares, ``dq = J^T (J J^T + damping^2 I)^-1 e``, clipped to the joint
        limits after each step. The first attempt starts from ``q0`` (default: the home
        configuration); further attempts restart from seeded random configurations. The
        result's continuous joints are the angles nearest ``q0``. Raises ``UnreachableError``
        with the pose and the closest miss when no attempt converges.
        """
        p_goal = np.asarray(position, dtype=float).reshape(3)
        R_goal = None if rotation is None else np.asarray(rotation, dtype=float).reshape(3, 3)
        if not np.all(np.isfinite(p_goal)):
            raise WorldError(f"IK target position must be finite, got {p_goal.tolist()}")
        if R_goal is not None and (not np.allclose(R_goal.T @ R_goal, np.eye(3), atol=1e-6)
                                   or np.linalg.det(R_goal) < 0):
            raise WorldError(f"IK target rotation is not a rotation matrix: {np.round(R_goal, 4).tolist()}")
        start = np.array(HOME if q0 is None else q0, dtype=float)
        rng = np.random.default_rng(seed)
        fid = self.frame_id(frame)
        rows = 3 if R_goal is None else 6
        best = (np.inf, np.inf, start)
        for attempt in range(restarts + 1):
            q = self.clip(start) if attempt == 0 else self._random(rng)
            for _ in range(max_iter):
                x = self.to_pin(q)
                pin.framesForwardKinematics(self.model, self.data, x)
                T = self.data.oMf[fid]
                e = np.zeros(rows)
                e[:3] = p_goal - T.translation
                if R_goal is not None:
                    e[3:] = pin.log3(R_goal @ T.rotation.T)   # rotation error in base axes
                ep, er = np.linalg.norm(e[:3]), np.linalg.norm(e[3:])
                if ep + er < best[0] + best[1]:
                    best = (ep, er, q.copy())
                if ep <= tol and er <= rot_tol:
                    return self._nearest(q, start)
                J = pin.computeFrameJacobian(self.model, self.data, x, fid,
                                             pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:rows, self._idx_v]
                dq = J.T @ np.linalg.solve(J @ J.T + damping ** 2 * np.eye(rows), e)
                step = np.abs(dq).max()
                if step > 0.4:                      # keep each step inside the linear region
                    dq *= 0.4 / step
                q = self.clip(q + dq)
        ep, er, _ = best
        target = f"position {np.round(p_goal, 4).tolist()}"
        if R_goal is not None:
            target += f" with rotation {np.round(R_goal, 3).tolist()}"
        raise UnreachableError(
            f"unreachable: no joint configuration within the limits puts frame '{frame}' at {target}; "
            f"closest after {restarts + 1} attempts is {ep:.4f} m"
            + (f" and {er:.4f} rad" if R_goal is not None else "") + f" off (tolerance {tol} m)")

    def _random(self, rng: np.random.Generator) -> np.ndarray:
        lo = np.where(self.continuous, -np.pi, self.lower)
        hi = np.where(self.continuous, np.pi, self.upper)
        return rng.uniform(lo, hi)

    def _nearest(self, q: np.ndarray, ref: np.ndarray) -> np.ndarray:
        """Continuous joints shifted by whole turns to the angle nearest ``ref``."""
        q = q.copy()
        c = self.continuous
        q[c] = ref[c] + (q[c] - ref[c] + np.pi) % (2 * np.pi) - np.pi
        return q


def _cylinder_ends(urdf_path: str, links) -> list[tuple[str, list[np.ndarray], float]]:
    """(link, the two ends of its collision cylinder's axis in the link frame, radius) per link."""
    import xml.etree.ElementTree as ET

    root = ET.parse(urdf_path).getroot()
    out = []
    for name in links:
        link = root.find(f"link[@name='{name}']")
        col = None if link is None else link.find("collision")
        cyl = None if col is None else col.find("geometry/cylinder")
        if cyl is None:
            raise WorldError(f"{Path(urdf_path).name}: link {name} has no collision cylinder")
        o = col.find("origin")
        xyz = np.array([float(v) for v in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split()])
        rpy = [float(v) for v in (o.get("rpy", "0 0 0") if o is not None else "0 0 0").split()]
        R = pin.rpy.rpyToMatrix(*rpy)
        half = float(cyl.get("length")) / 2
        out.append((name, [xyz + R[:, 2] * half, xyz - R[:, 2] * half], float(cyl.get("radius"))))
    return out
