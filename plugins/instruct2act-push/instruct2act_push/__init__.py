"""``push(o, d)``: slide ``o`` across the table towards ``d`` with the closed gripper.

An example third-party primitive. It is found by instruct2act through the entry point
``push = "instruct2act_push:Push"`` in the group ``instruct2act.primitives`` (see this
package's ``pyproject.toml``) and uses only the public contract: :class:`Primitive`,
:class:`RobotIO` (via ``self.io``), the blackboard estimates and the trackers of
``instruct2act.primitives.control``.

The path, in the robot's base frame (z = 0 is the table top), from the camera's estimates
of the two centres only: with ``u`` the horizontal unit vector from ``o`` towards ``d``,

1. rise straight up to the transit height (if below it),
2. fly to above the start point ``o - 5 cm u``,
3. descend until the closed pads' tips are 2 cm above the table (higher for a tall ``o``:
   the gripper's housing, wider than the pads, must pass over ``o``'s top, whose height
   is taken as twice the estimated centre's),
4. push along ``u`` until ``o``'s centre would be 6 cm short of ``d``.

Each leg is a straight line with min-jerk timing, tracked by one
:class:`~instruct2act.primitives.control.CartesianTracker` with the tool pointing straight
down. Friction does the rest: nothing checks where ``o`` ended up, and the blackboard
estimate of ``o`` is stale afterwards (a later step should locate it again).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from py_trees.common import Status

from instruct2act.primitives.base import Arg, Primitive
from instruct2act.primitives.control import CartesianTracker, TrajectoryReference
# the Gen3 gripper's geometry: where the pads' tips are relative to the tool frame
from instruct2act.worlds.grasping import PAD_HALF, PAD_OFFSET, SAFE_Z

__all__ = ["Push", "plan_path", "Leg"]
__version__ = "0.1.0"

BEHIND = 0.05            # m: the pads start this far behind o's centre (objects up to ~3.5 cm radius)
SHORT_OF = 0.06          # m: stop when o's centre would be this far from d's
TIP_HEIGHT = 0.02        # m: the pads' tips above the table while pushing (low: less torque to tip o over)
TOOL_TO_TIP = PAD_OFFSET + PAD_HALF
# the housing's bottom is 4.5 cm above the tool frame (gen3.yaml: tool_frame_z 0.120, housing to 0.075)
# and 9 x 6 cm across: it overhangs the pads, so it must clear the top of what is pushed
HOUSING_TO_TIP = 0.045 + TOOL_TO_TIP
TOP_CLEARANCE = 0.005    # m between the housing and the estimated top of o
SLOW_ZONE = 0.05         # m: the last part of the descent, near the table, at PUSH_SPEED
PUSH_SPEED = 0.05        # m/s, peak, for the descent and the push (contact: slow)
TRANSIT_SPEED = 0.15     # m/s, peak, in the air high above everything
SLACK = 3.0              # a leg may take this many times its planned duration (+2 s) before we call it stuck


@dataclass
class Leg:
    label: str           # what the feedback message says while it runs
    start: np.ndarray    # (3,) tool position
    end: np.ndarray
    speed: float

    def reference(self, dt: float) -> tuple[TrajectoryReference, float]:
        """The straight line with min-jerk timing, peak speed ``speed``, sampled every ``dt``."""
        length = float(np.linalg.norm(self.end - self.start))
        duration = max(1.875 * length / self.speed, 0.3)
        t = np.arange(0.0, duration + dt, dt)
        s = np.clip(t / duration, 0.0, 1.0)
        s = 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5
        return TrajectoryReference(t, self.start + s[:, None] * (self.end - self.start)), duration


def tool_down(direction: np.ndarray, R_now: np.ndarray) -> np.ndarray:
    """Tool z straight down, the pads closing across the horizontal ``direction`` (their side
    edges lead: the narrower footprint along the push, the wider face on ``o``); of that and its
    half-turn about z (the gripper is symmetric), the one nearer ``R_now``."""
    x = np.array([-direction[1], direction[0], 0.0])
    x /= np.linalg.norm(x)
    z = np.array([0.0, 0.0, -1.0])
    R = np.column_stack([x, np.cross(z, x), z])
    flip = R @ np.diag([-1.0, -1.0, 1.0])
    return R if np.trace(R_now.T @ R) >= np.trace(R_now.T @ flip) else flip


def plan_path(tool: np.ndarray, obj: np.ndarray, dest: np.ndarray) -> list[Leg]:
    """The legs from the tool position ``tool`` that push a centre at ``obj`` to ``SHORT_OF``
    from ``dest`` (all (3,), base frame). Empty when ``obj`` is that close already."""
    tool, obj, dest = (np.asarray(v, float).reshape(3) for v in (tool, obj, dest))
    gap = dest[:2] - obj[:2]
    dist = float(np.linalg.norm(gap))
    travel = dist - SHORT_OF
    if travel <= 1e-3:
        return []
    u = np.array([gap[0] / dist, gap[1] / dist, 0.0])
    z_tip = max(TIP_HEIGHT, 2.0 * obj[2] + TOP_CLEARANCE - HOUSING_TO_TIP)
    z_push = z_tip + TOOL_TO_TIP
    z_air = max(SAFE_Z, tool[2])
    start = np.array([obj[0], obj[1], z_push]) - BEHIND * u
    points = [("rising clear of the table", np.array([tool[0], tool[1], z_air]), TRANSIT_SPEED),
              ("moving behind the object", np.array([start[0], start[1], z_air]), TRANSIT_SPEED),
              ("descending behind the object", start + [0.0, 0.0, SLOW_ZONE], TRANSIT_SPEED),
              ("lowering the pads to the table", start, PUSH_SPEED),
              ("pushing", start + travel * u, PUSH_SPEED)]
    legs, here = [], tool
    for label, p, speed in points:
        if np.linalg.norm(p - here) > 1e-3:
            legs.append(Leg(label, here, p, speed))
            here = p
    return legs


class Push(Primitive):
    NAME = "push"
    ARGS = (Arg("o", "object", "what to push"), Arg("d", "location", "where towards"))
    PRE = ()         # "the gripper is empty" and "near(o, d)" are not in the checks vocabulary
    POST = ()
    HELP = "slide o across the table towards d with the closed gripper, friction only"

    def initialise(self) -> None:
        """Plan from the blackboard estimates; a reason to fail is kept for the first update."""
        self.feedback_message = ""
        self._why, self._legs, self._i, self._t_leg = None, [], 0, None
        o, d = self.values
        located = {v: self.located(v) for v in (o, d)}
        missing = [v for v in (o, d) if located[v] is None]
        if missing:
            self._why = f"the {missing[0]} has not been located (a locate({missing[0]}) step comes first)"
            return
        if self.held is not None:
            self._why = f"the gripper holds the {self.held.name}; push needs it empty"
            return
        T = self.io.tool_pose()
        legs = plan_path(T[:3, 3], located[o].position, located[d].position)
        if not legs:
            self.feedback_message = f"{self.step}: the {o} is within {SHORT_OF * 100:.0f} cm of the {d} already"
            return
        R = tool_down(np.asarray(located[d].position) - np.asarray(located[o].position), T[:3, :3])
        q = self.io.q
        for leg in legs:
            try:
                q = self.io.kin.ik(leg.end, R, q0=q, tol=5e-4, rot_tol=5e-3, restarts=8)
            except ValueError:
                self._why = f"the arm cannot reach the path ({leg.label}, tool at {np.round(leg.end, 3).tolist()})"
                return
        self.io.close_gripper()
        self._legs = [(leg, *leg.reference(self.io.dt)) for leg in legs]
        self._trackers = [CartesianTracker(self.io.kin, ref, rotation=R, limits=self.io.limits, dt=self.io.dt)
                          for _, ref, _ in self._legs]

    def update(self) -> Status:
        if self._why is not None:
            return self.fail(self._why)
        io = self.io
        while self._i < len(self._legs) and self._trackers[self._i].done:
            self._i, self._t_leg = self._i + 1, None
        if self._i == len(self._legs):
            io.hold()
            if self._legs:
                self.feedback_message = f"{self.step}: pushed"
            return Status.SUCCESS
        leg, _, duration = self._legs[self._i]
        if self._t_leg is None:
            self._t_leg = io.t
        elif io.t - self._t_leg > SLACK * duration + 2.0:
            return self.fail(f"the tool could not follow its path while {leg.label} (blocked?)")
        io.command_velocities(self._trackers[self._i].step(io.q, io.dq, io.t))
        self.feedback_message = f"{self.step}: {leg.label}"
        return Status.RUNNING
