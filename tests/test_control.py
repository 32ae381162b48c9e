"""Control on the PyBullet Gen3: the PD loop tracking DATRN, ruckig joint moves and limits."""
import numpy as np
import pybullet as p
import pytest

from instruct2act.primitives.control import (CartesianTracker, DatrnReference, JointLimiter, JointMove, Limits,
                                             TrajectoryReference, dls, rotation_error)
from instruct2act.primitives.datrn import DATRN
from instruct2act.worlds.robot import RETRACT, Gen3

DT = 1.0 / 240.0


@pytest.fixture
def robot():
    cid = p.connect(p.DIRECT)
    p.setGravity(0, 0, -9.81, physicsClientId=cid)
    p.setTimeStep(DT, physicsClientId=cid)
    r = Gen3(cid)
    for _ in range(5):
        p.stepSimulation(physicsClientId=cid)
    yield r
    p.disconnect(cid)


def _reach_demo(p0, target, duration=3.0, n=700):
    t = np.linspace(0.0, duration, n)
    s = t / duration
    mj = 10 * s**3 - 15 * s**4 + 6 * s**5
    y = p0 + (target - p0) * mj[:, None]
    y[:, 2] += 0.05 * np.sin(np.pi * mj)          # a lift on the way, like a hand would
    return t, y


def _run(robot, tracker, max_s, on_tick=None, t0=0.0):
    """Step the world at 240 Hz with one tracker step per tick; returns the measured |dq| / limit history."""
    ratio, tool_speed = [], []
    for k in range(int(max_s / DT)):
        if tracker.done:
            break
        if on_tick:
            on_tick(k, tracker)
        q, dq = robot.q, robot.dq
        cmd = tracker.step(q, dq, t0 + k * DT)
        assert np.all(np.abs(cmd) <= robot.velocity_limit + 1e-12)
        robot.command_velocities(cmd)
        p.stepSimulation(physicsClientId=robot.client)
        ratio.append(np.max(np.abs(robot.dq) / robot.velocity_limit))
        tool_speed.append(np.linalg.norm(robot.kin.jacobian(robot.q)[:3] @ robot.dq))
    return np.array(ratio), np.array(tool_speed)


def test_tracking_a_datrn_reach_40cm_ends_within_5mm_under_the_limits(robot):
    p0 = robot.frame_pose()[:3, 3]
    r0 = robot.frame_pose()[:3, :3]
    target = p0 + np.array([0.05, 0.30, -0.26])
    assert np.linalg.norm(target - p0) == pytest.approx(0.40, abs=0.002)
    # the demonstration starts elsewhere: DATRN carries its shape over to this start and target
    t, y = _reach_demo(np.array([0.5, -0.2, 0.3]), np.array([0.6, 0.15, 0.05]))
    model = DATRN().fit(t, y)
    tracker = CartesianTracker(robot.kin, DatrnReference(model, p0, target))
    ratio, speed = _run(robot, tracker, max_s=8.0)
    assert tracker.done
    assert np.linalg.norm(robot.frame_pose()[:3, 3] - target) < 0.005
    assert ratio.max() <= 1.0                                   # joint velocity limits
    assert speed.max() <= 0.25 * 1.05                           # Cartesian normal-work speed
    assert np.linalg.norm(rotation_error(r0, robot.frame_pose()[:3, :3])) < 0.02


def test_the_target_moves_during_the_approach(robot):
    p0 = robot.frame_pose()[:3, 3]
    target = p0 + np.array([0.0, 0.25, -0.2])
    moved = target + np.array([0.06, -0.05, 0.0])
    t, y = _reach_demo(p0, target)
    tracker = CartesianTracker(robot.kin, DatrnReference(DATRN().fit(t, y), p0, target))

    def perceive(k, tr):                # a new detection 1 s into the motion
        if k == 240:
            tr.set_target(moved)

    ratio, _ = _run(robot, tracker, max_s=8.0, on_tick=perceive)
    assert tracker.done
    assert np.linalg.norm(robot.frame_pose()[:3, 3] - moved) < 0.005
    assert ratio.max() <= 1.0


def test_holds_when_the_error_is_below_eps(robot):
    p0 = robot.frame_pose()[:3, 3]
    tracker = CartesianTracker(robot.kin, TrajectoryReference(np.array([0.0, 0.1]), np.array([p0, p0])),
                               eps=0.002)
    cmd = tracker.step(robot.q, robot.dq, 0.0)
    cmd = tracker.step(robot.q, robot.dq, 0.2)
    assert tracker.done and np.all(cmd == 0.0)
    # pushed 1 cm off while holding: it corrects back
    robot.reset(robot.kin.ik(p0 + np.array([0.0, 0.01, 0.0]), robot.frame_pose()[:3, :3], q0=robot.q))
    cmd = tracker.step(robot.q, robot.dq, 0.3)
    assert not tracker.done and np.any(cmd != 0.0)
    ratio, _ = _run(robot, tracker, max_s=3.0, t0=0.3 + DT)
    assert tracker.done and np.linalg.norm(robot.frame_pose()[:3, 3] - p0) < 0.002


def test_jerk_limited_joint_move_home_to_retract(robot):
    move = JointMove(RETRACT)
    ratio, _ = _run(robot, move, max_s=10.0)
    assert move.done
    assert np.max(np.abs(robot.q - RETRACT)) < 2e-3
    assert ratio.max() <= 1.0
    assert 0.5 < move.duration < 5.0


def test_limiter_bounds_velocity_acceleration_and_jerk():
    lim = Limits.gen3()
    limiter = JointLimiter(lim, DT)
    q = np.zeros(7)
    want = np.array([5.0, -5.0, 0.5, 0.0, 3.0, 0.0, -1.0])          # far beyond the limits
    out = [np.zeros(7)]
    for _ in range(400):
        out.append(limiter.limit(q, want))
    out = np.array(out)
    acc = np.diff(out, axis=0) / DT
    jerk = np.diff(acc, axis=0) / DT
    assert np.all(np.abs(out) <= lim.joint_velocity + 1e-12)
    assert np.all(np.abs(acc) <= lim.joint_acceleration * 1.001)
    assert np.all(np.abs(jerk) <= lim.joint_jerk * 1.01)
    # over the limit, the request is scaled as a whole, so the direction is kept
    scaled = want / np.max(np.abs(want) / lim.joint_velocity)
    np.testing.assert_allclose(out[-1], scaled, atol=1e-9)


def test_limiter_brakes_before_a_joint_position_limit():
    lim = Limits(lower=np.full(7, -1.0), upper=np.full(7, 1.0))
    limiter = JointLimiter(lim, DT)
    q = np.full(7, 0.99)
    out = limiter.limit(q, np.full(7, 1.0))
    assert np.all(out <= 1e-9)


def test_dls_and_rotation_error():
    rng = np.random.default_rng(0)
    j = rng.normal(size=(6, 7))
    v = rng.normal(size=6)
    np.testing.assert_allclose(j @ dls(j, v, damping=1e-6), v, atol=1e-6)
    axis = np.array([0.0, 0.6, 0.8])
    a = 0.7
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    r = np.eye(3) + np.sin(a) * k + (1 - np.cos(a)) * k @ k
    np.testing.assert_allclose(rotation_error(r, np.eye(3)), a * axis, atol=1e-12)


def test_limits_reject_speeds_beyond_the_gen3():
    with pytest.raises(ValueError, match="Cartesian speeds"):
        Limits.gen3(linear_speed=0.8)
    with pytest.raises(ValueError, match="velocity_scale"):
        Limits.gen3(velocity_scale=1.5)


def test_a_turning_path_with_its_planned_joints_is_tracked_on_them_without_lag(robot):
    """A pour's tilt: the tool turns 60 degrees in 2 s while it moves. With the plan's joints as
    the posture (and the turn fed forward) the arm stays on the poses and joints the plan
    checked; without, it lags the turn and its redundant joints go their own way."""
    from instruct2act.worlds.grasping import axis_angle

    robot.reset(np.array(RETRACT))              # clear of the wrist singularity next to HOME
    q0, T0 = robot.q.copy(), robot.frame_pose()
    n = int(2.0 / DT)
    s = np.linspace(0.0, 1.0, n)
    s = 10 * s**3 - 15 * s**4 + 6 * s**5
    t = np.arange(n) * DT
    path = T0[:3, 3] + s[:, None] * np.array([0.0, 0.08, -0.04])
    rots = np.array([axis_angle(np.array([0.0, 1.0, 0.0]), np.radians(45.0) * x) @ T0[:3, :3] for x in s])
    planned, q = [], q0
    for k in range(n):
        q = robot.kin.ik(path[k], rots[k], q0=q, tol=1e-3, rot_tol=1e-2, restarts=0)
        planned.append(q)
    planned = np.array(planned)

    def rotation(tr):
        return rots[min(int(tr / DT), n - 1)]

    def worst(posture):
        robot.reset(q0)
        tracker = CartesianTracker(robot.kin, TrajectoryReference(t, path), rotation=rotation, posture=posture)
        lag, off = [], []

        def look(k, tr):
            if k < n:
                lag.append(np.linalg.norm(rotation_error(rots[k], robot.frame_pose()[:3, :3])))
                off.append(np.max(np.abs(robot.q - planned[k])))
        _run(robot, tracker, max_s=3.0, on_tick=look)
        return max(lag), max(off)

    lag, off = worst(lambda tr: planned[min(int(tr / DT), n - 1)])
    assert lag < np.radians(3.0) and off < 0.05, (np.degrees(lag), off)
    lag_free, _ = worst(None)
    assert lag_free > np.radians(6.0), np.degrees(lag_free)
