"""From a pixel and a depth map to a point in the robot's base frame.

The paper's coordinate transformation: the bounding box centre ``(u, v)`` and its
depth ``d`` give the camera-frame point

    X_c = (u - c_x) / f_x * d,   Y_c = (v - c_y) / f_y * d,   Z_c = d

(optical frame: z forward, x right, y down), and ``T_base_cam`` (the wrist
camera's pose from the kinematics) carries it to the base frame:
``[x, y, z, 1]^T = T_base_cam @ [X_c, Y_c, Z_c, 1]^T``.

Depth at one pixel is fragile (edges, holes, a finger in front), so
:func:`robust_depth` takes the median over a central patch of the box and
ignores invalid pixels (0, NaN, inf).
"""
from __future__ import annotations

import numpy as np

Box = tuple[float, float, float, float]  # x1, y1, x2, y2 in pixels


def box_centre(box: Box) -> tuple[float, float]:
    """The centre ``(u, v)`` of a box ``(x1, y1, x2, y2)``."""
    x1, y1, x2, y2 = box
    return 0.5 * (x1 + x2), 0.5 * (y1 + y2)


def central_patch(box: Box, shape: tuple[int, int], frac: float = 0.3, min_half: int = 1) -> tuple[slice, slice]:
    """Rows and columns of the central ``frac`` of a box, at least ``2*min_half+1`` pixels, clipped to the image."""
    h, w = shape
    u, v = box_centre(box)
    hx = max(min_half, int(round(0.5 * frac * (box[2] - box[0]))))
    hy = max(min_half, int(round(0.5 * frac * (box[3] - box[1]))))
    ui, vi = int(np.floor(u)), int(np.floor(v))
    cols = slice(max(0, ui - hx), min(w, ui + hx + 1))
    rows = slice(max(0, vi - hy), min(h, vi + hy + 1))
    return rows, cols


def robust_depth(depth: np.ndarray, box: Box, frac: float = 0.3, min_half: int = 1,
                 mask: np.ndarray | None = None) -> float | None:
    """Median depth over the box's central patch, ignoring invalid pixels.

    ``mask`` (same shape as ``depth``) restricts the pixels further, e.g. to
    the ones not on the table. Returns None when no valid pixel remains.
    """
    rows, cols = central_patch(box, depth.shape[:2], frac, min_half)
    patch = depth[rows, cols].astype(np.float64)
    valid = np.isfinite(patch) & (patch > 0)
    if mask is not None:
        valid &= mask[rows, cols]
    if not valid.any():
        return None
    return float(np.median(patch[valid]))


def back_project(u: float, v: float, d: float, K: np.ndarray) -> np.ndarray:
    """Camera-frame point ``(X_c, Y_c, Z_c)`` of pixel ``(u, v)`` at depth ``d`` (the paper's equation)."""
    fx, fy, cx, cy = K[0, 0], K[1, 1], K[0, 2], K[1, 2]
    return np.array([(u - cx) / fx * d, (v - cy) / fy * d, d])


def pixel_ray(u: float, v: float, K: np.ndarray) -> np.ndarray:
    """Unit direction of the ray through pixel ``(u, v)`` in the camera frame."""
    r = back_project(u, v, 1.0, K)
    return r / np.linalg.norm(r)


def to_base(p_cam: np.ndarray, T_base_cam: np.ndarray) -> np.ndarray:
    """A camera-frame point (or (N, 3) points) in the base frame."""
    p = np.asarray(p_cam, dtype=float)
    return p @ T_base_cam[:3, :3].T + T_base_cam[:3, 3]


def depth_to_points(depth: np.ndarray, K: np.ndarray, T_base_cam: np.ndarray,
                    origin: tuple[int, int] = (0, 0)) -> np.ndarray:
    """Every pixel back-projected to the base frame, (H, W, 3); invalid pixels give NaN.

    ``origin`` is the (row, column) of ``depth[0, 0]`` when ``depth`` is a crop of the image.
    """
    h, w = depth.shape
    v, u = np.mgrid[0:h, 0:w].astype(np.float64) + 0.5  # pixel centres, as box coordinates are continuous
    v, u = v + origin[0], u + origin[1]
    d = np.where(np.isfinite(depth) & (depth > 0), depth, np.nan).astype(np.float64)
    pts = np.stack([(u - K[0, 2]) / K[0, 0] * d, (v - K[1, 2]) / K[1, 1] * d, d], axis=-1)
    return to_base(pts.reshape(-1, 3), T_base_cam).reshape(h, w, 3)


def project(p_base: np.ndarray, K: np.ndarray, T_base_cam: np.ndarray) -> tuple[float, float, float]:
    """Pixel ``(u, v)`` and depth of a base-frame point (inverse of back-projection)."""
    R, t = T_base_cam[:3, :3], T_base_cam[:3, 3]
    pc = R.T @ (np.asarray(p_base, dtype=float) - t)
    return K[0, 0] * pc[0] / pc[2] + K[0, 2], K[1, 1] * pc[1] / pc[2] + K[1, 2], float(pc[2])


def look_at(forward: np.ndarray, away: np.ndarray = np.array([1.0, 0.0, 0.0]), roll: float = 0.0) -> np.ndarray:
    """Optical-frame rotation (columns x, y, z) with z along ``forward`` and image 'up' toward ``away``.

    ``roll`` turns the image about the optical axis (rad).
    """
    z = np.asarray(forward, float) / np.linalg.norm(forward)
    y = -(away - z * (away @ z))  # image y points down: opposite 'away'
    if np.linalg.norm(y) < 1e-6:
        y = np.array([0.0, 1.0, 0.0]) - z * z[1]
    y /= np.linalg.norm(y)
    R = np.column_stack([np.cross(y, z), y, z])
    c, s = np.cos(roll), np.sin(roll)
    return R @ np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
