r"""Discrete dynamic movement primitive (Ijspeert et al. 2013), the project's DMP baseline.

Per dimension, with the canonical phase ``x`` (``x(0) = 1``):

.. math::

    \tau \dot v = \alpha_z(\beta_z(g - y) - v) + f(x), \qquad
    \tau \dot y = v, \qquad \tau \dot x = -\alpha_x x,

    f(x) = \frac{\sum_i \psi_i(x) w_i}{\sum_i \psi_i(x)}\, x\, (g - y_0),
    \qquad \psi_i(x) = \exp(-h_i (x - c_i)^2).

Centres ``c_i`` are spaced evenly in time (``c_i = exp(-alpha_x i / (n - 1))``) and
``h_i = width / (c_{i+1} - c_i)^2``; the weights come from one ridge solve on the
forcing targets ``tau^2 ydd - alpha_z(beta_z(g - y) - tau yd)``. The ``(g - y0)``
scaling is Ijspeert's; an axis the demonstration hardly moves along is left unscaled
(scale 1), otherwise a new goal would blow its shape up by an arbitrary factor.
"""
from __future__ import annotations

import numpy as np

__all__ = ["DMP"]


class DMP:
    """Ijspeert discrete DMP: ``fit(t, y) -> self``, ``rollout(start, goal) -> (t, y)``, ``step``.

    Parameters
    ----------
    n_basis : number of basis functions (weights) per dimension.
    alpha_z, beta_z : transformation-system gains (``beta_z`` defaults to ``alpha_z / 4``: critical damping).
    alpha_x : canonical-system decay (the phase falls to ``exp(-alpha_x)`` at the end).
    width : basis width factor (overlap of neighbouring basis functions).
    ridge : ridge coefficient of the weight solve.
    substeps : Euler sub-steps per demonstration sample during rollout.
    """

    def __init__(self, n_basis: int = 50, alpha_z: float = 25.0, beta_z: float | None = None,
                 alpha_x: float = 4.0, width: float = 1.0, ridge: float = 1e-8, substeps: int = 1):
        if n_basis < 2:
            raise ValueError(f"n_basis must be >= 2, got {n_basis}")
        if alpha_z <= 0 or alpha_x <= 0 or width <= 0:
            raise ValueError("alpha_z, alpha_x and width must be > 0")
        self.n_basis = int(n_basis)
        self.alpha_z = float(alpha_z)
        self.beta_z = self.alpha_z / 4.0 if beta_z is None else float(beta_z)
        self.alpha_x = float(alpha_x)
        self.width = float(width)
        self.ridge = float(ridge)
        self.substeps = max(1, int(substeps))

    def _basis(self, x: np.ndarray) -> np.ndarray:
        psi = np.exp(-self.h_[None, :] * (x[:, None] - self.c_[None, :]) ** 2)
        return psi / np.maximum(psi.sum(1, keepdims=True), 1e-300) * x[:, None]

    def fit(self, t: np.ndarray, y: np.ndarray) -> "DMP":
        """Learn from one demonstration ``t`` (N,), ``y`` (N, n_dims) or (N,)."""
        t = np.asarray(t, float).ravel()
        y = np.asarray(y, float)
        y = y[:, None] if y.ndim == 1 else y
        if y.shape[0] != t.shape[0] or t.shape[0] < 4 or np.any(np.diff(t) <= 0):
            raise ValueError(f"need strictly increasing t (N,) and y (N, n_dims) with N >= 4; got {t.shape}, {y.shape}")
        tau = float(t[-1] - t[0])
        ts = t - t[0]
        yd = np.gradient(y, ts, axis=0)
        ydd = np.gradient(yd, ts, axis=0)
        y0, g = y[0], y[-1]
        i = np.arange(self.n_basis)
        self.c_ = np.exp(-self.alpha_x * i / (self.n_basis - 1))
        dc = np.abs(np.diff(self.c_))
        self.h_ = self.width / np.concatenate([dc, dc[-1:]]) ** 2
        x = np.exp(-self.alpha_x * ts / tau)
        f = tau**2 * ydd - self.alpha_z * (self.beta_z * (g - y) - tau * yd)
        span = np.abs(g - y0)
        self.scaled_ = span > 1e-3 * max(float(np.linalg.norm(g - y0)), 1e-12)
        self.scale_ = np.where(self.scaled_, g - y0, 1.0)
        xi = self._basis(x)
        a = xi.T @ xi + self.ridge * np.eye(self.n_basis)
        self.weights_ = np.linalg.solve(a, xi.T @ (f / self.scale_))   # (n_basis, D)
        self.start_, self.goal_, self.duration_, self.t_ = y0, g, tau, ts
        self.start_v_ = tau * yd[0] / self.scale_     # the demonstration may start moving
        self.n_dims_ = y.shape[1]
        return self

    def _task_scale(self, start: np.ndarray, goal: np.ndarray) -> np.ndarray:
        return np.where(self.scaled_, goal - start, 1.0)

    def rollout(self, start: np.ndarray | None = None, goal: np.ndarray | None = None,
                duration: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Open-loop trajectory on the demonstration's clock (re-timed to ``duration``)."""
        if not hasattr(self, "weights_"):
            raise RuntimeError("DMP is not fitted; call fit(t, y) first")
        start = self.start_ if start is None else np.asarray(start, float).reshape(self.n_dims_)
        goal = self.goal_ if goal is None else np.asarray(goal, float).reshape(self.n_dims_)
        tau = self.duration_ if duration is None else float(duration)
        ts = self.t_ * tau / self.duration_
        s = self._task_scale(start, goal)
        n = self.substeps
        fine = np.concatenate([np.linspace(ts[k], ts[k + 1], n, endpoint=False) for k in range(ts.size - 1)]
                              + [ts[-1:]]) if n > 1 else ts
        x = np.exp(-self.alpha_x * fine / tau)
        force = (self._basis(x) @ self.weights_) * s                      # (M, D)
        h = np.diff(fine)
        az, bz = self.alpha_z, self.beta_z
        y, v = start.copy(), self.start_v_ * s * self.duration_ / tau
        out = np.empty((ts.size, self.n_dims_))
        out[0] = y
        for k in range(h.size):                # semi-implicit Euler
            v = v + h[k] / tau * (az * (bz * (goal - y) - v) + force[k])
            y = y + h[k] / tau * v
            if (k + 1) % n == 0:
                out[(k + 1) // n] = y
        return ts, out

    def reset(self, start: np.ndarray, goal: np.ndarray) -> None:
        """Start a closed-loop execution; then call :meth:`step`."""
        s = self._task_scale(np.asarray(start, float), np.asarray(goal, float))
        self._run = [np.asarray(start, float).copy(), self.start_v_ * s, np.asarray(goal, float).copy(), s]

    def step(self, y: np.ndarray, t: float, dt: float, goal: np.ndarray | None = None) -> np.ndarray:
        """One Euler step from position ``y`` at time ``t``; returns the next position."""
        start, v, g, s = self._run
        if goal is not None:
            g = self._run[2] = np.asarray(goal, float)
            s = self._run[3] = self._task_scale(start, g)
        tau = self.duration_
        x = np.exp(-self.alpha_x * np.array([t]) / tau)
        force = (self._basis(x) @ self.weights_)[0] * s
        v = v + dt / tau * (self.alpha_z * (self.beta_z * (g - y) - v) + force)
        self._run[1] = v
        return np.asarray(y, float) + dt / tau * v
