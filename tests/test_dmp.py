"""The DMP baseline (Ijspeert discrete DMP) and DMP+GA, the genetic search over its hyper-parameters."""
import numpy as np
import pytest

from instruct2act.primitives.dmp import DMP
from instruct2act.primitives.dmp_ga import DMPGA


def _demo(n=500, duration=2.0):
    t = np.linspace(0.0, duration, n)
    s = t / duration
    mj = 10 * s**3 - 15 * s**4 + 6 * s**5
    y = np.column_stack([0.3 * mj, 0.05 * np.sin(2 * np.pi * mj), 0.4 - 0.3 * mj + 0.05 * np.sin(np.pi * mj)])
    return t, y


def test_dmp_reproduces_and_reaches_a_new_goal():
    t, y = _demo()
    m = DMP(n_basis=50).fit(t, y)
    assert m.weights_.shape == (50, 3)
    _, yr = m.rollout()
    assert np.sqrt(np.mean((yr - y) ** 2)) < 2e-3
    goal = y[-1] + np.array([0.05, -0.05, 0.02])
    _, ys = m.rollout(y[0], goal, duration=4.0)     # longer duration: the spring has time to settle
    assert np.linalg.norm(ys[-1] - goal) < 5e-3


def test_dmp_leaves_an_unmoved_axis_unscaled():
    t, y = _demo()
    y[:, 1] = 0.02 * np.sin(2 * np.pi * t / t[-1])      # starts and ends at 0: (g - y0) = 0
    m = DMP().fit(t, y)
    assert not m.scaled_[1] and m.scaled_[0] and m.scaled_[2]
    _, ys = m.rollout(y[0], y[-1] + np.array([0.0, 0.05, 0.0]))
    assert np.max(np.abs(ys[:, 1])) < 0.2          # no blow-up of the wiggle by 1 / (g - y0)


def test_dmp_step_matches_its_rollout_shape():
    t, y = _demo()
    m = DMP().fit(t, y)
    m.reset(y[0], y[-1])
    yk = y[0].copy()
    for k in range(len(t) - 1):
        yk = m.step(yk, t[k], t[k + 1] - t[k])
    assert np.linalg.norm(yk - y[-1]) < 5e-3


def test_ga_improves_on_its_first_generation_within_the_weight_budget():
    t, y = _demo(n=300)
    ga = DMPGA(population=6, generations=4, max_basis=30, seed=3).fit(t, y)
    assert all(b <= a + 1e-15 for a, b in zip(ga.history_, ga.history_[1:]))     # elitism
    assert 10 <= ga.params_["n_basis"] <= 30
    _, yr = ga.rollout()
    assert np.mean((yr - y) ** 2) == pytest.approx(ga.history_[-1], rel=1e-9)
    # the textbook individual is in the first generation, so the GA is never worse than it
    _, yd = DMP(n_basis=30, alpha_z=25.0, alpha_x=4.0, width=1.0).fit(t, y).rollout()
    assert np.mean((yr - y) ** 2) <= np.mean((yd - y) ** 2) + 1e-15


def test_ga_is_seeded():
    t, y = _demo(n=200)
    a = DMPGA(population=5, generations=2, seed=7).fit(t, y).params_
    b = DMPGA(population=5, generations=2, seed=7).fit(t, y).params_
    assert a == b


def test_bad_hyper_parameters_are_rejected():
    with pytest.raises(ValueError, match="n_basis"):
        DMP(n_basis=1)
    with pytest.raises(ValueError, match="population"):
        DMPGA(population=2)
    with pytest.raises(RuntimeError, match="not fitted"):
        DMP().rollout()
