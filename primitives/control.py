"""Motion control on the Gen3: the paper's PD loop, damped least squares, and ruckig limits.

Everything here is a tracker a behaviour-tree leaf can call once per tick without
blocking: ``cmd = tracker.step(q, dq, t)`` returns the joint velocities to command
this tick and ``tracker.done`` says when the motion is complete (the arm then holds).
Nothing here steps the simulation or talks to PyBullet; kinematics come from
``worlds.kinematics.Kinematics`` (pinocchio on the robot's URDF).

- :class:`CartesianTracker`: the PD loop of the paper,
  ``v = Kp (p_ref - p_ee) + Kd d/dt (p_ref - p_ee)`` (plus the reference's own velocity
  fed forward, so a moving reference is followed without lag), with an orientation
  term ``w = Kr log(R_ref R_ee^T)``; the twist is capped at the Cartesian speed limits,
  mapped to joint velocities by damped least squares on the tool Jacobian, and passed
  through the :class:`JointLimiter`. When the reference has finished and the error is
  below ``eps`` it holds (commands zero) and reports ``done``; pushed more than
  ``3 eps`` away while holding, it corrects again. ``set_target`` moves
  the goal during the motion: the latest perceived object position.
- :class:`DatrnReference`: a DATRN run in closed loop, one Euler step per control tick,
  whose goal can move; :class:`TrajectoryReference`: a precomputed path (e.g. a rollout).
- :class:`JointMove`: a jerk-limited joint-space move (home, retract, observation
  poses) planned by ruckig, tracked with a joint-space P term.
- :class:`JointLimiter`: ruckig's velocity interface as the last stage of every
  command, so joint velocity, acceleration and jerk never exceed :class:`Limits`;
  revolute joints also brake before their position limits.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

__all__ = ["Limits", "PDGains", "JointLimiter", "CartesianTracker", "DatrnReference",
           "TrajectoryReference", "JointMove", "dls", "rotation_error"]

# Gen3 figures (../shared/spec/gen3.yaml speed_limits): URDF joint speeds (80 and 70 deg/s),
# MoveIt hard joint accelerations, Kinova's Cartesian maxima. Kinova publishes no joint jerk;
# ten times the acceleration reaches a new acceleration in 0.1 s.
GEN3_JOINT_VELOCITY = np.array([1.3963] * 4 + [1.2218] * 3)
GEN3_JOINT_ACCELERATION = np.array([4.94] * 4 + [9.5] * 3)
GEN3_JOINT_JERK = 10.0 * GEN3_JOINT_ACCELERATION
GEN3_LINEAR_SPEED = 0.5
GEN3_ANGULAR_SPEED = 1.74


@dataclass(frozen=True)
class Limits:
    """Kinematic limits every command respects (rad, rad/s, m/s ...)."""

    joint_velocity: np.ndarray = field(default_factory=lambda: GEN3_JOINT_VELOCITY.copy())
    joint_acceleration: np.ndarray = field(default_factory=lambda: GEN3_JOINT_ACCELERATION.copy())
    joint_jerk: np.ndarray = field(default_factory=lambda: GEN3_JOINT_JERK.copy())
    linear_speed: float = 0.25           # normal work (hard limit 0.5 m/s)
    angular_speed: float = 1.0           # normal work (hard limit 1.74 rad/s)
    lower: np.ndarray | None = None      # joint position limits (-inf/inf for continuous joints)
    upper: np.ndarray | None = None

    @classmethod
    def gen3(cls, velocity_scale: float = 1.0, linear_speed: float = 0.25, angular_speed: float = 1.0,
             kin=None) -> "Limits":
        """The Gen3's limits, joint speeds scaled by ``velocity_scale`` (<= 1), Cartesian speeds capped."""
        if not 0 < velocity_scale <= 1:
            raise ValueError(f"velocity_scale must be in (0, 1], got {velocity_scale}")
        if not 0 < linear_speed <= GEN3_LINEAR_SPEED or not 0 < angular_speed <= GEN3_ANGULAR_SPEED:
            raise ValueError(f"Cartesian speeds must be in (0, {GEN3_LINEAR_SPEED}] m/s and "
                             f"(0, {GEN3_ANGULAR_SPEED}] rad/s, got {linear_speed}, {angular_speed}")
        vel = GEN3_JOINT_VELOCITY if kin is None else np.minimum(GEN3_JOINT_VELOCITY, kin.velocity_limit)
        return cls(joint_velocity=vel * velocity_scale, linear_speed=linear_speed, angular_speed=angular_speed,
                   lower=None if kin is None else kin.lower.copy(), upper=None if kin is None else kin.upper.copy())


@dataclass(frozen=True)
class PDGains:
    kp: float = 4.0           # 1/s, position error -> linear velocity
    kd: float = 0.1           # d/dt of the error -> linear velocity
    kr: float = 3.0           # 1/s, rotation error -> angular velocity
    feedforward: bool = True  # add the reference's own velocity
    d_filter: float = 0.02    # s, time constant of the error-derivative low-pass


def dls(jacobian: np.ndarray, twist: np.ndarray, damping: float = 0.02) -> np.ndarray:
    """Damped least squares: ``dq = J^T (J J^T + damping^2 I)^-1 twist``."""
    j = np.asarray(jacobian, float)
    return j.T @ np.linalg.solve(j @ j.T + damping**2 * np.eye(j.shape[0]), np.asarray(twist, float))


def rotation_error(r_ref: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Axis-angle vector (base frame) of the rotation taking ``r`` to ``r_ref``."""
    m = r_ref @ r.T
    cos = np.clip((np.trace(m) - 1.0) / 2.0, -1.0, 1.0)
    angle = np.arccos(cos)
    axis = np.array([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]])
    s = np.linalg.norm(axis)
    if s < 1e-9:
        if angle < 1e-6:
            return 0.5 * axis
        # a half turn: the axis is the eigenvector of m with eigenvalue 1
        w, v = np.linalg.eigh(0.5 * (m + m.T))
        return np.pi * v[:, np.argmax(w)]
    return axis / s * angle


class JointLimiter:
    """ruckig's velocity interface: the jerk-limited path from the last command to the requested one.

    Call :meth:`limit` once per tick with the wanted joint velocities; it returns what may
    be commanded this tick. The limiter follows its own previous output (not the noisy
    measurement), as ruckig's online use intends; :meth:`reset` re-seeds it.
    """

    def __init__(self, limits: Limits, dt: float):
        from ruckig import ControlInterface, InputParameter, OutputParameter, Ruckig

        self.limits, self.dt = limits, float(dt)
        self._otg = Ruckig(7, self.dt)
        self._inp = InputParameter(7)
        self._out = OutputParameter(7)
        self._inp.control_interface = ControlInterface.Velocity
        self._inp.max_velocity = limits.joint_velocity.tolist()
        self._inp.max_acceleration = limits.joint_acceleration.tolist()
        self._inp.max_jerk = limits.joint_jerk.tolist()
        self.reset(np.zeros(7), np.zeros(7))

    def reset(self, q: np.ndarray, dq: np.ndarray | None = None) -> None:
        dq = np.zeros(7) if dq is None else np.clip(dq, -self.limits.joint_velocity, self.limits.joint_velocity)
        self._inp.current_position = np.asarray(q, float).tolist()
        self._inp.current_velocity = np.asarray(dq, float).tolist()
        self._inp.current_acceleration = [0.0] * 7

    def _position_bound(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """Brake before revolute joints' limits: |dq| <= sqrt(2 a d) towards a limit d away."""
        lim = self.limits
        if lim.lower is None or lim.upper is None:
            return dq
        margin = 0.02
        a = lim.joint_acceleration
        up = np.sqrt(2 * a * np.clip(lim.upper - margin - q, 0.0, None))
        lo = np.sqrt(2 * a * np.clip(q - lim.lower - margin, 0.0, None))
        return np.clip(dq, -np.where(np.isfinite(lo), lo, np.inf), np.where(np.isfinite(up), up, np.inf))

    def limit(self, q: np.ndarray, dq_wanted: np.ndarray) -> np.ndarray:
        from ruckig import Result

        vmax = self.limits.joint_velocity
        dq = np.asarray(dq_wanted, float)
        over = np.max(np.abs(dq) / vmax)
        if over > 1.0:                       # scale, not clip: keep the direction of motion
            dq = dq / over
        dq = self._position_bound(np.asarray(q, float), dq)
        self._inp.current_position = np.asarray(q, float).tolist()
        self._inp.target_velocity = dq.tolist()
        self._inp.target_acceleration = [0.0] * 7
        res = self._otg.update(self._inp, self._out)
        if res not in (Result.Working, Result.Finished):
            raise RuntimeError(f"ruckig failed to limit the joint command ({res})")
        self._out.pass_to_input(self._inp)
        return np.clip(np.array(self._out.new_velocity), -vmax, vmax)


class Reference(Protocol):
    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray]: ...   # position, velocity at time t (from 0)
    def finished(self, t: float) -> bool: ...
    def set_goal(self, goal: np.ndarray) -> None: ...


class TrajectoryReference:
    """A precomputed path ``(t, y)`` sampled by linear interpolation; holds its last point."""

    def __init__(self, t: np.ndarray, y: np.ndarray):
        self.t = np.asarray(t, float) - float(t[0])
        self.y = np.asarray(y, float)
        self.v = np.gradient(self.y, self.t, axis=0)

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        if t >= self.t[-1]:
            return self.y[-1].copy(), np.zeros(self.y.shape[1])
        p = np.array([np.interp(t, self.t, self.y[:, j]) for j in range(self.y.shape[1])])
        v = np.array([np.interp(t, self.t, self.v[:, j]) for j in range(self.y.shape[1])])
        return p, v

    def finished(self, t: float) -> bool:
        return t >= self.t[-1]

    def set_goal(self, goal: np.ndarray) -> None:
        raise NotImplementedError("a precomputed trajectory cannot move its goal; use DatrnReference")


class DatrnReference:
    """A fitted DATRN run in closed loop from ``start`` to a goal that may move (``set_goal``)."""

    def __init__(self, model, start: np.ndarray, goal: np.ndarray, duration: float | None = None,
                 dt: float = 1.0 / 240.0):
        self.model, self.dt = model, float(dt)
        self.duration = float(model.duration_ if duration is None else duration)
        self.goal = np.asarray(goal, float).copy()
        model.reset(start, self.goal)
        self._t = 0.0
        self._y = np.asarray(start, float).copy()
        self._v = np.zeros_like(self._y)

    def set_goal(self, goal: np.ndarray) -> None:
        self.goal = np.asarray(goal, float).copy()

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        while self._t + 0.5 * self.dt <= t:
            y = self.model.step(self._y, self._t, self.dt, goal=self.goal, duration=self.duration)
            self._v = (y - self._y) / self.dt
            self._y, self._t = y, self._t + self.dt
        return self._y.copy(), self._v.copy()

    def finished(self, t: float) -> bool:
        return t >= self.duration


class CartesianTracker:
    """The paper's PD loop on the tool frame, orientation included; one :meth:`step` per tick.

    ``rotation`` is the tool orientation to hold (3x3; default: the one at the first step)
    or a function of the reference time returning it (a tilt while pouring).
    ``eps`` / ``eps_rot`` are the hold thresholds (m, rad). ``posture``: a function of the
    reference time returning joints (7,) to keep near, in the null space of the tool's motion;
    with it, a turning ``rotation``'s own angular velocity is fed forward as the path's is.
    """

    def __init__(self, kin, reference: Reference, rotation: np.ndarray | None = None,
                 gains: PDGains = PDGains(), limits: Limits | None = None, dt: float = 1.0 / 240.0,
                 eps: float = 0.002, eps_rot: float = 0.01, frame: str = "tool", damping: float = 0.02,
                 posture=None, posture_gain: float = 10.0):
        self.kin, self.reference, self.gains = kin, reference, gains
        # posture: a function of the reference time giving the joints a plan checked for this
        # path; the arm is redundant, and without it the joints drift along the null space
        self.posture, self.posture_gain = posture, posture_gain
        self.limits = Limits.gen3(kin=kin) if limits is None else limits
        self.dt, self.eps, self.eps_rot, self.frame, self.damping = dt, eps, eps_rot, frame, damping
        self.rotation = rotation if rotation is None or callable(rotation) else np.asarray(rotation, float)
        self.limiter = JointLimiter(self.limits, dt)
        self.done = False
        self.error = np.inf
        self._t0: float | None = None
        self._e_prev: np.ndarray | None = None
        self._de = np.zeros(3)

    def set_target(self, goal: np.ndarray) -> None:
        """The latest perceived target: the remaining motion bends towards it."""
        self.reference.set_goal(goal)
        self.done = False

    def step(self, q: np.ndarray, dq: np.ndarray, t: float) -> np.ndarray:
        """Joint velocities to command now, from the measured ``q``, ``dq`` at time ``t`` (s)."""
        q = np.asarray(q, float)
        if self._t0 is None:
            self._t0 = t
            self.limiter.reset(q, dq)
        tr = t - self._t0
        pose = self.kin.fk(q, self.frame)
        if self.rotation is None:
            self.rotation = pose[:3, :3].copy()
        p_ref, v_ref = self.reference.sample(tr)
        e = p_ref - pose[:3, 3]
        r_ref = self.rotation(tr) if callable(self.rotation) else self.rotation
        er = rotation_error(r_ref, pose[:3, :3])
        self.error = float(np.linalg.norm(e))
        if self._e_prev is not None:            # filtered d/dt of the error
            a = self.dt / (self.gains.d_filter + self.dt)
            self._de = (1 - a) * self._de + a * (e - self._e_prev) / self.dt
        self._e_prev = e
        if self.reference.finished(tr) and self.error < self.eps and np.linalg.norm(er) < self.eps_rot:
            self.done = True
        elif self.done and self.error > 3.0 * self.eps:     # pushed off while holding: correct again
            self.done = False
            self.limiter.reset(q, dq)
        if self.done:
            self.limiter.reset(q)
            return np.zeros(7)
        g = self.gains
        v = g.kp * e + g.kd * self._de + (v_ref if g.feedforward else 0.0)
        w = g.kr * er
        if self.posture is not None and callable(self.rotation) and g.feedforward:
            # the planned path's own turning too: without it the tool lags a quick turn by
            # ~15 degrees, off the poses (and joints) the plan checked
            w = w + rotation_error(self.rotation(tr + self.dt), r_ref) / self.dt
        nv, nw = np.linalg.norm(v), np.linalg.norm(w)
        if nv > self.limits.linear_speed:
            v *= self.limits.linear_speed / nv
        if nw > self.limits.angular_speed:
            w *= self.limits.angular_speed / nw
        J = self.kin.jacobian(q, self.frame)
        dq_wanted = dls(J, np.concatenate([v, w]), self.damping)
        if self.posture is not None:        # towards the planned joints, in the null space of the tool's motion
            dq_wanted = dq_wanted + (np.eye(7) - np.linalg.pinv(J) @ J) @ (self.posture_gain * (self.posture(tr) - q))
        return self.limiter.limit(q, dq_wanted)


class JointMove:
    """A jerk-limited joint-space move to ``q_goal`` planned by ruckig, tracked once per tick.

    The plan starts at the first :meth:`step`'s measured state; the command is the plan's
    velocity plus ``kq`` times the position error, through the :class:`JointLimiter`.
    ``done`` once the plan is over and every joint is within ``tol`` rad.
    """

    def __init__(self, q_goal: np.ndarray, limits: Limits | None = None, dt: float = 1.0 / 240.0,
                 kq: float = 5.0, tol: float = 2e-3, min_duration: float | None = None):
        self.q_goal = np.asarray(q_goal, float).reshape(7)
        self.limits = Limits.gen3() if limits is None else limits
        self.dt, self.kq, self.tol, self.min_duration = dt, kq, tol, min_duration
        self.limiter = JointLimiter(self.limits, dt)
        self.done = False
        self._t0: float | None = None
        self.trajectory = None

    def _plan(self, q: np.ndarray, dq: np.ndarray) -> None:
        from ruckig import InputParameter, Result, Ruckig, Trajectory

        inp = InputParameter(7)
        inp.current_position = q.tolist()
        inp.current_velocity = np.clip(dq, -self.limits.joint_velocity, self.limits.joint_velocity).tolist()
        inp.current_acceleration = [0.0] * 7
        inp.target_position = self.q_goal.tolist()
        inp.target_velocity = [0.0] * 7
        inp.target_acceleration = [0.0] * 7
        # plan a little inside the limits so the feedback term has headroom
        inp.max_velocity = (0.9 * self.limits.joint_velocity).tolist()
        inp.max_acceleration = (0.9 * self.limits.joint_acceleration).tolist()
        inp.max_jerk = (0.9 * self.limits.joint_jerk).tolist()
        if self.min_duration is not None:
            inp.minimum_duration = float(self.min_duration)
        traj = Trajectory(7)
        res = Ruckig(7).calculate(inp, traj)
        if res not in (Result.Working, Result.Finished):
            raise RuntimeError(f"ruckig could not plan the joint move ({res})")
        self.trajectory = traj

    @property
    def duration(self) -> float:
        return float("nan") if self.trajectory is None else float(self.trajectory.duration)

    def step(self, q: np.ndarray, dq: np.ndarray, t: float) -> np.ndarray:
        q = np.asarray(q, float)
        if self._t0 is None:
            self._t0 = t
            self._plan(q, np.asarray(dq, float))
            self.limiter.reset(q, dq)
        tr = t - self._t0
        p_ref, v_ref, _ = self.trajectory.at_time(min(tr, self.trajectory.duration))
        err = np.asarray(p_ref) - q
        if tr >= self.trajectory.duration and np.max(np.abs(self.q_goal - q)) < self.tol:
            self.done = True
        if self.done:
            self.limiter.reset(q)
            return np.zeros(7)
        return self.limiter.limit(q, np.asarray(v_ref) + self.kq * err)
