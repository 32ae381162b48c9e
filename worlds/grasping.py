"""How to hold things: grasp and pre-grasp poses, support heights, tool rotations.

Pure geometry (numpy only, no physics) on an object's pose, which may be the truth (the
scripted oracle) or an estimate from the wrist camera (the primitives). Each object's
grasp style is data on its catalogue entry (:class:`~.objects.Grasp`); nothing here
branches on an object's name. Objects are taken from the table top: grasp heights are
above z = 0 (the table), so a few millimetres of error in an estimated height do not
move the pads.

A grasp whose closing direction is an axis of the object (the mug's handle side, across
the spoon's handle, the sponge's width) or a side grasp on faces needs the object's yaw;
:func:`needs_yaw` says which, and an estimate without a yaw cannot use them.
"""
from __future__ import annotations

import math

import numpy as np

from .objects import CATALOGUE

PAD_OFFSET = 0.0103        # the pads' centre lies this far beyond the tool frame along the tool axis
TABLE_SNAP = 0.015        # m: an estimated bottom this close to the table top stands on it
PAD_HALF = 0.01875         # half the pad length along the tool axis
TABLE_CLEARANCE = 0.004    # keep the pad tips this far above the table
SAFE_Z = 0.26              # tool height at which an empty gripper clears everything on the table
PREGRASP_BACK = 0.10       # m: the pre-grasp pose stands this far back along the approach
# a finger of the open 2F-85 seen from above: pad and strut reach this far out from the pad's
# inner face, and the pad is this wide (gen3.yaml), each with a margin for the estimate's error
FINGER_OUT = 0.0145 + 0.008
FINGER_HALF_WIDTH = 0.011 + 0.008
OPEN_WIDTH = 0.085         # m between the open pads
# a round object can be taken across any diameter: after the tangent, these turns of it
ROUND_TURNS = (math.pi / 2, math.pi / 4, -math.pi / 4)


def rotz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def axis_angle(axis: np.ndarray, a: float) -> np.ndarray:
    axis = axis / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(a) * K + (1 - math.cos(a)) * K @ K


def homogeneous(R: np.ndarray, p) -> np.ndarray:
    """The 4x4 matrix of rotation ``R`` and translation ``p``."""
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    return T


def top_down(closing: np.ndarray) -> np.ndarray:
    """Tool rotation pointing straight down with the pads closing along horizontal ``closing``."""
    x = np.array([closing[0], closing[1], 0.0])
    x /= np.linalg.norm(x)
    z = np.array([0.0, 0.0, -1.0])
    return np.column_stack([x, np.cross(z, x), z])


def side_on(approach: np.ndarray, pitch: float = 0.0) -> np.ndarray:
    """Tool rotation heading along the horizontal ``approach``, pointing ``pitch`` rad below the
    horizontal, pads closing horizontally, camera up: the pads' plane stays vertical, so they
    land flat on an upright wall whatever the pitch."""
    a = np.array([approach[0], approach[1], 0.0])
    a /= np.linalg.norm(a)
    z = math.cos(pitch) * a - math.sin(pitch) * np.array([0.0, 0.0, 1.0])
    x = np.cross([0.0, 0.0, 1.0], a)
    return np.column_stack([x, np.cross(z, x), z])


def heading_on(R_tool_obj: np.ndarray, h: np.ndarray) -> np.ndarray:
    """The tool rotation heading along the horizontal ``h`` that holds an object grasped upright
    (``R_tool_obj``: its rotation in the tool frame) upright still: the grasp's own rotation
    turned about the vertical, so its pitch stays."""
    R = R_tool_obj.T                     # the tool in a frame where the object stands upright
    now = math.atan2(R[1, 2], R[0, 2])   # the tool axis's heading
    return rotz(math.atan2(h[1], h[0]) - now) @ R


def yaw_nearest(R: np.ndarray, R_now: np.ndarray) -> np.ndarray:
    """A parallel gripper is symmetric: of ``R`` and ``R`` turned 180 degrees about the tool
    axis, the one closer to the wrist's current rotation ``R_now``."""
    flip = R @ np.diag([-1.0, -1.0, 1.0])
    return R if np.trace(R_now.T @ R) >= np.trace(R_now.T @ flip) else flip


def needs_yaw(name: str) -> bool:
    return CATALOGUE[name].grasp.needs_yaw


def object_pose(position: np.ndarray, yaw: float = 0.0, name: str | None = None) -> np.ndarray:
    """An upright object's frame (bottom centre) from an estimated *centre* ``position``.

    An estimate whose bottom comes out within ``TABLE_SNAP`` of the table top is taken to stand
    on it: the table's height is known, the depth sensor's estimate of a height is not exact
    (a few mm of noise), and a wipe or a place needs the height to the millimetre."""
    p = np.asarray(position, float).copy()
    if name is not None:
        p[2] -= 0.5 * CATALOGUE[name].height
        if abs(p[2]) < TABLE_SNAP:
            p[2] = 0.0
    return homogeneous(rotz(yaw), p)


def grasp_candidates(name: str, T_obj: np.ndarray, R_now: np.ndarray) -> list[np.ndarray]:
    """Tool poses that grasp ``name`` standing at ``T_obj``, best first (the caller keeps the
    first one the arm can reach). ``R_now``: the wrist's rotation, for the symmetric choice."""
    m = CATALOGUE[name]
    g = m.grasp
    pos, R = T_obj[:3, 3], T_obj[:3, :3]
    floor = PAD_HALF + TABLE_CLEARANCE
    radial = pos[:2] / np.linalg.norm(pos[:2])
    tangent = np.array([-radial[1], radial[0]])
    if g.style == "side":
        # at mid-height, from whichever horizontal direction the arm reaches best, snapped to a
        # face normal so both pads land flat on a face, not on an edge
        axis = pos + R[:, 2] * g.height
        yaw = math.atan2(R[1, 0], R[0, 0])
        step = 2 * math.pi / g.faces
        out = []
        for a in (tangent, -tangent, radial, (radial + tangent) / 1.414, (radial - tangent) / 1.414):
            ang = math.atan2(a[1], a[0])
            ang = yaw + step * round((ang - yaw) / step)
            Rt = side_on(np.array([math.cos(ang), math.sin(ang)]), math.radians(g.pitch))
            out.append(homogeneous(Rt, axis - Rt[:, 2] * PAD_OFFSET))
        return out
    closing = {"tangent": tangent, "object_x": R[:2, 0], "object_y": R[:2, 1]}[g.closing]
    closings = [closing]
    if g.closing == "tangent":
        # any diameter of a round thing will do: the others are there for when a neighbour
        # stands where the tangent's fingers would come down
        closings += [np.array([math.cos(a) * tangent[0] - math.sin(a) * tangent[1],
                               math.sin(a) * tangent[0] + math.cos(a) * tangent[1]]) for a in ROUND_TURNS]
    if g.point is not None:
        p = T_obj @ np.array([*g.point, 1.0])
        xy, h = p[:2], max(p[2], floor)
    else:
        xy = pos[:2]
        h = g.height if g.absolute else max(g.height if g.height is not None else 0.6 * m.height, floor)
    return [homogeneous(yaw_nearest(top_down(cl), R_now), [xy[0], xy[1], h + PAD_OFFSET]) for cl in closings]


def fingers_clear(T_grasp: np.ndarray, points: np.ndarray, own_xy=None, own_radius: float = 0.0,
                  opening: float = OPEN_WIDTH) -> bool:
    """A top grasp's open fingers come down to ``T_grasp`` without meeting any of ``points``
    ((N, 3), base frame: what the camera sees standing on the table). Points within
    ``own_radius`` of ``own_xy`` are the object itself, which the pads close on. A side grasp
    is not checked here (its way in is)."""
    if T_grasp[2, 2] > -0.5 or len(points) == 0:
        return True
    pts = np.asarray(points, float)
    if own_xy is not None:
        pts = pts[np.linalg.norm(pts[:, :2] - np.asarray(own_xy)[:2], axis=1) > own_radius]
    bottom = T_grasp[2, 3] - PAD_OFFSET - PAD_HALF      # the pad tips at the grasp
    pts = pts[pts[:, 2] > bottom]
    if len(pts) == 0:
        return True
    local = (pts[:, :2] - T_grasp[:2, 3]) @ T_grasp[:2, :2]   # along the closing axis, across it
    x, y = np.abs(local[:, 0]), np.abs(local[:, 1])
    inside = (x > opening / 2 - 0.004) & (x < opening / 2 + FINGER_OUT) & (y < FINGER_HALF_WIDTH)
    return not bool(inside.any())


def pregrasp(T_grasp: np.ndarray, back: float = PREGRASP_BACK) -> np.ndarray:
    """Where the approach to ``T_grasp`` starts: above it for a top grasp, behind it for a side one."""
    out = T_grasp.copy()
    if T_grasp[2, 2] < -0.5:           # tool pointing down: come down from above
        out[2, 3] += back
    else:                               # horizontal: come in along the tool axis
        out[:3, 3] -= T_grasp[:3, 2] * back
    return out


def support_height(dest: str, T_dest: np.ndarray) -> tuple[np.ndarray, float]:
    """(xy, z) of the surface an object is put on in or on ``dest`` standing at ``T_dest``."""
    m = CATALOGUE[dest]
    # the floor of an inside that starts above the bottom (tray, box, bowl), else the top (plate)
    z = m.inner.z0 if m.inner is not None and m.inner.z0 > 0 else m.height
    return T_dest[:2, 3].copy(), float(T_dest[2, 3] + z)


def tool_for(T_obj_goal: np.ndarray, T_tool_obj: np.ndarray) -> np.ndarray:
    """The tool pose that puts a held object (``T_tool_obj`` in the tool frame) at ``T_obj_goal``."""
    return T_obj_goal @ np.linalg.inv(T_tool_obj)
