r"""DATRN: the dynamic adaptive trajectory radial network of the paper.

One sub-action trajectory is modelled, per Cartesian axis, by the discrete dynamics

.. math::

    z_{k+1} = z_k + \Delta t\,\Bigl(-z_k + \sum_{i=1}^{N_1} w_{1,i}\,\phi_{1,i}(t_k)
              + \sum_{j=1}^{N_2} w_{2,j}\,\phi_{2,j}(t_k)\,u(t_k) + \tanh(-z_k)\Bigr),

    \phi_{k,\ell}(t) = \exp\!\bigl(-(t - c_{k,\ell})^2 / (2\sigma_k^2)\bigr),

    W = (\Phi^\top \Phi + \lambda I)^{-1} \Phi^\top \mathbf{f},
    \qquad \mathbf{f}_k = \dot z_k + z_k + \tanh(z_k),

which is the paper's equation written in the *task frame* of the movement:

.. math::

    z = \frac{R^\top (y - g)}{\lVert y_0 - g\rVert},
    \qquad y = g + \lVert y_0 - g\rVert\, R\, z,

so the paper's ``tanh(g - y)`` attractor is ``tanh(-z)`` and its ``-y`` leak is ``-z``:
both pull towards the goal, whatever the goal is. ``R`` is the identity for the
demonstration; for a new start ``y0'`` and goal ``g'`` it is the smallest rotation that
turns the demonstrated start offset ``y0 - g`` onto ``y0' - g'`` and the scale is the
new start-goal distance. A rollout to a new goal therefore converges to that goal and
keeps the demonstration's shape (a similarity transform of it), which the paper's
absolute form cannot do: there the fixed point stays near the demonstrated goal.

The task frame is this project's extension. ``DATRN(task_frame=False)`` is the paper's
equation as written, on the absolute state ``y`` with the attractor ``tanh(g - y)`` and the
same centres, widths, external input (``u = ||g - y|| / ||y0 - g||``) and ridge;
``instruct2act bench datrn`` reports it as ``datrn_paper`` beside ``datrn`` (the task-frame
form every primitive uses), so what the extension adds is measured, not asserted.

The external input ``u(t)``
    ``u(t_k) = ||z_k||``: the remaining distance to the *current* goal, relative to the
    start-goal distance (1 at the start, 0 at the goal). It is the channel through which
    the perceived target enters the learned term: when the target moves during an
    approach (closed loop, :meth:`DATRN.step` with a new ``goal``), ``u`` changes with it.
    It vanishes at the goal, so the second network cannot hold the motion away from the
    goal, and after the demonstration's duration the Gaussian tails of the first network
    vanish too, leaving ``dz/dt = -z - tanh(z)``: the goal is the global attractor. It is
    one scalar shared by all axes, so all axes share one design matrix and every weight
    comes from a single ridge solve. It is chosen for this coupling to the goal, not for accuracy.

Centres and widths
    Network 1's centres are K-means centroids of the trajectory's points ``(t, z)``;
    network 2's of its velocity profile ``(t, dz/dt)``. Both are read on the time axis, so
    centres crowd where the position (network 1) or the velocity (network 2) changes most.
    Centroids never reach the ends of the demonstration, so each network also keeps one
    centre at the start and one at the end, where the motion leaves and meets its goal.
    Each network's ``sigma`` is the mean distance between neighbouring centres. With the
    default 45 + 5 centres a dimension has 50 weights, the DMP baselines' budget.

How many centres network 2 gets, and the ridge
    Network 2's features ``phi_2(t) u(z)`` are nearly collinear with network 1's along the
    demonstration (``u`` is smooth in time there), so with many of them the ridge solve
    returns large weights of opposite signs that cancel on the demonstration, and the
    rollout, where ``u`` drifts a little from its demonstrated values, amplifies that drift.
    Few gated centres and a moderate ridge keep the weights small: 45 + 5 centres and
    ``ridge = 1e-5`` were chosen on LASA's demonstrations 1-3 (the bench scores demonstration
    0), where they beat movement_primitives' DMP on 29 of 30 shapes each (the former
    30 + 20, 1e-4: 21-25 of 30). The ridge cannot go much lower: at 1e-7 the same
    collinearity returns.

The target derivative is the forward difference of the demonstration, so the Euler
rollout on the demonstration's clock reproduces it exactly when the fit is exact.

:class:`PeriodicDATRN` is the rhythmic variant for wiping and stirring: the same
dynamics around the pattern's centre with periodic (von Mises) kernels on the phase
``2 pi t / P``, replayed scaled to a target area or radius.
"""
from __future__ import annotations

import numpy as np

__all__ = ["DATRN", "PeriodicDATRN", "kmeans_1d_centres", "minimal_rotation"]


def _as_2d(y: np.ndarray) -> np.ndarray:
    y = np.asarray(y, dtype=float)
    return y[:, None] if y.ndim == 1 else y


def _check_demo(t: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    t = np.asarray(t, dtype=float).ravel()
    y = _as_2d(y)
    if y.ndim != 2 or y.shape[0] != t.shape[0]:
        raise ValueError(f"t has {t.shape[0]} samples but y has shape {y.shape}; expected (len(t), n_dims)")
    if t.shape[0] < 4:
        raise ValueError(f"a demonstration needs at least 4 samples, got {t.shape[0]}")
    if np.any(np.diff(t) <= 0):
        raise ValueError("t must be strictly increasing")
    if not np.all(np.isfinite(y)):
        raise ValueError("y contains NaN or infinite values")
    return t, y


def kmeans_1d_centres(points: np.ndarray, k: int, n_iter: int = 25) -> np.ndarray:
    """K-means (Lloyd) on ``points`` (N, d) whose column 0 is time; returns the k sorted time centres.

    Initialised at quantiles of the cumulative path length through the points, which is
    deterministic and already spreads the seeds where the points are far apart.
    """
    n = points.shape[0]
    k = min(k, n)
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    if s[-1] <= 0:
        idx = np.linspace(0, n - 1, k).round().astype(int)
    else:
        idx = np.searchsorted(s, (np.arange(k) + 0.5) / k * s[-1]).clip(0, n - 1)
    c = points[idx].copy()
    sq = (points * points).sum(1)
    for _ in range(n_iter):
        d2 = sq[:, None] - 2.0 * points @ c.T + (c * c).sum(1)[None, :]
        lab = d2.argmin(1)
        counts = np.bincount(lab, minlength=k)
        sums = np.zeros_like(c)
        np.add.at(sums, lab, points)
        alive = counts > 0
        new = c.copy()
        new[alive] = sums[alive] / counts[alive, None]
        if np.allclose(new, c):
            break
        c = new
    return np.sort(c[:, 0])


def _neighbour_sigma(c: np.ndarray, span: float) -> float:
    """Width from the mean distance between neighbouring centres (guarded for one centre)."""
    if c.size < 2:
        return max(span, 1e-9)
    return max(float(np.mean(np.diff(c))), 1e-6 * max(span, 1e-9))


def _rbf(t: np.ndarray, c: np.ndarray, sigma: float) -> np.ndarray:
    return np.exp(-((t[:, None] - c[None, :]) ** 2) / (2.0 * sigma**2))


def minimal_rotation(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The smallest rotation matrix turning direction ``a`` onto direction ``b`` (any dimension).

    In 1-D it is the sign; opposite directions turn by pi in the plane of ``a`` and the
    first coordinate axis not parallel to it.
    """
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    n = a.size
    na, nb = np.linalg.norm(a), np.linalg.norm(b)
    if na == 0 or nb == 0:
        return np.eye(n)
    a, b = a / na, b / nb
    if n == 1:
        return np.array([[np.sign(a[0] * b[0])]])
    cos = float(np.clip(a @ b, -1.0, 1.0))
    v = b - cos * a
    nv = np.linalg.norm(v)
    if nv < 1e-12:
        if cos > 0:
            return np.eye(n)
        e = np.eye(n)[np.argmin(np.abs(a))]
        v = e - (e @ a) * a
        nv = np.linalg.norm(v)
    v /= nv
    sin = np.sqrt(max(0.0, 1.0 - cos * cos))
    uu, vv, vu = np.outer(a, a), np.outer(v, v), np.outer(v, a)
    return np.eye(n) + (cos - 1.0) * (uu + vv) + sin * (vu - vu.T)


class DATRN:
    """Dynamic adaptive trajectory radial network (discrete, goal-adaptive). See the module docstring.

    Parameters
    ----------
    n_centres : total number of RBFs (weights) per dimension, shared by the two networks.
    n_second : how many of them belong to network 2 (the one gated by ``u``).
    ridge : the ridge coefficient lambda, relative to the mean diagonal of ``Phi^T Phi``.
    time_weight : scale of the (0..1) time coordinate against the normalised state in K-means.
    task_frame : the project's goal-adaptive form (default); False gives the paper's absolute form.
    """

    def __init__(self, n_centres: int = 50, n_second: int = 5, ridge: float = 1e-5,
                 time_weight: float = 1.0, task_frame: bool = True):
        if n_centres < 2 or not 1 <= n_second < n_centres:
            raise ValueError(f"need n_centres >= 2 and 1 <= n_second < n_centres, got {n_centres}, {n_second}")
        if ridge < 0:
            raise ValueError(f"ridge must be >= 0, got {ridge}")
        self.n_centres = n_centres
        self.n_second = n_second
        self.ridge = ridge
        self.time_weight = time_weight
        self.task_frame = task_frame

    # -- learning -----------------------------------------------------------------
    def fit(self, t: np.ndarray, y: np.ndarray) -> "DATRN":
        """Learn from one demonstration: ``t`` (N,), ``y`` (N, n_dims) or (N,). Returns self."""
        t, y = _check_demo(t, y)
        start, goal = y[0], y[-1]
        scale = float(np.linalg.norm(start - goal))
        if scale < 1e-9:
            raise ValueError("the demonstration ends where it starts; use PeriodicDATRN for closed patterns")
        # task frame: z = (y - g) / ||y0 - g||, whose goal is 0; the paper's form: z = y, goal g
        z = (y - goal) / scale if self.task_frame else y.copy()  # (N, D)
        gz = np.zeros(y.shape[1]) if self.task_frame else goal
        t0, span = t[0], t[-1] - t[0]
        tau = t - t0
        dt = np.diff(tau)
        zdot = np.diff(z, axis=0) / dt[:, None]                   # (N-1, D) forward differences
        zk, tk = z[:-1], tau[:-1]
        # (N-1,) the external input: the remaining distance relative to the start's, in both forms
        u = np.linalg.norm(gz - zk, axis=1) / (1.0 if self.task_frame else scale)

        tn = tk / span * self.time_weight
        vscale = max(float(np.abs(zdot).max()), 1e-12)
        zs = z[:-1] if self.task_frame else (zk - goal) / scale  # K-means sees unit-free states
        n1 = self.n_centres - self.n_second
        # K-means places all but two centres of each network; the other two sit on the
        # demonstration's ends, where centroids never reach and the fit would be weakest
        c1 = self._centres(np.column_stack([tn, zs]), n1, span)
        c2 = self._centres(np.column_stack([tn, zdot / vscale]), self.n_second, span)
        s1, s2 = _neighbour_sigma(c1, span), _neighbour_sigma(c2, span)

        phi = np.hstack([_rbf(tk, c1, s1), _rbf(tk, c2, s2) * u[:, None]])   # (N-1, N1+N2)
        f = zdot + zk - np.tanh(gz - zk)                                        # (N-1, D)
        a = phi.T @ phi
        a[np.diag_indices_from(a)] += self.ridge * max(float(np.trace(a)) / a.shape[0], 1e-12)
        w = np.linalg.solve(a, phi.T @ f)                                       # (N1+N2, D)

        self.centres_ = (c1, c2)
        self.sigmas_ = (s1, s2)
        self.weights_ = (w[:n1], w[n1:])
        self.start_, self.goal_, self.scale_ = start, goal, scale
        self.t_ = tau
        self.duration_ = float(span)
        self.n_dims_ = y.shape[1]
        self._configure(start, goal)
        return self

    def _centres(self, points: np.ndarray, k: int, span: float) -> np.ndarray:
        if k <= 2:
            return np.linspace(0.0, span, k) if k == 2 else np.array([0.5 * span])
        inner = kmeans_1d_centres(points, k - 2) * span / self.time_weight
        return np.concatenate([[0.0], inner, [span]])

    # -- task frame ---------------------------------------------------------------
    def _frame(self, start: np.ndarray, goal: np.ndarray) -> tuple[np.ndarray, float]:
        start = np.asarray(start, float).reshape(self.n_dims_)
        goal = np.asarray(goal, float).reshape(self.n_dims_)
        d_demo, d_new = self.start_ - self.goal_, start - goal
        scale = float(np.linalg.norm(d_new))
        if scale < 1e-12:                      # already at the goal: the frame's scale is irrelevant
            return np.eye(self.n_dims_), self.scale_
        return minimal_rotation(d_demo, d_new), scale

    def _configure(self, start: np.ndarray, goal: np.ndarray) -> None:
        self.task_start_ = np.asarray(start, float).reshape(self.n_dims_).copy()
        self.task_goal_ = np.asarray(goal, float).reshape(self.n_dims_).copy()
        if self.task_frame:
            self.rotation_, self.task_scale_ = self._frame(self.task_start_, self.task_goal_)
            self.goal_z_ = np.zeros(self.n_dims_)
            self.u_scale_ = 1.0
        else:                                  # the paper's absolute form: the goal enters only through tanh(g - y)
            self.rotation_, self.task_scale_ = np.eye(self.n_dims_), 1.0
            self.goal_z_ = self.task_goal_.copy()
            self.u_scale_ = max(float(np.linalg.norm(self.task_start_ - self.task_goal_)), 1e-12)

    def _drive(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The two networks' time-only parts at demonstration times ``t``: (len(t), D) each."""
        (c1, c2), (s1, s2), (w1, w2) = self.centres_, self.sigmas_, self.weights_
        t = np.atleast_1d(np.asarray(t, float))
        return _rbf(t, c1, s1) @ w1, _rbf(t, c2, s2) @ w2

    def _to_task(self, y: np.ndarray) -> np.ndarray:
        if not self.task_frame:
            return np.asarray(y, float).copy()
        return (np.asarray(y, float) - self.task_goal_) @ self.rotation_ / self.task_scale_

    def _from_task(self, z: np.ndarray) -> np.ndarray:
        if not self.task_frame:
            return np.asarray(z, float).copy()
        return self.task_goal_ + self.task_scale_ * z @ self.rotation_.T

    # -- generation -----------------------------------------------------------------
    def rollout(self, start: np.ndarray | None = None, goal: np.ndarray | None = None,
                duration: float | None = None, dt: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Open-loop trajectory from ``start`` to ``goal`` (defaults: the demonstration's).

        ``duration`` re-times the motion (the demonstration's by default); ``dt`` is the
        integration step (by default the demonstration's own clock, re-timed). Returns
        ``(t, y)`` with ``t`` from 0 and ``y`` of shape (len(t), n_dims).
        """
        self._check_fitted()
        start = self.start_ if start is None else start
        goal = self.goal_ if goal is None else goal
        self._configure(start, goal)
        ratio = 1.0 if duration is None else self.duration_ / float(duration)
        if dt is None:
            t_demo = self.t_
        else:
            n = int(round(self.duration_ / ratio / dt))
            t_demo = np.arange(n + 1) * dt * ratio
        a, b = self._drive(t_demo)
        z = np.empty((t_demo.size, self.n_dims_))
        z[0] = self._to_task(self.task_start_)
        steps = np.diff(t_demo)
        gz, us = self.goal_z_, self.u_scale_
        for k in range(t_demo.size - 1):       # Euler on the demonstration's clock
            e = gz - z[k]
            z[k + 1] = z[k] + steps[k] * (-z[k] + a[k] + b[k] * (np.sqrt(e @ e) / us) + np.tanh(e))
        return t_demo / ratio, self._from_task(z)

    def reset(self, start: np.ndarray, goal: np.ndarray) -> None:
        """Start a closed-loop execution from ``start`` towards ``goal``; then call :meth:`step`."""
        self._check_fitted()
        self._configure(start, goal)

    def step(self, y: np.ndarray, t: float, dt: float, goal: np.ndarray | None = None,
             duration: float | None = None) -> np.ndarray:
        """One closed-loop step: the reference position ``dt`` after time ``t`` from state ``y``.

        ``y`` is where the motion is now (the measured end-effector position or the last
        reference), ``goal`` the latest perceived target: when it moves, the task frame is
        re-derived from the original start and the new goal, so the remaining motion
        bends towards it. ``duration`` re-times the motion as in :meth:`rollout`.
        """
        self._check_fitted()
        if goal is not None and not np.allclose(goal, self.task_goal_):
            self._configure(self.task_start_, goal)
        ratio = 1.0 if duration is None else self.duration_ / float(duration)
        a, b = self._drive(np.array([t * ratio]))
        z = self._to_task(y)
        e = self.goal_z_ - z
        z = z + dt * ratio * (-z + a[0] + b[0] * float(np.linalg.norm(e)) / self.u_scale_ + np.tanh(e))
        return self._from_task(z)

    def _check_fitted(self) -> None:
        if not hasattr(self, "weights_"):
            raise RuntimeError("DATRN is not fitted; call fit(t, y) first")


class PeriodicDATRN:
    """Rhythmic DATRN for wiping and stirring patterns.

    The pattern is expressed around its centre ``m`` and normalised per axis by its
    half-range ``h`` (axes with almost no motion keep their absolute offset):
    ``z = (y - m) / h``. The dynamics are DATRN's, ``dz/dt = -z + f(theta) - tanh(z)``,
    with ``f`` a sum of von Mises kernels ``exp((cos(theta - c) - 1) / sigma^2)`` on the
    phase ``theta = 2 pi t / P``: a stable linear-plus-tanh system driven by a periodic
    input, whose limit cycle is the demonstrated pattern. Centres are K-means centroids of
    the pattern's points on the phase circle; sigma is the mean neighbouring distance.
    """

    def __init__(self, n_centres: int = 30, ridge: float = 1e-6):
        if n_centres < 3:
            raise ValueError(f"n_centres must be >= 3, got {n_centres}")
        self.n_centres = n_centres
        self.ridge = ridge

    @staticmethod
    def estimate_period(t: np.ndarray, y: np.ndarray) -> float:
        """Period from the first strong peak of the pattern's autocorrelation."""
        t, y = _check_demo(t, y)
        x = y - y.mean(0)
        n = x.shape[0]
        ac = np.zeros(n)
        for j in range(x.shape[1]):
            f = np.fft.rfft(x[:, j], 2 * n)
            ac += np.fft.irfft(f * np.conj(f))[:n]
        ac /= max(ac[0], 1e-18)
        ac = ac / (n - np.arange(n)) * n          # unbiased, so later peaks are not shrunk
        below = np.nonzero(ac < 0)[0]
        if below.size == 0:
            raise ValueError("no periodicity found in the demonstration; pass period=")
        lag = below[0] + int(np.argmax(ac[below[0]: n // 2 + 1])) if below[0] < n // 2 else None
        if lag is None:
            raise ValueError("the demonstration holds less than two cycles; pass period=")
        return float(lag * np.mean(np.diff(t)))

    def fit(self, t: np.ndarray, y: np.ndarray, period: float | None = None) -> "PeriodicDATRN":
        """Learn a rhythmic pattern from ``t`` (N,), ``y`` (N, n_dims); ``period`` in seconds or estimated."""
        t, y = _check_demo(t, y)
        period = self.estimate_period(t, y) if period is None else float(period)
        if period <= 0:
            raise ValueError(f"period must be > 0, got {period}")
        centre = 0.5 * (y.max(0) + y.min(0))
        half = 0.5 * (y.max(0) - y.min(0))
        active = half > 1e-3 * max(float(half.max()), 1e-12)
        h = np.where(active, half, 1.0)
        z = (y - centre) / h
        tau = t - t[0]
        dt = np.diff(tau)
        zdot = np.diff(z, axis=0) / dt[:, None]
        zk = z[:-1]
        theta = (2 * np.pi * tau[:-1] / period) % (2 * np.pi)
        pts = np.column_stack([np.cos(theta), np.sin(theta), zk])
        # K-means on the circle: centroids' angles are the centres
        k = self.n_centres
        c = pts[np.linspace(0, len(pts) - 1, k, endpoint=False).round().astype(int)].copy()
        for _ in range(25):
            lab = ((pts[:, None, :] - c[None]) ** 2).sum(-1).argmin(1)
            for i in range(k):
                sel = lab == i
                if sel.any():
                    c[i] = pts[sel].mean(0)
        ang = np.sort(np.arctan2(c[:, 1], c[:, 0]) % (2 * np.pi))
        gaps = np.diff(np.concatenate([ang, ang[:1] + 2 * np.pi]))
        sigma = float(max(gaps.mean(), 1e-3))
        phi = self._kernels(theta, ang, sigma)
        f = zdot + zk + np.tanh(zk)
        a = phi.T @ phi
        a[np.diag_indices_from(a)] += self.ridge * max(float(np.trace(a)) / a.shape[0], 1e-12)
        self.weights_ = np.linalg.solve(a, phi.T @ f)
        self.centres_, self.sigma_, self.period_ = ang, sigma, period
        self.centre_, self.half_range_, self.active_ = centre, h, active
        self.n_dims_ = y.shape[1]
        self.dt_ = float(np.mean(dt))
        self.z0_ = z[0]
        return self

    @staticmethod
    def _kernels(theta: np.ndarray, c: np.ndarray, sigma: float) -> np.ndarray:
        return np.exp((np.cos(theta[:, None] - c[None, :]) - 1.0) / sigma**2)

    def rollout(self, centre: np.ndarray | None = None, extent: float | np.ndarray | None = None,
                n_cycles: float = 2.0, period: float | None = None,
                dt: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Replay the pattern around ``centre``, scaled to ``extent``.

        ``extent`` is a scalar (the largest half-range becomes it: the radius of a stir
        circle) or a per-axis half-size (the wiped area's half width and depth); the
        demonstrated size by default. ``period`` re-times a cycle.
        """
        if not hasattr(self, "weights_"):
            raise RuntimeError("PeriodicDATRN is not fitted; call fit(t, y) first")
        centre = self.centre_ if centre is None else np.asarray(centre, float).reshape(self.n_dims_)
        h = self.half_range_
        if extent is None:
            size = h
        elif np.ndim(extent) == 0:
            size = h * (float(extent) / max(float(h[self.active_].max()), 1e-12))
        else:
            size = np.asarray(extent, float).reshape(self.n_dims_)
        size = np.where(self.active_, size, 1.0)   # inactive axes keep their absolute offsets
        period = self.period_ if period is None else float(period)
        ratio = self.period_ / period
        dt = self.dt_ / ratio if dt is None else float(dt)
        n = int(round(n_cycles * period / dt))
        t = np.arange(n + 1) * dt
        theta = 2 * np.pi * t / period
        drive = self._kernels(theta % (2 * np.pi), self.centres_, self.sigma_) @ self.weights_
        z = np.empty((n + 1, self.n_dims_))
        z[0] = self.z0_
        for k in range(n):
            zk = z[k]
            z[k + 1] = zk + dt * ratio * (-zk + drive[k] - np.tanh(zk))
        y = centre + z * size
        return t, y
