"""The built-in leaves: locate, reach, grasp, lift, move, tilt, place, give, wipe, stir, release, retract.

They follow the paper's robot action network: ``locate`` finds source and goal with the
wrist camera *before* the grasp (once something is held the view is partly blocked),
``reach`` flies a DATRN reference fitted on the ``approach`` demonstration to the
pre-grasp pose and re-localises its target at camera rate on the way, updating the
DATRN goal; ``move`` and ``place`` fly the ``transport`` and ``place`` demonstrations.
Every reference is tracked by the PD loop (:class:`~.control.CartesianTracker`, damped
least squares on pinocchio's Jacobian, ruckig limiting every command); ``retract`` is a
ruckig joint move. Grasp poses come from :mod:`instruct2act.worlds.grasping` applied to
the camera's *estimate*; a leaf never reads a true pose.

Each leaf's work is a generator, :meth:`_Leaf.run`, that yields once per control
period; ``update`` advances it by one step. So a leaf never blocks, and the loop that
ticks the tree is the only place the physics is stepped.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
from py_trees.common import Access, Status

from instruct2act.worlds import grasping as G
from instruct2act.worlds.errors import UnreachableError
from instruct2act.worlds.objects import CATALOGUE, FOOTPRINT

from .base import Arg, Held, Primitive
from .control import CartesianTracker, DatrnReference, JointMove, Limits, TrajectoryReference

CAMERA_PERIOD = 0.2        # s between re-localisations while reaching (a 5 Hz wrist frame)
RELOCALISE_GATE = 0.03     # m: a re-localised estimate farther than this from the last is ignored
CARRY_CLEARANCE = 0.10     # m the held object's bottom stays above its destination while carried
PLACE_OVER = 0.03          # m: a held object this near above its place goes straight down
PLACE_CLEARANCE = 0.012    # m above an (estimated) support where place lets the object down
TABLE_PLACE_CLEARANCE = 0.005   # m above the table top (z = 0, known): a tall bottle is not dropped
LIFT = 0.12                # m
ARM_TABLE_GAP = 0.01       # m the upper arm, elbow and forearm keep above the table in a planned pose
ARM_OBSTACLE_GAP = 0.015   # m the forearm and wrist keep from what the camera saw, in a planned pose
# m the bottle's mouth stays above the container's rim when pouring: its neck, nearly level at
# the start of the flow, passes over the rim, whose position is known to a centimetre
POUR_ABOVE_RIM = 0.04
POUR_HIGHER = 0.015        # m more, where the arm would meet a neighbour of the container at POUR_ABOVE_RIM
# survey: the observation targets this near a pour's container are looked from, unless a view
# already looked at the table this near them; the forearm swings ~40 cm around the container
SURVEY_RADIUS, SURVEY_SEEN = 0.40, 0.10
LOST_TRACK, LOST_TRACK_S = 0.05, 2.0   # m off the reference, s: the motion is stuck
BLOCKED_S = 3.0            # s a motion whose reference is over may stay short of its goal, not closing in
HAND_HALF_WIDTH = 0.07      # m: half the open hand's width across its way in, fingers and a margin
SIDE_APPROACH_ABOVE = 0.05  # m: a side grasp's approach comes down behind the object from this far above its top
OWN_MARGIN = 0.008         # m beyond an object's footprint where the depth points are still its own
HAND_OVER_S = 1.0          # s the object is presented still before release lets the person take it


class LeafFailed(Exception):
    """Raised inside a leaf's run(): the leaf fails with this reason."""


def _minjerk(s):
    return 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5


def _log_rot(R: np.ndarray) -> np.ndarray:
    ang = math.acos(max(-1.0, min(1.0, (np.trace(R) - 1) / 2)))
    if ang < 1e-9:
        return np.zeros(3)
    axis = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    n = np.linalg.norm(axis)
    if n < 1e-9:                       # a half turn: any axis of the symmetric part
        w, v = np.linalg.eigh((R + np.eye(3)) / 2)
        axis = v[:, -1]
        return axis * ang
    return axis / n * ang


def _turning(R0: np.ndarray, R1: np.ndarray, duration: float):
    """The tool rotation over time: from ``R0`` to ``R1`` along the shortest turn, min-jerk in time."""
    w = _log_rot(R0.T @ R1)
    ang = float(np.linalg.norm(w))
    if ang < 1e-6:
        return R1.copy()
    axis = w / ang

    def at(t: float) -> np.ndarray:
        s = _minjerk(min(max(t / max(duration, 1e-6), 0.0), 1.0))
        return R0 @ G.axis_angle(axis, s * ang)
    return at


def line_reference(p0: np.ndarray, p1: np.ndarray, speed: float, dt: float, min_s: float = 0.3):
    """A straight line from ``p0`` to ``p1`` with min-jerk timing at about ``speed`` m/s."""
    d = float(np.linalg.norm(p1 - p0))
    duration = max(1.875 * d / speed, min_s)
    t = np.arange(0.0, duration + dt, dt)
    s = _minjerk(np.clip(t / duration, 0, 1))
    return TrajectoryReference(t, p0 + s[:, None] * (p1 - p0)), duration


def _eased_clock(n: int, dt: float, ramp: float) -> np.ndarray:
    """Times for ``n`` samples of a path recorded every ``dt`` s, slowed at both ends so the path
    starts and stops at rest (speed eased in and out over ``ramp`` s) instead of at full speed."""
    tau = np.arange(n) * dt                     # the path's own clock
    speed = np.clip(np.minimum(tau, tau[-1] - tau) / ramp, 0.0, 1.0)
    speed = np.maximum(_minjerk(speed), 0.3)    # at the ends, a third of the path's speed at least
    return np.concatenate([[0.0], np.cumsum(np.diff(tau) / speed[1:])])


class _Leaf(Primitive):
    """A leaf whose work is the generator :meth:`run` (one ``yield`` per control period)."""

    TIMEOUT = 30.0            # simulated s; the executive adds its own timeout on top

    def initialise(self) -> None:
        self.feedback_message = ""
        self._t0 = self.io.t
        self._gen = self.run()

    def update(self) -> Status:
        if self.io.t - self._t0 > self.TIMEOUT:
            return self.fail(f"did not finish within {self.TIMEOUT:.0f} s")
        try:
            next(self._gen)
        except StopIteration:
            self.io.hold()
            return Status.SUCCESS
        except LeafFailed as e:
            return self.fail(str(e))
        return Status.RUNNING

    def run(self):
        raise NotImplementedError
        yield

    # -- motions (generators) ------------------------------------------------------
    def track(self, tracker, settle_tol: float = 0.01, stall_s: float = 0.5, before_step=None,
              give_up_s: float | None = None):
        """Run ``tracker`` until it is done. A Cartesian motion whose reference is over and whose
        error, already under ``settle_tol`` m, has stopped shrinking for ``stall_s`` is done too:
        near a joint limit the last millimetres (or the last hundredth of a radian) can take the
        PD loop seconds. ``give_up_s``: a motion blocked (its error not shrinking) that long after
        its reference ended stops wherever it is (small moves that may meet an obstacle).
        ``before_step()`` runs each period first (a re-localisation)."""
        io = self.io
        best, since, off_since, ref_over = np.inf, io.t, None, None
        while True:
            if before_step is not None:
                before_step()
            cmd = tracker.step(io.q, io.dq, io.t)
            if tracker.done:
                io.hold()
                return
            err = getattr(tracker, "error", None)
            if err is not None:
                # far off the reference for long: a joint limit or an obstacle holds the arm back
                off_since = (io.t if off_since is None else off_since) if err > LOST_TRACK else None
                if off_since is not None and io.t - off_since > LOST_TRACK_S:
                    io.hold()
                    if give_up_s is not None:      # a small move that may meet an obstacle: it ends here
                        return
                    raise LeafFailed(f"the arm stalled {100 * err:.0f} cm off its path (a joint limit or an obstacle)")
            if err is not None and tracker.reference.finished(io.t - tracker._t0):
                ref_over = io.t if ref_over is None else ref_over
                if give_up_s is not None and io.t - ref_over > 3 * give_up_s:
                    io.hold()               # still creeping against the obstacle: stop anyway
                    return
                if err < best - 2e-4:
                    best, since = err, io.t
                elif err < settle_tol and io.t - since > stall_s:
                    io.hold()
                    return
                elif give_up_s is not None and io.t - since > give_up_s:
                    io.hold()
                    return
                elif give_up_s is None and io.t - since > BLOCKED_S:
                    # short of the goal and no longer closing in: something holds the arm back,
                    # and waiting out the leaf's timeout would not move it
                    io.hold()
                    raise LeafFailed(f"the arm stopped {100 * err:.1f} cm short of its goal (something is in the way)")
            io.command_velocities(cmd)
            yield

    def settled_at(self, q, limits=None):
        """A joint move to ``q``, then a quarter second held still: the arm settles before a frame.
        ``limits``: gentler ones than the arm's (a tool held in the pads)."""
        yield from self.track(JointMove(q, limits=limits or self.io.limits, dt=self.io.dt))
        for _ in range(int(0.25 / self.io.dt)):
            self.io.hold()
            yield

    def look_from_above(self, xy, limits=None, **view):
        """An observation pose aimed at the table point ``xy`` (skipped where the arm cannot reach
        one); ``view``: ``distance`` and ``tilt`` of :func:`~instruct2act.perception.analyzer.observation_pose`."""
        from instruct2act.perception.analyzer import observation_pose
        from instruct2act.worlds.errors import UnreachableError

        try:
            q = observation_pose(self.io.kin, tuple(xy), q0=self.io.q, **view)
        except UnreachableError:
            return
        yield from self.settled_at(q, limits)

    def line_to(self, T_goal: np.ndarray, speed: float = 0.1, turn_speed: float = 0.8,
                give_up_s: float | None = None):
        """A straight line to ``T_goal`` at about ``speed`` m/s, turning at most ``turn_speed`` rad/s."""
        T0 = self.io.tool_pose()
        ang = float(np.linalg.norm(_log_rot(T0[:3, :3].T @ T_goal[:3, :3])))
        ref, duration = line_reference(T0[:3, 3], T_goal[:3, 3], speed, self.io.dt,
                                       min_s=max(0.3, 1.875 * ang / turn_speed))
        yield from self.track(CartesianTracker(self.io.kin, ref, rotation=_turning(T0[:3, :3], T_goal[:3, :3], duration),
                                               limits=self.io.limits, dt=self.io.dt), give_up_s=give_up_s)

    def follow(self, t: np.ndarray, path: np.ndarray, rotation, posture=None, give_up_s: float | None = None):
        """Track a precomputed tool path (positions at times ``t``) with ``rotation`` (a matrix or a
        function of the path's time); ``posture``: joints to keep near (see :meth:`posture_along`);
        ``give_up_s``: as :meth:`track`'s (a path pressed on something ends where it is)."""
        yield from self.track(CartesianTracker(self.io.kin, TrajectoryReference(t, path), rotation=rotation,
                                               limits=self.io.limits, dt=self.io.dt, posture=posture),
                              give_up_s=give_up_s)

    def posture_along(self, poses, every: int = 5):
        """The joints of ``poses`` (one a control period) solved in turn from the arm's joints now,
        as :meth:`reachable` checks them, as a function of the path's time; None where a pose has
        no solution close to the last."""
        q, qs = self.io.q, []
        idx = list(range(0, len(poses), every)) + [len(poses) - 1]
        for k in idx:
            try:
                q = self.io.kin.ik(poses[k][:3, 3], poses[k][:3, :3], q0=q, tol=1e-3, rot_tol=1e-2, restarts=0)
            except UnreachableError:
                return None
            qs.append(q)
        qs, tk = np.array(qs), np.array(idx, float) * self.io.dt

        def at(tr: float) -> np.ndarray:
            return np.array([np.interp(tr, tk, qs[:, j]) for j in range(7)])
        return at

    def datrn_to(self, demo: str, T_goal: np.ndarray, speed: float = 0.12, retarget=None):
        """Fly the DATRN of ``demo`` from here to ``T_goal``; ``retarget()`` (called at camera rate)
        may return a new goal position, which the DATRN takes on the way."""
        io = self.io
        T0 = io.tool_pose()
        d = float(np.linalg.norm(T_goal[:3, 3] - T0[:3, 3]))
        duration = max(1.875 * d / speed, 1.0)
        ref = DatrnReference(io.demo_model(demo), T0[:3, 3], T_goal[:3, 3], duration=duration, dt=io.dt)
        tracker = CartesianTracker(io.kin, ref, rotation=_turning(T0[:3, :3], T_goal[:3, :3], duration),
                                   limits=io.limits, dt=io.dt)
        next_look = [io.t + CAMERA_PERIOD]

        def look():
            if retarget is not None and io.t >= next_look[0] and io.t - self._t0 < duration:
                next_look[0] = io.t + CAMERA_PERIOD
                goal = retarget()
                if goal is not None:
                    tracker.set_target(goal)
        yield from self.track(tracker, before_step=look)

    def wait_gripper(self, limit: float = 1.2):
        """Let the fingers run until they stop (or ``limit`` s)."""
        io = self.io
        last, t_end, k = io.opening, io.t + limit, 0
        while io.t < t_end:
            io.hold()
            yield
            k += 1
            if k % 6 == 0:
                now = io.opening
                if abs(now - last) < 2e-5:
                    return
                last = now

    # -- what the leaves know -----------------------------------------------------------
    def need_located(self, o: str):
        loc = self.located(o)
        if loc is None:
            raise LeafFailed(f"the {o} has not been located (a locate({o}) step comes first)")
        return loc

    def need_tool(self, usual: str) -> Held:
        """Whatever tool is held (the plan grasped it just before), or the reason there is none."""
        if self.held is None or not self.io.something_between_pads():
            raise LeafFailed(f"there is no tool in the gripper (a grasp of the {usual} comes first)")
        return self.held

    def need_held(self, o: str) -> Held:
        held = self.held
        if held is None or held.name != o:
            raise LeafFailed(f"the {o} is not in the gripper")
        if not self.io.something_between_pads():
            raise LeafFailed(f"the gripper has lost the {o}")
        return held

    def reachable(self, poses, continuous: bool = False, avoid: np.ndarray | None = None) -> bool:
        """The arm can reach each of ``poses`` in turn. ``continuous``: it can follow them
        (closely spaced) without a jump, each solved from the last one's joints as the PD loop
        would move them, never from a fresh start (which may find another arm configuration
        that the path cannot get to). ``avoid``: points (N, 3) its forearm and wrist keep
        ``ARM_OBSTACLE_GAP`` from."""
        q = self.io.q
        tol, rot_tol, restarts = (1e-3, 1e-2, 0) if continuous else (5e-4, 5e-3, 8)
        for T in poses:
            try:
                q_next = self.io.kin.ik(T[:3, 3], T[:3, :3], q0=q, tol=tol, rot_tol=rot_tol, restarts=restarts)
            except UnreachableError:
                return False
            if continuous and np.max(np.abs(q_next - q)) > 0.5:
                return False
            if not self.clear_of_table(q_next):
                return False
            if avoid is not None and len(avoid) and not self.clear_of_points(q_next, avoid):
                return False
            q = q_next
        return True

    def clear_of_points(self, q, points: np.ndarray) -> bool:
        """The forearm and wrist at ``q`` (:data:`~instruct2act.worlds.kinematics.REACH_LINKS`'
        cylinders) stay ``ARM_OBSTACLE_GAP`` from every one of ``points``."""
        a, b, radius = self.io.kin.link_segments(q)
        ab = b - a
        rel = points[None, :, :] - a[:, None, :]                                  # (links, N, 3)
        f = np.clip(np.einsum("lnk,lk->ln", rel, ab) / np.einsum("lk,lk->l", ab, ab)[:, None], 0.0, 1.0)
        d = np.linalg.norm(rel - f[..., None] * ab[:, None, :], axis=2)
        return bool(np.all(d >= radius[:, None] + ARM_OBSTACLE_GAP))

    def clear_of_table(self, q) -> bool:
        """The upper arm, elbow and forearm at ``q`` stay ``ARM_TABLE_GAP`` above the table. The
        IK knows the joint limits, not the table: an elbow left on it made the arm push at its
        shoulder's full torque, and the tool lag, jolt and squeeze what it held."""
        z, radius, _ = self.io.kin.body_heights(q)
        return bool(np.min(z - radius) >= ARM_TABLE_GAP)

    def estimated_pose(self, o: str, loc) -> np.ndarray:
        """``o``'s frame from the camera's estimate; a grasp that needs its yaw needs the estimate's."""
        if G.needs_yaw(o) and loc.yaw is None:
            raise LeafFailed(f"grasping the {o} needs its long axis, which the camera did not make out")
        return G.object_pose(loc.position, loc.yaw or 0.0, o)

    def held_object_pose(self, held: Held) -> np.ndarray:
        """Where the held object is believed to be now: the tool pose times the grasp."""
        return self.io.tool_pose() @ held.T_tool_obj


def _obj(name="o", kind="object", help=""):
    return Arg(name, kind, help)


class Locate(_Leaf):
    NAME = "locate"
    ARGS = (_obj(help="the object to find"),)
    HELP = "find o with the wrist camera: the current view, then a scan of observation poses"

    def run(self):
        from instruct2act.perception.analyzer import observation_poses

        (o,) = self.values
        prev = self.located(o)
        for result in self.io.analyzer.scan_steps(o, self.io, observation_poses(self.io), self.io.dt,
                                                  hint=None if prev is None else prev.position):
            if result is None:
                yield
            elif not result.found:
                raise LeafFailed(result.reason)
        if G.needs_yaw(o) and result.yaw is None:
            # the grasp needs the long axis: look again from above it, where its footprint shows whole
            yield from self.look_from_above(result.position[:2])
            again = self.io.analyzer.locate(o, hint=result.position)
            if again.found and np.linalg.norm(again.position - result.position) < 0.1:
                result = again
        self.remember(result)


class Survey(_Leaf):
    NAME = "survey"
    ARGS = (_obj(help="the object whose surroundings are mapped"),)
    HELP = ("look over the table around o from the observation poses no view has looked from yet, "
            "mapping what stands there: a pour swings the forearm low around its container after the "
            "held vessel has blocked the camera")

    def run(self):
        from instruct2act.perception.analyzer import OBSERVATION_TARGETS, observation_pose

        (o,) = self.values
        xy = self.need_located(o).position[:2]
        analyzer, start = self.io.analyzer, self.io.q.copy()
        moved = False
        for t in OBSERVATION_TARGETS:
            if np.linalg.norm(np.subtract(t, xy)) > SURVEY_RADIUS or analyzer.looked_near(t, SURVEY_SEEN):
                continue
            try:
                q = observation_pose(self.io.kin, t, q0=self.io.q)
            except UnreachableError:
                continue
            yield from self.settled_at(q)
            analyzer.remember_surroundings()
            moved = True
        if moved:       # back where the last view was, so what comes next sees what it would have
            yield from self.settled_at(start)


class Reach(_Leaf):
    NAME = "reach"
    ARGS = (_obj(help="the object to go to"),)
    POST = ()
    HELP = "move the open gripper to a pre-grasp pose at o (DATRN 'approach', re-localising o on the way)"

    def run(self):
        io, (o,) = self.io, self.values
        loc = self.need_located(o)
        k = self._grasp(o, loc)
        io.open_gripper()
        state = {"loc": loc}

        def pre(loc):
            # the chosen grasp (the same side of the object) on a newer estimate
            return G.pregrasp(G.grasp_candidates(o, self.estimated_pose(o, loc), io.tool_pose()[:3, :3])[k])

        def above(T_pre, loc):
            # a side grasp's pre-grasp stands beside the object, lower than its top: come down to
            # it vertically from above, or the open fingers sweep into the object on the way
            if T_pre[2, 2] < -0.5:
                return T_pre
            T = T_pre.copy()
            top = self.estimated_pose(o, loc)[2, 3] + CATALOGUE[o].height
            T[2, 3] = max(T[2, 3], top + SIDE_APPROACH_ABOVE)
            return T

        def retarget():
            # small corrections only: close up, a long object shows only part of itself, whose
            # middle can lie centimetres from its centre
            new = io.analyzer.relocalise(o, state["loc"], gate=RELOCALISE_GATE)
            # a partly seen object (under the gripper, at the border) is not centred on its
            # visible part: keep the whole view's estimate rather than follow it
            if new is state["loc"] or new.partial:
                return None
            # the position follows the camera; the yaw stays the one locate made out from above
            # (an oblique view shortens the footprint and may swap its ends)
            new = dataclasses.replace(new, yaw=state["loc"].yaw)
            if side:
                # from beside and above, the horizontal camera sees the object's upper part only:
                # its height stays the whole view's
                new = dataclasses.replace(new, position=np.array([*new.position[:2], state["loc"].position[2]]))
            state["loc"] = new
            self.remember(new)
            return above(pre(new), new)[:3, 3]

        T_via = pre(loc)
        side = T_via[2, 2] > -0.5
        if side and self.reachable([above(T_via, loc)]):
            T_via = above(T_via, loc)
        yield from self.datrn_to("approach", T_via, retarget=retarget)
        T_pre = pre(state["loc"])
        T_pre[:3, :3] = T_via[:3, :3]
        if np.linalg.norm(T_pre[:3, 3] - io.tool_pose()[:3, 3]) > 0.005:
            yield from self.line_to(T_pre, speed=0.08)
        self.bb.set(f"/objects/{o}", state["loc"], overwrite=True)

    def setup(self, **kwargs) -> None:
        super().setup(**kwargs)
        # whatever else was located is in the way of a side approach
        for n in CATALOGUE:
            key = f"/objects/{n}"
            if n not in self.values and not self.bb.is_registered(key):
                self.bb.register_key(key=key, access=Access.READ)

    def _grasp(self, o: str, loc) -> int:
        """The index of the first grasp candidate whose pre-grasp and grasp poses are reachable,
        preferring one whose way in keeps the open hand clear of the other located objects."""
        T_obj = self.estimated_pose(o, loc)
        cands = G.grasp_candidates(o, T_obj, self.io.tool_pose()[:3, :3])
        ok = [k for k, Tg in enumerate(cands) if self.reachable([G.pregrasp(Tg), Tg])]
        if not ok:
            dist = float(np.linalg.norm(loc.position[:2]))
            raise LeafFailed(f"the {o} is out of reach at {dist:.2f} m")
        others = [(x.position[:2], FOOTPRINT[n]) for n in CATALOGUE if n != o
                  for x in [self.located(n)] if x is not None and getattr(x, "found", True)]
        # a top grasp's fingers come down beside the object: what the camera sees there (a
        # neighbour need not have been located) must leave them room
        seen = self.io.analyzer.obstacle_points()
        own = FOOTPRINT[o] + OWN_MARGIN

        def clear(k):
            return self._clear(cands[k], others) and G.fingers_clear(cands[k], seen, loc.position, own)
        return next((k for k in ok if clear(k)), ok[0])

    @staticmethod
    def _clear(Tg: np.ndarray, others) -> bool:
        """A side grasp's way in (down to the pre-grasp, then in to the grasp) passes no other
        object closer than the open hand's half-width; a top grasp comes from above."""
        if Tg[2, 2] < -0.5:
            return True
        a, b = G.pregrasp(Tg)[:2, 3], Tg[:2, 3]
        for c, r in others:
            f = np.clip(np.dot(c - a, b - a) / max(np.dot(b - a, b - a), 1e-9), 0.0, 1.0)
            if np.linalg.norm(c - (a + f * (b - a))) < r + HAND_HALF_WIDTH:
                return False
        return True


class Grasp(_Leaf):
    NAME = "grasp"
    ARGS = (_obj(help="the object to close the gripper on"),)
    POST = ("held(o)",)
    HELP = "descend from the pre-grasp pose and close the gripper on o"

    def run(self):
        io, (o,) = self.io, self.values
        loc = self.need_located(o)
        T_obj = self.estimated_pose(o, loc)
        R_now = io.tool_pose()[:3, :3]
        # the reachable grasp nearest the way reach came in (the side it chose)
        Tg = [T for T in G.grasp_candidates(o, T_obj, R_now) if self.reachable([T])]
        Tg = max(Tg, key=lambda T: np.trace(R_now.T @ T[:3, :3]), default=None)
        if Tg is None:
            raise LeafFailed(f"the {o} is out of reach at {np.linalg.norm(loc.position[:2]):.2f} m")
        yield from self.line_to(Tg, speed=0.08)
        io.close_gripper(force=CATALOGUE[o].grasp.force, firm=CATALOGUE[o].grasp.firm)
        yield from self.wait_gripper()
        if not io.something_between_pads():
            io.open_gripper()
            raise LeafFailed("the gripper closed on nothing")
        self.held = Held(o, np.linalg.inv(io.tool_pose()) @ T_obj)


class Lift(_Leaf):
    NAME = "lift"
    ARGS = (_obj(help="the held object"),)
    PRE = ("held(o)",)
    POST = ("held(o)",)
    HELP = f"raise the held o {100 * LIFT:.0f} cm clear of its support"

    def run(self):
        o, = self.values
        self.need_held(o)
        up = self.io.tool_pose()
        up[2, 3] += LIFT
        yield from self.line_to(up, speed=0.12)
        if not self.io.something_between_pads():
            raise LeafFailed(f"the {o} slipped out of the gripper")


class Move(_Leaf):
    NAME = "move"
    ARGS = (_obj(), Arg("d", "location", "an object to put it on or in, table (where it was picked from) or person"))
    PRE = ("held(o)",)
    POST = ("held(o)",)
    HELP = "carry the held o to above d (DATRN 'transport')"

    def run(self):
        o, d = self.values
        # to a person: the object's centre of mass into their hand; elsewhere: clear above d's top
        yield from self.carry(o, d, lambda z: z - CATALOGUE[o].com[2] if d == "person"
                              else max(z, self.top(d)) + CARRY_CLEARANCE, "transport")
        if not self.io.something_between_pads():
            raise LeafFailed(f"the {o} slipped out of the gripper on the way")

    def carry(self, o: str, d: str, bottom_at, demo: str, speed: float = 0.12):
        """Fly the DATRN of ``demo`` until the held ``o`` stands, as held, over ``d`` with its bottom
        at ``bottom_at(z)``, ``z`` the height of ``d``'s surface (the person's hand for ``person``)."""
        held = self.need_held(o)
        xy, z = self.destination(o, d)
        goal = self.held_object_pose(held)
        goal[:3, 3] = [xy[0], xy[1], bottom_at(z)]
        T_tool = G.tool_for(goal, held.T_tool_obj)
        if not self.reachable([T_tool]):
            raise LeafFailed(f"the {d} is out of reach at {np.linalg.norm(xy):.2f} m with the {o} held this way")
        yield from self.datrn_to(demo, T_tool, speed=speed)

    def top(self, d: str) -> float:
        """Height of ``d``'s top above the table (0 for the table)."""
        if d in ("table", "person"):
            return 0.0
        return float(G.object_pose(self.need_located(d).position, 0.0, d)[2, 3] + CATALOGUE[d].height)

    def destination(self, o: str, d: str) -> tuple[np.ndarray, float]:
        if d == "person":
            p = self.io.hand_over_point
            return p[:2].copy(), float(p[2])
        if d == "table":             # back where it was picked from (its estimate before the grasp)
            loc = self.need_located(o)
            return loc.position[:2].copy(), 0.0
        loc = self.need_located(d)
        return G.support_height(d, G.object_pose(loc.position, 0.0, d))


class Place(Move):
    NAME = "place"
    ARGS = (_obj(), Arg("l", "location", "an object to put it on or in, or table"))
    PRE = ("held(o)",)
    POST = ("held(o)",)
    HELP = "lower the held o onto l until it rests there (DATRN 'place'); release lets go"

    def run(self):
        o, l = self.values
        held = self.need_held(o)
        xy, _ = self.destination(o, l)
        if np.linalg.norm(self.held_object_pose(held)[:2, 3] - xy) > PLACE_OVER:
            # not above l yet (no move step came first, as after pouring): carry it over, clear of
            # what stands between, before coming down; the descent alone would cut the corner
            yield from self.carry(o, l, lambda z: max(z, self.top(l)) + CARRY_CLEARANCE, "transport")
        # the table's height is known; an object's support only estimated: more room above it
        clearance = TABLE_PLACE_CLEARANCE if l == "table" else PLACE_CLEARANCE
        yield from self.carry(o, l, lambda z: z + clearance, "place", speed=0.08)


class Give(_Leaf):
    NAME = "give"
    ARGS = (_obj(help="the held object"), Arg("p", "person", "the person (always person)"))
    PRE = ("held(o)",)
    HELP = f"hold o out still at the hand-over pose for {HAND_OVER_S:.1f} s, for the person to take it on release"

    def run(self):
        io, (o, p) = self.io, self.values
        if p != "person":
            raise LeafFailed(f"things are given to the person, not to '{p}'")
        self.need_held(o)
        T_obj = self.held_object_pose(self.held)
        if np.linalg.norm(T_obj[:3, 3] + T_obj[:3, :3] @ CATALOGUE[o].com - io.hand_over_point) > 0.05:
            raise LeafFailed(f"the {o} is not at the hand-over pose (a move({o}, person) step comes first)")
        # present it still, the gripper closed, for the person to see and take: a position hold
        # of the joints (a zero-velocity command lets the arm sag a few mm/s under the load)
        q_hold = io.q.copy()
        t_end = io.t + HAND_OVER_S
        while io.t < t_end:
            io.command_positions(q_hold)
            yield
        if not io.something_between_pads():
            raise LeafFailed(f"the {o} fell out of the gripper at the hand-over pose")


class Wipe(_Leaf):
    NAME = "wipe"
    ARGS = (Arg("s", "table", "the surface (always table)"),)
    POST = ("wiped(s)",)
    HELP = ("find the dirt on the table with the wrist camera (perception.dirt) and wipe what was "
            "found with the held tool, pressed on the table: the periodic DATRN 'wipe' pattern")

    TIMEOUT = 120.0
    PERIOD = 9.0               # s a cycle of the pattern takes (the demonstration's 4.5 s, at half speed)
    # the sponge's bottom this far below the table top: the PD loop's error presses it on the
    # table (a mark comes off only under a sponge that presses); more twists it in the grasp
    PRESS = 0.002
    PROBE = 0.02               # m below the believed table contact the guarded descent aims for
    MARGIN = 0.012             # m the wiped area reaches past the outermost dirt seen
    PASSES = 2                 # wipe, look again, wipe what is left once more
    # where it looks for dirt no view has shown yet: the scan's poses lean far back toward the
    # base, where the held sponge hangs into the shoulder; these look down more steeply
    VIEWS = ((0.45, 0.0), (0.42, 0.26), (0.42, -0.26), (0.30, 0.12), (0.30, -0.12))
    VIEW = {"distance": 0.55, "tilt": 0.3}
    HELD_SPEED = 0.4           # of the joints' speed limits while the sponge hangs in the pads

    def run(self):
        io, (s,) = self.io, self.values
        if s != "table":
            raise LeafFailed(f"only the table can be wiped, not the {s}")
        held = self.need_tool("sponge")
        self.gentle = Limits.gen3(velocity_scale=self.HELD_SPEED, kin=io.kin)
        R0 = self.held_object_pose(held)[:3, :3]         # flat, as just grasped from the table
        self._yaw = math.atan2(R0[1, 0], R0[0, 0])
        analyzer = io.analyzer
        # well clear of the table first: a joint move to a view from just above it dragged the
        # sponge over the table and pushed it 2 cm up between the pads
        up = io.tool_pose()
        up[2, 3] += LIFT
        yield from self.line_to(up, speed=0.1)
        if not len(analyzer.dirt_seen()):
            # no view so far showed dirt: look over the table until one does
            for xy in self.VIEWS:
                yield from self.look_from_above(xy, self.gentle, **self.VIEW)
                analyzer.remember_dirt()
                if len(analyzer.dirt_seen()):
                    break
        if not len(analyzer.dirt_seen()):
            raise LeafFailed("no dirt seen on the table")
        for k in range(self.PASSES):
            # from above the spill, where it shows whole, not at the edge of a view
            yield from self.look_from_above(self.spill(analyzer.dirt_seen()).mean(axis=0), self.gentle, **self.VIEW)
            analyzer.remember_dirt()
            spill = self.spill(analyzer.dirt_seen())
            if not len(spill):
                if k == 0:
                    raise LeafFailed("the dirt seen earlier is not there from above")
                break
            lo, hi = spill.min(axis=0) - self.MARGIN, spill.max(axis=0) + self.MARGIN
            self.feedback_message = f"wiping {100 * (hi - lo)[0]:.0f} x {100 * (hi - lo)[1]:.0f} cm"
            yield from self.wipe_area(held, (lo + hi) / 2, hi - lo)
            if not io.something_between_pads():
                raise LeafFailed(f"the {held.name} slipped out of the gripper while wiping")

    @staticmethod
    def spill(points: np.ndarray, radius: float = 0.12) -> np.ndarray:
        """The dirt cells around the densest one (within ``radius``): one spill, not a stray cell across the table."""
        if len(points) < 2:
            return points
        d = np.linalg.norm(points[:, None] - points[None], axis=-1)
        core = points[int(np.argmax((d < 0.03).sum(axis=1)))]
        return points[np.linalg.norm(points - core, axis=1) <= radius]

    def wipe_area(self, held, c: np.ndarray, size: np.ndarray):
        io = self.io
        # the tool's centre sweeps the area's length and crosses its width edge to edge
        _, y = io.demo_model("wipe").rollout(centre=[c[0], c[1], 0.0], extent=[max(size[0] / 2 - 0.01, 0.01),
                                                                          size[1] / 2 + 0.005, 0.0],
                                             n_cycles=1.0, period=self.PERIOD, dt=io.dt)
        # flat on the table at the yaw it had when grasped (the views tilt the hand, not the wipe)
        R_obj = G.rotz(self._yaw)

        def tool_at(x, y_, z):
            return G.tool_for(G.homogeneous(R_obj, [x, y_, z]), held.T_tool_obj)
        # from the view: a joint move to high above the start (a straight line from there runs into
        # the joint limits; a joint move ending low swept the sponge over the table and pushed it
        # up between the pads), then straight down
        T = tool_at(y[0, 0], y[0, 1], 0.15)
        try:
            q = io.kin.ik(T[:3, 3], T[:3, :3], q0=io.q, tol=5e-4, rot_tol=5e-3, restarts=8)
        except UnreachableError:
            raise LeafFailed(f"the dirt at ({c[0]:.2f}, {c[1]:.2f}) is out of reach for wiping") from None
        yield from self.settled_at(q, self.gentle)
        yield from self.line_to(tool_at(y[0, 0], y[0, 1], 0.03), speed=0.1)
        # down until the table stops it (a guarded move): where the sponge's bottom is in the hand
        # is an estimate good to a few mm, and a sponge held 2 mm high wipes nothing
        yield from self.line_to(tool_at(y[0, 0], y[0, 1], -self.PROBE), speed=0.015, give_up_s=0.3)
        # how far the table was from where it was believed (m)
        dz = float(np.clip(io.tool_pose()[2, 3] - tool_at(y[0, 0], y[0, 1], 0.0)[2, 3], -self.PROBE, 0.02))
        path = np.array([tool_at(p[0], p[1], dz - self.PRESS)[:3, 3] for p in y])
        # pressed on the table, the path's last millimetres may not come: it ends where the table holds it
        yield from self.follow(_eased_clock(len(path), io.dt, ramp=1.5), path, io.tool_pose()[:3, :3], give_up_s=0.5)
        yield from self.line_to(tool_at(y[-1, 0], y[-1, 1], dz + 0.03), speed=0.08)


class Tilt(_Leaf):
    NAME = "tilt"
    ARGS = (_obj(help="the held vessel"), Arg("c", "container", "the container poured into"))
    PRE = ("held(o)",)
    POST = ("poured(o, c)", "held(o)")
    HELP = "tilt the held o with its mouth over c's rim until it has run out, then back upright"

    TIMEOUT = 60.0
    # the tilt profile (deg, s to reach it): quickly to where nothing runs yet, slowly past the
    # angle where the water starts to run, a hold while it runs out, then back upright
    PROFILE = ((60.0, 1.5), (85.0, 2.0), (135.0, 3.5), (135.0, 2.5), (60.0, 2.0), (0.0, 1.5))

    def run(self):
        io, (o, c) = self.io, self.values
        held = self.need_held(o)
        vessel = CATALOGUE[o]
        if "mouth" not in vessel.extra:
            raise LeafFailed(f"the {o} has no mouth to pour from")
        T_c = G.object_pose(self.need_located(c).position, 0.0, c)
        G_c = T_c[:3, 3]
        rim = G_c + np.array([0, 0, CATALOGUE[c].height])
        mouth = np.array(vessel.extra["mouth"])
        radial = np.array([G_c[0], G_c[1], 0.0]) / np.linalg.norm(G_c[:2])
        tangent = np.cross([0, 0, 1.0], radial)
        if abs(io.tool_pose()[2, 2]) > 0.5:
            raise LeafFailed(f"pouring needs the {o} held from the side")

        def vessel_at(h, sign, theta_deg, up=0.0):
            # the tool turned to head along the horizontal h, the vessel upright as held, then
            # tipped about h: the vessel's weight turns onto the lower pad, not along the pads.
            # Its mouth just above the rim, set back against the way the water leaves it; while
            # it still points up its body hangs below the mouth, so the mouth rides higher
            R_to = held.T_tool_obj[:3, :3]
            R_b = G.axis_angle(h, -sign * math.radians(theta_deg)) @ G.heading_on(R_to, h) @ R_to
            out = R_b[:2, 2] / max(np.linalg.norm(R_b[:2, 2]), 1e-9)
            e = math.radians(max(0.0, 90.0 - theta_deg))
            dz = POUR_ABOVE_RIM + up + 0.075 * math.tan(min(e, math.radians(80))) + 0.032 * (1 / math.cos(e) - 1)
            M = rim + np.array([-0.016 * out[0], -0.016 * out[1], dz])
            return G.homogeneous(R_b, M - R_b @ mouth)

        def tool_at(h, sign, theta, up=0.0):
            return G.tool_for(vessel_at(h, sign, theta, up), held.T_tool_obj)
        # across the robot's line of sight first, then along it, then the diagonals between
        diagonals = [(radial + tangent) / 1.414, (radial - tangent) / 1.414]
        headings = [tangent, -tangent, radial] + diagonals + [-d for d in diagonals]
        options = [(h, sg, 0.0) for h in headings for sg in (1.0, -1.0)]
        start = io.tool_pose()

        def whole_path(h, sg, up):
            # the line from here to the first tilt, then the tilt to its deepest and back
            first = tool_at(h, sg, self.PROFILE[0][0], up)
            turn = _turning(start[:3, :3], first[:3, :3], 1.0)
            line = [G.homogeneous(turn(f) if callable(turn) else turn,
                                  start[:3, 3] + f * (first[:3, 3] - start[:3, 3])) for f in np.linspace(0.1, 1, 6)]
            return line + [tool_at(h, sg, th, up) for th in np.arange(65.0, 136.0, 5.0)]
        # a pose at each angle is not enough: the arm must get from one to the next on its way,
        # and its forearm and wrist, swung low over the table, clear of what stood around (the
        # held object has left its place, and its place is empty now)
        seen = io.analyzer.seen_points()
        was = self.located(o)
        if was is not None and len(seen):
            seen = seen[np.linalg.norm(seen[:, :2] - was.position[:2], axis=1) > FOOTPRINT[o] + OWN_MARGIN]
        # where every way at the rim's height meets something, the same a little higher
        higher = [(h, sg, POUR_HIGHER) for h, sg, _ in options]
        plan = next((x for x in options + higher if self.reachable(whole_path(*x), continuous=True, avoid=seen)), None)
        if plan is None:
            plan = next((x for x in options if self.reachable(whole_path(*x), continuous=True)), None)
        if plan is None:
            plan = next((x for x in options
                         if self.reachable([tool_at(x[0], x[1], th) for th in (60.0, 85.0, 110.0, 135.0)])), None)
        if plan is None:
            raise LeafFailed(f"no pouring pose over the {c} is reachable with the {o} held this way")
        h, sg, up = plan
        # slowly: a quick turn sloshes the water, which walks the vessel in the pads
        yield from self.line_to(tool_at(h, sg, self.PROFILE[0][0], up), speed=0.06, turn_speed=0.3)
        # the profile, sampled every control period: tool positions and rotations
        thetas, th = [], self.PROFILE[0][0]
        for target, secs in self.PROFILE[1:]:
            n = max(1, int(round(secs / io.dt)))
            thetas += list(th + (target - th) * _minjerk(np.arange(1, n + 1) / n))
            th = target
        poses = [tool_at(h, sg, x, up) for x in thetas[:-int(round(self.PROFILE[-1][1] / io.dt))]]
        # the last leg: upright again, back to where the tilt began (above the container)
        n_last = int(round(self.PROFILE[-1][1] / io.dt))
        T_a, s_last = poses[-1], _minjerk(np.arange(1, n_last + 1) / n_last)
        turn = _turning(T_a[:3, :3], start[:3, :3], 1.0)
        for f in s_last:
            T = G.homogeneous(turn(f) if callable(turn) else turn, T_a[:3, 3] + f * (start[:3, 3] - T_a[:3, 3]))
            poses.append(T)
        t = np.arange(len(poses)) * io.dt
        path = np.array([T[:3, 3] for T in poses])
        rots = np.array([T[:3, :3] for T in poses])

        # the joints as planned, on the way back too: the same poses the PD loop would otherwise
        # reach with other joints (its wrist met an apple at 113 degrees on the way back)
        yield from self.follow(t, path, lambda tr: rots[min(int(tr / io.dt), len(rots) - 1)],
                               posture=self.posture_along(poses))
        if not io.something_between_pads():
            raise LeafFailed(f"the {o} slipped out of the gripper while pouring")


class Stir(_Leaf):
    NAME = "stir"
    ARGS = (Arg("c", "container", "the container whose contents are stirred"),)
    POST = ("stirred(c)",)
    HELP = "stir c with the held tool: tilted into it, the periodic DATRN 'stir' circle, 2.3 turns"

    TIMEOUT = 60.0
    TILT = math.radians(50.0)  # the tool leans this far from vertical, its tip towards the robot
    TURNS = 2.3
    PERIOD = 1.9               # s a turn (the demonstration's 1.6 s, a little slower)

    def run(self):
        io, (c,) = self.io, self.values
        held = self.need_tool("spoon")
        tool = CATALOGUE[held.name]
        if tool.tip is None:
            raise LeafFailed(f"the {held.name} has no end to stir with")
        inner = CATALOGUE[c].inner
        if inner is None:
            raise LeafFailed(f"the {c} is not a container")
        T_c = G.object_pose(self.need_located(c).position, 0.0, c)
        centre = T_c[:3, 3]
        r = min(0.03, 0.45 * inner.half[0])
        z_tip = centre[2] + inner.z0 + 0.022
        psi = math.atan2(centre[1], centre[0]) + math.pi   # the wrist stays between the base and the tip
        R_obj = G.rotz(psi) @ G.axis_angle(np.array([0, 1.0, 0]), self.TILT)
        tip_local = np.array(tool.tip)

        def tool_at(tip):
            return G.tool_for(G.homogeneous(R_obj, tip - R_obj @ tip_local), held.T_tool_obj)
        _, circle = io.demo_model("stir").rollout(centre=[centre[0], centre[1], z_tip], extent=r,
                                                  n_cycles=self.TURNS, period=self.PERIOD, dt=io.dt)
        start = circle[0]
        if not self.reachable([tool_at(start + [0, 0, 0.10]), tool_at(start)]):
            raise LeafFailed(f"the {c} is out of reach at {np.linalg.norm(centre[:2]):.2f} m for stirring")
        yield from self.line_to(tool_at(start + [0, 0, 0.10]), speed=0.12)
        yield from self.line_to(tool_at(start), speed=0.05)
        path = np.array([tool_at(p)[:3, 3] for p in circle])
        yield from self.follow(_eased_clock(len(path), io.dt, 0.8), path, tool_at(start)[:3, :3])


class Release(_Leaf):
    NAME = "release"
    ARGS = (_obj(help="the held object"),)
    HELP = "open the gripper, let go of o and back off along the approach"

    def run(self):
        io, (o,) = self.io, self.values
        if self.held is None or self.held.name != o:
            raise LeafFailed(f"the {o} is not in the gripper")
        approach = io.tool_pose()[:3, 2].copy()
        if abs(approach[2]) < 0.5:
            # a side grasp, pitched or not, backs out level: rising, a pad that still touches
            # rubs the object upwards and tips it
            approach[2] = 0.0
            approach /= np.linalg.norm(approach)
        io.open_gripper()
        yield from self.wait_gripper()
        self.held = None
        yield from self.unstick()
        # out the way the fingers came in (straight up from a top grasp): the first 3 cm slowly, so
        # a pad that still brushes the object (a round one rolls along it) does not fling it
        back = io.tool_pose()
        back[:3, 3] -= approach * 0.03
        yield from self.line_to(back.copy(), speed=0.02, give_up_s=1.0)
        back[:3, 3] -= approach * 0.07
        yield from self.line_to(back, speed=0.12, give_up_s=1.0)
        if io.something_between_pads():
            raise LeafFailed(f"the {o} is still between the pads")


    PAD_TOUCH = 0.5     # N: a pad that still feels this much after opening would drag the object along
    UNSTICK_DOWN_ABOVE = 0.06   # m: the tool frame's height above the table below which it never moves down

    def unstick(self):
        """A pad still pressing on the object after opening (a light object, an empty bottle,
        caught on one finger's edge) drags it along when backing off: slide away from that
        pad and a little down, up to 2 cm and 1.2 cm, until neither pad feels it."""
        io = self.io
        left, right = io.pad_forces()
        if max(left, right) < self.PAD_TOUCH:
            return
        T = io.tool_pose()
        away = -T[:3, 0] if left >= right else T[:3, 0]      # the left pad sits on the tool's +x
        # down only well above the table: low down the pads may be pressing on the table itself
        down = np.array([0.0, 0.0, -0.003]) if T[2, 3] > self.UNSTICK_DOWN_ABOVE else np.zeros(3)
        for k in range(4):
            # sideways first; down only if that did not free it (the pads may touch a container's rim)
            T[:3, 3] += away * 0.005 + (down if k >= 2 else 0.0)
            yield from self.line_to(T.copy(), speed=0.03, give_up_s=0.5)
            if max(io.pad_forces()) < self.PAD_TOUCH:
                return


class Retract(_Leaf):
    NAME = "retract"
    HELP = "rise clear of the table, then a jerk-limited joint move to the retract pose"

    def run(self):
        from instruct2act.worlds.robot import RETRACT

        io = self.io
        cur = io.tool_pose()
        if cur[2, 3] < G.SAFE_Z - 0.01:
            cur[2, 3] = G.SAFE_Z
            if self.reachable([cur]):
                yield from self.line_to(cur, speed=0.15)
        q = np.array(RETRACT, float)
        cont = io.kin.continuous
        q[cont] = io.q[cont] + (q[cont] - io.q[cont] + np.pi) % (2 * np.pi) - np.pi
        yield from self.track(JointMove(q, limits=io.limits, dt=io.dt))
