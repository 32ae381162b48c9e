"""The scripted oracle: completes every task from the true object poses.

It knows where everything is (``World.pose``), plans with the kinematics module's IK
and moves the arm with joint-space motions at realistic speeds: no perception, no
learning. Objects are held by the gripper's friction only and never moved by hand.
It proves the world allows each task before anything smarter runs on it, and it is
what ``instruct2act world demo`` runs.

Cartesian segments (descend, lift, pour) are IK at waypoints a few centimetres apart,
followed in joint space with a smooth (minimum-jerk) time scaling.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .grasping import PAD_HALF, PAD_OFFSET, SAFE_Z, TABLE_CLEARANCE  # noqa: F401 (re-exported)
from .grasping import axis_angle as _axis_angle
from .grasping import grasp_candidates, pregrasp
from .grasping import homogeneous as _pose
from .grasping import rotz as _rotz
from .grasping import heading_on, side_on, support_height, top_down  # noqa: F401 (re-exported)
from .errors import UnreachableError
from .objects import CATALOGUE
from .robot import RETRACT
from .world import World

TRANSIT_SPEED = 0.3        # m/s peak for moves high above the table


def _minjerk(s: np.ndarray) -> np.ndarray:
    return 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5


class TaskFailed(RuntimeError):
    """The oracle could not complete a step (no grasp, nothing taken, ...)."""


@dataclass
class Oracle:
    """Drives ``world.robot`` through a task; ``world`` is stepped here, as the executive would."""

    world: World
    joint_speed: float = 1.0          # peak rad/s for free moves (the Gen3's hard limit is 1.22-1.40)
    linear_speed: float = 0.2         # peak m/s for Cartesian segments (Kinova's normal work: 0.1-0.25)
    grip_force: float = 60.0          # N
    log: list[str] = field(default_factory=list)

    # ------------------------------------------------------------------ motion
    @property
    def robot(self):
        return self.world.robot

    def tool(self) -> np.ndarray:
        return self.robot.frame_pose("tool")

    def ik(self, T: np.ndarray, q0: np.ndarray | None = None) -> np.ndarray:
        q0 = self.robot.q if q0 is None else q0
        return self.robot.kin.ik(T[:3, 3], T[:3, :3], q0=q0, tol=5e-4, rot_tol=5e-3, restarts=8)

    def follow(self, qs: list[np.ndarray], speed: float, settle: float = 0.3) -> None:
        """Track the joint path through ``qs`` at up to ``speed`` rad/s (min-jerk over the whole path)."""
        path = np.vstack([self.robot.q] + [np.asarray(q) for q in qs])
        seg = np.abs(np.diff(path, axis=0)).max(axis=1)
        cum = np.concatenate([[0.0], np.cumsum(seg)])
        total = cum[-1]
        w = self.world
        if total > 1e-6:
            duration = max(1.875 * total / speed, 0.2)      # min-jerk peaks at 1.875x the mean speed
            n = int(math.ceil(duration / w.dt))
            s = _minjerk(np.arange(1, n + 1) / n) * total
            for sk in s:
                i = min(int(np.searchsorted(cum, sk, side="right")) - 1, len(seg) - 1)
                f = 0.0 if seg[i] == 0 else (sk - cum[i]) / seg[i]
                self.robot.command_positions(path[i] + f * (path[i + 1] - path[i]))
                w.step(1)
        self.robot.command_positions(path[-1])
        for _ in range(int(settle / w.dt)):
            w.step(1)
            if np.abs(self.robot.q - path[-1]).max() < 2e-3 and np.abs(self.robot.dq).max() < 2e-2:
                break

    def _rate(self, qs: list[np.ndarray], seconds: float) -> float:
        """The joint speed that runs the path through ``qs`` (from here) in about ``seconds``."""
        jd = np.abs(np.diff(np.vstack([self.robot.q] + list(qs)), axis=0)).max(axis=1).sum()
        return max(1.875 * jd / seconds, 1e-3)

    def move_q(self, q, speed: float | None = None) -> None:
        self.follow([np.asarray(q, dtype=float)], speed or self.joint_speed)

    def line(self, T_goal: np.ndarray, speed: float | None = None, step: float = 0.02) -> None:
        """Move the tool along a straight line (and a slerp-like turn) to ``T_goal``."""
        T0 = self.tool()
        d = np.linalg.norm(T_goal[:3, 3] - T0[:3, 3])
        R_rel = T0[:3, :3].T @ T_goal[:3, :3]
        ang = math.acos(max(-1.0, min(1.0, (np.trace(R_rel) - 1) / 2)))
        n = max(1, int(math.ceil(max(d / step, ang / 0.15))))
        axis = np.array([R_rel[2, 1] - R_rel[1, 2], R_rel[0, 2] - R_rel[2, 0], R_rel[1, 0] - R_rel[0, 1]])
        qs, q = [], self.robot.q
        for k in range(1, n + 1):
            f = k / n
            R = T0[:3, :3] @ (_axis_angle(axis, f * ang) if ang > 1e-6 else np.eye(3))
            q = self.ik(_pose(R, T0[:3, 3] + f * (T_goal[:3, 3] - T0[:3, 3])), q)
            qs.append(q)
        # joint speed that gives about the linear speed along this path
        jd = np.abs(np.diff(np.vstack([self.robot.q] + qs), axis=0)).max(axis=1).sum()
        dur = max(d / (speed or self.linear_speed), ang / 0.8, 0.2)
        self.follow(qs, max(jd / dur, 1e-3))

    def move_to(self, T_goal: np.ndarray, speed: float | None = None, safe_z: float = SAFE_Z) -> None:
        """Go to ``T_goal`` over the top: rise to ``safe_z``, cross at that height, come down.

        Each leg is a straight tool line (IK waypoints followed in joint space), so nothing
        sweeps through the objects on the table.
        """
        cur = self.tool()
        if cur[2, 3] < safe_z - 0.01:
            up = cur.copy()
            up[2, 3] = safe_z
            self.line(up, speed=0.2)
        above = T_goal.copy()
        above[2, 3] = max(T_goal[2, 3], safe_z)
        self.line(above, speed=speed or TRANSIT_SPEED)
        if T_goal[2, 3] < above[2, 3] - 1e-4:
            self.line(T_goal, speed=0.15)

    def wait(self, seconds: float) -> None:
        self.world.step(int(round(seconds / self.world.dt)))

    # ------------------------------------------------------------------ gripper
    def open(self) -> None:
        self.robot.gripper.open(speed=0.1)
        self._settle_gripper(1.2)

    def close(self) -> None:
        self.robot.gripper.close(force=self.grip_force, speed=0.1)
        self._settle_gripper(1.2)

    def _settle_gripper(self, limit: float) -> None:
        w, g = self.world, self.robot.gripper
        last = g.opening
        for k in range(int(limit / w.dt)):
            w.step(1)
            if k % 6 == 5:
                now = g.opening
                if abs(now - last) < 2e-5:
                    break
                last = now

    # ------------------------------------------------------------------ grasps
    def grasp_pose(self, name: str) -> np.ndarray:
        """The tool pose that grasps ``name`` where it stands now (its catalogue grasp, from the
        true pose): the first candidate the arm reaches with its pre-grasp."""
        for Tg in grasp_candidates(name, self.world.transform(name), self.tool()[:3, :3]):
            if self.reachable([pregrasp(Tg), Tg]):
                return Tg
        raise TaskFailed(f"reach({name}): no grasp of the {name} is reachable")

    @staticmethod
    def _pregrasp(name: str, Tg: np.ndarray) -> np.ndarray:
        return pregrasp(Tg)

    def reachable(self, poses: list[np.ndarray]) -> list[np.ndarray] | None:
        """IK of each pose in turn (each seeded with the last); None if one is out of reach."""
        qs, q = [], self.robot.q
        for T in poses:
            try:
                q = self.ik(T, q)
            except UnreachableError:
                return None
            qs.append(q)
        return qs

    def pick(self, name: str, lift: float = 0.12) -> np.ndarray:
        """Reach, grasp and lift ``name``; returns the object's pose in the tool frame."""
        w = self.world
        Tg = self.grasp_pose(name)
        back = self._pregrasp(name, Tg)
        self.robot.gripper.open(speed=0.1)
        self.move_to(back)
        self.line(Tg, speed=0.1)
        self.close()
        if not w.held(name):
            raise TaskFailed(f"grasp({name}): the pads do not hold it")
        T_obj = np.linalg.inv(self.tool()) @ w.transform(name)
        up = self.tool()
        up[2, 3] += lift
        self.line(up, speed=0.12)
        self.log.append(f"picked {name}")
        return T_obj

    def tool_for(self, T_obj_goal: np.ndarray, T_tool_obj: np.ndarray) -> np.ndarray:
        """The tool pose that puts a held object (``T_tool_obj`` in the tool frame) at ``T_obj_goal``."""
        return T_obj_goal @ np.linalg.inv(T_tool_obj)

    def upright_goal(self, name: str, xy, z: float, turn: float = 0.0) -> np.ndarray:
        """The held object upright at its current yaw (plus ``turn``), its bottom centre at (xy, z)."""
        R = self.world.transform(name)[:3, :3]
        yaw = math.atan2(R[1, 0], R[0, 0]) + turn
        return _pose(_rotz(yaw), [xy[0], xy[1], z])

    def support_height(self, dest: str) -> tuple[np.ndarray, float]:
        if dest == "table":
            raise ValueError("use an explicit xy for the table")
        return support_height(dest, self.world.transform(dest))

    def carry(self, name: str, T_tool_obj: np.ndarray, xy, z_bottom: float, carry_z: float = 0.16) -> None:
        """Carry the held object high, over to (xy) and down until its bottom is at ``z_bottom``."""
        turn = 0.0
        if name == "bottle":
            # round, held side-on: turn it about its axis so the arm reaches the destination side-on
            cur = self.tool()[:3, 2]
            here = math.atan2(cur[1], cur[0])
            radial = math.atan2(xy[1], xy[0])
            for want in (radial + math.pi / 2, radial - math.pi / 2, radial, radial + math.pi / 4, radial - math.pi / 4):
                turn = want - here
                poses = [self.tool_for(self.upright_goal(name, xy, z, turn), T_tool_obj) for z in (carry_z, z_bottom)]
                if self.reachable(poses) is not None:
                    break
        above = self.tool_for(self.upright_goal(name, xy, max(z_bottom, carry_z), turn), T_tool_obj)
        cur = self.tool()
        if cur[2, 3] < above[2, 3] - 0.01:
            up = cur.copy()
            up[2, 3] = above[2, 3]
            self.line(up, speed=0.15)
        self.move_to(above, safe_z=above[2, 3])
        # the object may have crept in the grasp on the way: put it down from where it really is
        self.line(self.tool_for(self.upright_goal(name, xy, z_bottom, turn), self.held_in_tool(name)), speed=0.08)

    def release_and_back(self, distance: float = 0.10) -> None:
        """Open, back off along the approach, and rise clear of everything before any free move."""
        approach = self.tool()[:3, 2]
        self.open()
        back = self.tool()
        if approach[2] < -0.5:                      # top-down: straight up
            back[2, 3] += distance
        else:                                       # side-on: back out (if the arm can), then up
            back[:3, 3] -= approach * distance
            try:
                self.line(back, speed=0.12)
            except UnreachableError:                # at the edge of reach: the open pads clear it upwards
                pass
            back = self.tool()
            back[2, 3] += 0.12
        self.line(back, speed=0.15)

    def retract(self) -> None:
        """Rise clear, carry the tool along a line to the retract pose's, then settle the joints there."""
        for z in (0.34, SAFE_Z):
            cur = self.tool()
            if cur[2, 3] >= z - 0.01:
                break
            cur[2, 3] = z
            try:
                self.line(cur, speed=0.2)
                break
            except UnreachableError:
                continue
        try:
            self.line(self.robot.kin.fk(RETRACT, "tool"), speed=TRANSIT_SPEED)
        except UnreachableError:
            pass                                    # no straight way: the joint move alone
        self.move_q(self._wrapped(RETRACT))

    def _wrapped(self, q_named: np.ndarray) -> np.ndarray:
        """A named pose with the continuous joints taken the short way from here."""
        q = np.array(q_named, dtype=float)
        cur = self.robot.q
        cont = self.robot.kin.continuous
        q[cont] = cur[cont] + (q[cont] - cur[cont] + np.pi) % (2 * np.pi) - np.pi
        return q

    # ------------------------------------------------------------------ tasks
    def pick_up(self, o: str) -> None:
        T_obj = self.pick(o, lift=0.02)
        T = self.tool_for(self.upright_goal(o, self.world.pose(o)[0][:2], 0.12), T_obj)
        self.line(T, speed=0.12)

    def pick_place(self, o: str, d: str) -> None:
        T_obj = self.pick(o)
        xy, z = self.support_height(d)
        # a bottle held side-on hangs its full height below the wrist: carry it lower, within reach
        self.carry(o, T_obj, xy, z + (0.005 if o == "bottle" else 0.012), carry_z=0.13 if o == "bottle" else 0.16)
        self.release_and_back()
        self.retract()

    def give(self, o: str) -> None:
        T_obj = self.pick(o)
        centre, _ = self.world.hand_over_zone
        goal = self.upright_goal(o, centre[:2], centre[2] - CATALOGUE[o].com[2])
        self.move_to(self.tool_for(goal, T_obj))
        self.wait(0.8)                       # present it still: the person takes only what was held out
        self.open()
        for _ in range(int(1.0 / self.world.dt)):
            if self.world.given(o):
                break
            self.world.step(1)
        if not self.world.given(o):
            raise TaskFailed(f"give({o}, person): the person did not take it")
        self.release_and_back()
        self.retract()

    def wipe(self, tool: str = "sponge") -> None:
        w = self.world
        T_obj = self.pick(tool, lift=0.03)
        marks = np.array(w.layout.dirt_marks).reshape(-1, 2)
        lo = marks.min(axis=0) - w.layout.dirt_radius
        hi = marks.max(axis=0) + w.layout.dirt_radius
        (cx, cy), (sx, sy) = (lo + hi) / 2, hi - lo
        R = w.transform(tool)[:3, :3]
        yaw = math.atan2(R[1, 0], R[0, 0])
        hx, hy = CATALOGUE[tool].extra["half"]
        # sweeps along x, rows across y; the sponge's footprint covers a band per row
        rows = max(1, int(math.ceil(sy / (2 * hy * 0.8))))
        ys = np.linspace(cy - sy / 2 + hy * 0.7, cy + sy / 2 - hy * 0.7, rows) if rows > 1 else [cy]
        x0, x1 = cx - sx / 2 - 0.005, cx + sx / 2 + 0.005
        press = -0.002                     # pressed on the table top: a mark comes off under a pressing sponge
        def at(x, y, z):
            return self.tool_for(_pose(_rotz(yaw), [x, y, z]), T_obj)
        self.move_to(at(x0, ys[0], 0.03))
        self.line(at(x0, ys[0], press), speed=0.05)
        for i, y in enumerate(ys):
            xa, xb = (x0, x1) if i % 2 == 0 else (x1, x0)
            self.line(at(xa, y, press), speed=0.08)
            self.line(at(xb, y, press), speed=0.08)
        self.line(at(xb, ys[-1], 0.03), speed=0.08)
        self.release_and_back(0.08)
        self.retract()

    def stir(self, c: str, tool: str = "spoon", turns: float = 2.3, tilt_deg: float = 50.0) -> None:
        w = self.world
        T_obj = self.pick(tool, lift=0.15)
        T_c = w.transform(c)
        m = CATALOGUE[c]
        centre = T_c[:3, 3]
        tip_local = np.array(CATALOGUE[tool].tip)
        r = min(0.03, 0.45 * m.inner.half[0])
        z_tip = centre[2] + m.inner.z0 + 0.022
        # the tool points its tip back towards the robot, so the wrist stays between the two
        psi = math.atan2(centre[1], centre[0]) + math.pi
        R = _rotz(psi) @ _axis_angle(np.array([0, 1.0, 0]), math.radians(tilt_deg))

        def at(phi: float, dz: float = 0.0):
            tip = np.array([centre[0] + r * math.cos(phi), centre[1] + r * math.sin(phi), z_tip + dz])
            return self.tool_for(_pose(R, tip - R @ tip_local), T_obj)

        self.move_to(at(0.0, 0.10))
        # the spoon may have crept in the pads on the way (several mm): circle with its tip where it is now
        T_obj = self.held_in_tool(tool)
        self.line(at(0.0), speed=0.06)
        qs, q = [], self.robot.q
        n = int(math.ceil(turns * 24))
        for k in range(1, n + 1):
            q = self.ik(at(2 * math.pi * k / 24), q)
            qs.append(q)
        circumference = 2 * math.pi * r * turns
        jd = np.abs(np.diff(np.vstack([self.robot.q] + qs), axis=0)).max(axis=1).sum()
        self.follow(qs, 1.875 * jd / (circumference / 0.10))     # the tip at about 0.1 m/s
        self.log.append(f"stirred {c}")
        # release(tool): leave it leaning in the container, then retract()
        self.open()
        up = self.tool()
        up[:3, 3] -= up[:3, 2] * 0.06               # back off along the fingers first
        self.line(up, speed=0.1)
        self.retract()

    def held_in_tool(self, name: str) -> np.ndarray:
        """The held object's true pose in the tool frame now (it may have slipped since the grasp)."""
        return np.linalg.inv(self.tool()) @ self.world.transform(name)

    def pour(self, o: str, c: str, tilt_deg: float = 135.0, hold_s: float = 2.5) -> None:
        """Carry ``o`` over ``c``, tip it about a horizontal axis with its mouth held just above
        ``c``'s rim until the water has run out, tip it back and put it down where it was.

        The oracle re-reads the bottle's true pose in the gripper at every waypoint, so a grasp
        that creeps under the shifting water still lands the mouth over the container.
        """
        w = self.world
        start = w.pose(o)[0][:2].copy()
        T_obj = self.pick(o, lift=0.12)
        G = w.transform(c)[:3, 3]
        mouth_local = np.array(CATALOGUE[o].extra["mouth"])
        rim = G + np.array([0, 0, CATALOGUE[c].height])
        radial = np.array([G[0], G[1], 0.0]) / np.linalg.norm(G[:2])
        tangent = np.cross([0, 0, 1.0], radial)

        def bottle_at(h: np.ndarray, s: float, theta_deg: float) -> np.ndarray:
            # upright as grasped with the tool side-on along h, then tipped about h, top towards s * (z x h)
            R_b = _axis_angle(h, -s * math.radians(theta_deg)) @ heading_on(T_obj[:3, :3], h) @ T_obj[:3, :3]
            # the mouth just above the rim, set back against the way the water leaves it; while the
            # bottle still points up its body hangs below the mouth, so the mouth rides higher
            out = R_b[:2, 2] / max(np.linalg.norm(R_b[:2, 2]), 1e-9)
            e = math.radians(max(0.0, 90.0 - theta_deg))
            dz = 0.028 + 0.075 * math.tan(e) + 0.032 * (1 / math.cos(e) - 1)
            M = rim + np.array([-0.016 * out[0], -0.016 * out[1], dz])
            return _pose(R_b, M - R_b @ mouth_local)

        tilts = [60.0, 75.0] + list(np.arange(85.0, tilt_deg + 1e-6, 5.0))
        plan = None
        for h in (tangent, -tangent, radial):
            for s in (1.0, -1.0):
                if self.reachable([self.tool_for(bottle_at(h, s, th), T_obj) for th in tilts]) is not None:
                    plan = (h, s)
                    break
            if plan:
                break
        if plan is None:
            raise TaskFailed(f"tilt({o}, {c}): no pouring pose over the {c} is reachable")
        h, s = plan
        self.move_to(self.tool_for(bottle_at(h, s, tilts[0]), T_obj))

        def tip(angles: list[float], seconds: float) -> None:
            for th in angles:
                q = self.ik(self.tool_for(bottle_at(h, s, th), self.held_in_tool(o)))
                self.follow([q], self._rate([q], seconds / len(angles)), settle=0.0)

        tip(tilts[1:3], 2.0)
        tip(tilts[3:], 3.5)             # slowly past the angle where the water starts to run
        self.wait(hold_s)
        tip(tilts[::-1][1:], 2.0)
        # upright again, high, then down where it was picked from
        R_up = heading_on(T_obj[:3, :3], h) @ T_obj[:3, :3]
        self.move_to(self.tool_for(_pose(R_up, [start[0], start[1], 0.16]), self.held_in_tool(o)))
        self.line(self.tool_for(_pose(R_up, [start[0], start[1], 0.006]), self.held_in_tool(o)), speed=0.08)
        self.release_and_back()
        self.retract()


@dataclass(frozen=True)
class Task:
    """A task the oracle can run, with the checks that say it succeeded."""

    name: str
    run: Callable[[Oracle], None]
    checks: tuple[str, ...]
    after_s: float = 0.5          # let things settle before checking


def _pick_up_hold(o: Oracle, name: str, height: float = 0.10, hold_s: float = 2.0, slip: float = 0.005) -> None:
    """Pick ``name`` up and hold it still for ``hold_s``: it must stay ``height`` clear and not slip."""
    o.pick_up(name)
    before = np.linalg.inv(o.tool()) @ o.world.transform(name)
    o.wait(hold_s)
    after = np.linalg.inv(o.tool()) @ o.world.transform(name)
    moved = float(np.linalg.norm(after[:3, 3] - before[:3, 3]))
    z = float(o.world.pose(name)[0][2])
    if z < height - 0.002:
        raise TaskFailed(f"lift({name}): its bottom is {z:.3f} m above the table, short of {height} m")
    if moved > slip:
        raise TaskFailed(f"lift({name}): it slipped {1000 * moved:.1f} mm in the gripper in {hold_s} s")


TASKS: dict[str, Task] = {
    "pick_place": Task("pick_place", lambda o: o.pick_place("can", "tray"), ("on(can, tray)", "upright(can)")),
    "pick_place_bottle": Task("pick_place_bottle", lambda o: o.pick_place("bottle", "tray"),
                              ("on(bottle, tray)", "upright(bottle)")),
    "pick_up": Task("pick_up", lambda o: _pick_up_hold(o, "can"), ("held(can)",), after_s=0.0),
    "give": Task("give", lambda o: o.give("can"), ("given(can)",)),
    "wipe": Task("wipe", lambda o: o.wipe("sponge"), ("wiped(table) >= 0.9",)),
    "stir": Task("stir", lambda o: o.stir("bowl", "spoon"), ("stirred(bowl) >= 2", "upright(bowl)")),
    "pour": Task("pour", lambda o: o.pour("bottle", "glass"),
                 ("poured(bottle, glass) >= 0.8", "upright(bottle)", "on(bottle, table)")),
}


def evaluate(world: World, checks: tuple[str, ...]) -> dict[str, object]:
    """Each check's value; a check written ``expr >= k`` also reports the value of ``expr``."""
    out: dict[str, object] = {}
    for chk in checks:
        out[chk] = world.check(chk)
        expr, op, _ = chk.partition(">=")
        if op:
            out[expr.strip()] = float(world.check(expr))
    return out


def unmet(values: dict[str, object]) -> list[str]:
    """The judged checks of ``evaluate``'s values that do not hold; a bare measure reported beside
    its comparison ("poured(bottle, glass)": 0.9) is not judged."""
    return [c for c, v in values.items() if v is False or v is None]


def run_task(world: World, task: str) -> tuple[bool, dict[str, object], str | None]:
    """Run ``task`` with the oracle on ``world``; returns (success, check values, failure reason)."""
    t = TASKS[task]
    o = Oracle(world)
    reason = None
    try:
        t.run(o)
        world.step(int(t.after_s / world.dt))
    except (TaskFailed, UnreachableError) as exc:   # bad input (a WorldError) is the caller's, exit 2
        reason = str(exc)
    values = evaluate(world, t.checks)
    ok = reason is None and all(values[c] for c in t.checks)
    return ok, values, reason
