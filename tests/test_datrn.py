"""DATRN: fit, reproduce, adapt to new goals, close the loop, and the rhythmic variant."""
import numpy as np
import pytest

from instruct2act.primitives.datrn import DATRN, PeriodicDATRN, kmeans_1d_centres, minimal_rotation


def _reach(n=600, duration=3.0, seed=0):
    """A 3-D approach-from-above demonstration (m): forward, then a vertical descent, plus noise."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, duration, n)
    s = t / duration
    mj = 10 * s**3 - 15 * s**4 + 6 * s**5
    start, goal = np.array([0.35, -0.10, 0.40]), np.array([0.55, 0.05, 0.08])
    y = start + (goal - start) * mj[:, None]
    y[:, 2] += 0.10 * np.sin(np.pi * mj) ** 2                # rise, then descend onto the goal
    y[:, 1] += 0.03 * np.sin(2 * np.pi * mj)
    y[1:-1] += rng.normal(0.0, 1e-5, (n - 2, 3))
    return t, y


def test_fit_returns_self_and_one_ridge_solve_of_50_weights():
    t, y = _reach()
    m = DATRN(n_centres=50, n_second=20)
    assert m.fit(t, y) is m
    w1, w2 = m.weights_
    assert w1.shape == (30, 3) and w2.shape == (20, 3)
    assert len(m.centres_[0]) == 30 and len(m.centres_[1]) == 20


def test_reproduces_the_demonstration():
    t, y = _reach()
    tr, yr = DATRN().fit(t, y).rollout()
    np.testing.assert_allclose(tr, t - t[0], atol=1e-12)
    assert np.sqrt(np.mean(np.sum((yr - y) ** 2, axis=1))) < 1e-3     # RMS error under 1 mm
    assert np.linalg.norm(yr[-1] - y[-1]) < 5e-4


@pytest.mark.parametrize("axis", [0, 1, 2])
@pytest.mark.parametrize("shift", [-0.30, 0.30])
def test_converges_to_goals_shifted_30cm_keeping_the_shape(axis, shift):
    t, y = _reach()
    m = DATRN().fit(t, y)
    goal = y[-1].copy()
    goal[axis] += shift
    _, ys = m.rollout(y[0], goal)
    assert np.linalg.norm(ys[-1] - goal) < 1e-3                        # endpoint under 1 mm
    # the shape is the demonstration's: the same path in the new start-goal frame
    z_demo = (y - y[-1]) / np.linalg.norm(y[0] - y[-1])
    rot = minimal_rotation(y[0] - y[-1], ys[0] - goal)
    z_new = (ys - goal) @ rot / np.linalg.norm(ys[0] - goal)
    assert np.max(np.linalg.norm(z_new - z_demo, axis=1)) < 0.01


def test_the_paper_absolute_form_would_not_reach_a_new_goal():
    """Why the task frame: the unmodified equation (state in absolute coordinates) misses the goal."""
    t, y = _reach()
    dt = np.diff(t)
    goal = y[-1]
    ydot = np.diff(y, axis=0) / dt[:, None]
    m = DATRN().fit(t, y)
    phi = np.hstack([np.exp(-((t[:-1, None] - c) ** 2) / (2 * s**2)) for c, s in zip(m.centres_, m.sigmas_)])
    f = ydot + y[:-1] - np.tanh(goal - y[:-1])
    w = np.linalg.lstsq(phi, f, rcond=None)[0]
    new_goal = goal + np.array([0.0, 0.3, 0.0])
    yk = y[0].copy()
    for k in range(len(dt)):
        yk = yk + dt[k] * (-yk + phi[k] @ w + np.tanh(new_goal - yk))
    assert np.linalg.norm(yk - new_goal) > 0.1
    _, ys = m.rollout(y[0], new_goal)
    assert np.linalg.norm(ys[-1] - new_goal) < 1e-3


def test_centres_crowd_where_the_demonstration_moves():
    t = np.linspace(0, 4, 800)
    y = np.zeros((800, 2))
    late = t > 2
    s = (t[late] - 2) / 2
    y[late, 0] = -(10 * s**3 - 15 * s**4 + 6 * s**5)     # still for 2 s, then moves
    y[:, 0] += 1.0
    y[late, 1] = 0.2 * np.sin(2 * np.pi * s)
    m = DATRN(n_centres=40, n_second=16).fit(t, y)
    for c in m.centres_:
        inner = c[1:-1]
        assert np.mean(inner > 2.0) > 0.7
    for c, s_ in zip(m.centres_, m.sigmas_):
        assert s_ == pytest.approx(np.mean(np.diff(c)))


def test_kmeans_centres_are_sorted_cluster_means():
    rng = np.random.default_rng(1)
    pts = np.concatenate([rng.normal(0, 0.01, (100, 2)), rng.normal(1, 0.01, (100, 2))])
    pts = pts[np.argsort(pts[:, 0])]
    c = kmeans_1d_centres(pts, 2)
    np.testing.assert_allclose(c, [0.0, 1.0], atol=0.01)


def test_minimal_rotation_maps_directions():
    rng = np.random.default_rng(2)
    for _ in range(5):
        a, b = rng.normal(size=3), rng.normal(size=3)
        r = minimal_rotation(a, b)
        np.testing.assert_allclose(r @ (a / np.linalg.norm(a)), b / np.linalg.norm(b), atol=1e-12)
        np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-12)
        assert np.linalg.det(r) == pytest.approx(1.0)
    r = minimal_rotation(np.array([1.0, 0, 0]), np.array([-1.0, 0, 0]))
    np.testing.assert_allclose(r @ [1, 0, 0], [-1, 0, 0], atol=1e-12)


def test_step_closed_loop_matches_rollout_and_follows_a_moving_goal():
    t, y = _reach()
    m = DATRN().fit(t, y)
    _, yr = m.rollout()
    m.reset(y[0], y[-1])
    yk = y[0].copy()
    for k in range(len(t) - 1):
        yk = m.step(yk, t[k], t[k + 1] - t[k])
    np.testing.assert_allclose(yk, yr[-1], atol=1e-9)
    # the perceived target jumps 10 cm half-way through: the motion ends at the new one
    moved = y[-1] + np.array([0.0, 0.10, 0.0])
    m.reset(y[0], y[-1])
    yk = y[0].copy()
    dt = t[1] - t[0]
    for k in range(int(1.5 * len(t))):         # the reference keeps settling after the demo's duration
        yk = m.step(yk, k * dt, dt, goal=moved if k > len(t) // 2 else None)
    assert np.linalg.norm(yk - moved) < 1e-3


def test_retiming_keeps_the_path():
    t, y = _reach()
    m = DATRN().fit(t, y)
    ts, ys = m.rollout(duration=6.0, dt=0.004)
    assert ts[-1] == pytest.approx(6.0, abs=0.004)
    assert np.linalg.norm(ys[-1] - y[-1]) < 1e-3
    mid = ys[np.argmin(np.abs(ts - 3.0))]
    assert np.linalg.norm(mid - y[np.argmin(np.abs(t - 1.5))]) < 2e-3


def test_bad_input_is_rejected():
    t, y = _reach()
    with pytest.raises(ValueError, match="samples but y has shape"):
        DATRN().fit(t[:-1], y)
    with pytest.raises(ValueError, match="strictly increasing"):
        DATRN().fit(t[::-1], y)
    with pytest.raises(ValueError, match="PeriodicDATRN"):
        DATRN().fit(t, np.vstack([y, y[:1]])[1:] * 0 + 1.0)
    with pytest.raises(RuntimeError, match="not fitted"):
        DATRN().rollout()
    with pytest.raises(ValueError, match="n_second"):
        DATRN(n_centres=10, n_second=10)


def _circle(radius=0.04, period=2.0, cycles=3, n=600, centre=(0.5, 0.0, 0.12)):
    t = np.linspace(0, cycles * period, n)
    th = 2 * np.pi * t / period
    y = np.column_stack([radius * np.cos(th), radius * np.sin(th), np.zeros(n)]) + centre
    return t, y


def test_periodic_stir_circle_scaled_to_a_radius():
    t, y = _circle()
    m = PeriodicDATRN().fit(t, y)
    assert m.period_ == pytest.approx(2.0, rel=0.02)
    centre = np.array([0.6, 0.1, 0.15])
    ts, ys = m.rollout(centre=centre, extent=0.07, n_cycles=3)
    last = ys[ts > ts[-1] - m.period_]                       # one settled cycle
    r = np.linalg.norm(last[:, :2] - centre[:2], axis=1)
    assert np.all(np.abs(r - 0.07) < 0.0035)                  # within 5 % of the radius
    np.testing.assert_allclose(last[:, 2], centre[2], atol=1e-9)


def test_periodic_wipe_zigzag_scaled_to_an_area():
    period = 1.5
    t = np.linspace(0, 4 * period, 800)
    ph = 2 * np.pi * t / period
    y = np.column_stack([0.08 * np.sin(ph), 0.03 * np.sin(2 * ph), np.full_like(t, 0.02)])
    m = PeriodicDATRN(n_centres=30).fit(t, y, period=period)
    ts, ys = m.rollout(centre=np.array([0.5, -0.1, 0.02]), extent=np.array([0.15, 0.10, 0.0]), n_cycles=2)
    last = ys[ts > ts[-1] - period]
    half = (last.max(0) - last.min(0)) / 2
    np.testing.assert_allclose(half[:2], [0.15, 0.10], rtol=0.05)
    assert half[2] < 1e-9
