"""The robot's own pixels in the wrist frame, from its model and joint angles (a self-filter).

The gripper's housing and fingers sit in the lower part of the wrist camera's
view. Their pixels are not objects: an object's region must not include them,
and an object they cover is only partly seen, so its visible extent is not
centred on it. The mask is computed the way a real robot's self-filter does it:
the gripper links' shapes from the URDF (pinocchio's geometry model), placed
by forward kinematics at the frame's joint angles (finger positions
included), carried into the camera's optical frame and projected with the
intrinsics. It never looks at the simulator's segmentation.
"""
from __future__ import annotations

import numpy as np

# links whose shapes can appear in the wrist camera's view (the camera sits on the bracelet)
SELF_LINKS = ("bracelet_link", "gripper_base_link", "left_finger", "right_finger")
_RING = 16  # points on each end circle of a cylinder


def _box(half: np.ndarray) -> tuple[np.ndarray, list[tuple[int, int]]]:
    """Corners and edges of a box of half sizes ``half``."""
    s = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    edges = [(i, j) for i in range(8) for j in range(i + 1, 8) if np.sum(s[i] != s[j]) == 1]
    return s * half, edges


def _cylinder(radius: float, half_length: float) -> tuple[np.ndarray, list[tuple[int, int]]]:
    """A prism of ``_RING`` sides around the cylinder (it contains the cylinder): corners and edges."""
    a = np.linspace(0.0, 2 * np.pi, _RING, endpoint=False)
    r = radius / np.cos(np.pi / _RING)
    ring = np.stack([r * np.cos(a), r * np.sin(a)], axis=1)
    pts = np.vstack([np.hstack([ring, np.full((_RING, 1), z)]) for z in (-half_length, half_length)])
    edges = [(i + o, (i + 1) % _RING + o) for o in (0, _RING) for i in range(_RING)]
    edges += [(i, i + _RING) for i in range(_RING)]
    return pts, edges


def _clip_front(c: np.ndarray, edges: list[tuple[int, int]], near: float) -> np.ndarray:
    """The vertices of a convex polytope cut to ``z >= near`` (its corners in front, its edges' crossings)."""
    keep = [c[c[:, 2] >= near]]
    for i, j in edges:
        zi, zj = c[i, 2] - near, c[j, 2] - near
        if zi * zj < 0:
            keep.append((c[i] + zi / (zi - zj) * (c[j] - c[i]))[None])
    return np.vstack(keep)


class SelfFilter:
    """``mask(frame)``: boolean (H, W), True where the robot's own gripper is in view.

    ``kin`` is the arm's :class:`~instruct2act.worlds.kinematics.Kinematics`
    (same URDF as the simulated or real arm); ``frame.joints`` carries the 7
    joint angles and the two finger positions at capture time. ``dilate``
    pixels of margin cover the edge's anti-aliasing and small pose errors.
    """

    def __init__(self, kin, links: tuple[str, ...] = SELF_LINKS, dilate: int = 2, camera: str = "camera",
                 near: float = 0.02):
        import pinocchio as pin

        self.kin, self.camera, self.dilate, self.near = kin, camera, int(dilate), float(near)
        geom = pin.buildGeomFromUrdf(kin.model, kin.urdf_path, pin.GeometryType.VISUAL)
        self._shapes: list[tuple] = []  # (parent joint, placement in that joint's frame, corners, edges)
        for o in geom.geometryObjects:
            if kin.model.frames[o.parentFrame].name not in links:
                continue
            shape = o.geometry
            if hasattr(shape, "halfSide"):
                pts, edges = _box(np.asarray(shape.halfSide, float))
            elif hasattr(shape, "halfLength"):
                pts, edges = _cylinder(float(shape.radius), float(shape.halfLength))
            else:
                continue
            self._shapes.append((o.parentJoint, o.placement.homogeneous.copy(), pts, edges))

    def mask(self, frame) -> np.ndarray:
        import cv2
        import pinocchio as pin

        k = frame.intrinsics
        out = np.zeros((k.height, k.width), np.uint8)
        joints = getattr(frame, "joints", None)
        if joints is None:
            return out.astype(bool)
        joints = np.asarray(joints, float)
        kin = self.kin
        pin.framesForwardKinematics(kin.model, kin.data, kin.to_pin(joints[:7], tuple(joints[7:9])))
        T_cam = kin.data.oMf[kin.frame_id(self.camera)].homogeneous
        T_cam_base = np.linalg.inv(T_cam)
        for parent, local, pts, edges in self._shapes:
            T = T_cam_base @ kin.data.oMi[parent].homogeneous @ local
            c = _clip_front(pts @ T[:3, :3].T + T[:3, 3], edges, self.near)
            if len(c) < 3:
                continue  # wholly behind the lens
            uv = np.stack([k.fx * c[:, 0] / c[:, 2] + k.cx - 0.5, k.fy * c[:, 1] / c[:, 2] + k.cy - 0.5], axis=1)
            hull = cv2.convexHull(np.round(np.clip(uv, -1e5, 1e5)).astype(np.int32))
            cv2.fillConvexPoly(out, hull, 1)
        if self.dilate > 0:
            out = cv2.dilate(out, np.ones((2 * self.dilate + 1,) * 2, np.uint8))
        return out.astype(bool)
