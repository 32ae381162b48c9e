"""DMP+GA: a genetic algorithm over the DMP's hyper-parameters, the paper's tuned baseline.

The genome is ``(n_basis, alpha_z, alpha_x, width)`` (``beta_z = alpha_z / 4``). Each
individual is a :class:`~instruct2act.primitives.dmp.DMP` fitted to the demonstration
and scored by its reproduction MSE; selection is by tournament, crossover blends the
parents (BLX-alpha), mutation is Gaussian in the box's units, and the best individuals
survive unchanged (elitism). The winner's DMP is what :meth:`DMPGA.rollout` runs.
"""
from __future__ import annotations

import numpy as np

from .dmp import DMP

__all__ = ["DMPGA", "GENE_BOUNDS"]

# (low, high) per gene: n_basis, alpha_z, alpha_x, width
GENE_BOUNDS = np.array([[10.0, 50.0], [5.0, 80.0], [1.0, 12.0], [0.2, 3.0]])


class DMPGA:
    """Fit a DMP whose hyper-parameters a GA picks; then use it like a DMP.

    Parameters
    ----------
    population, generations : GA budget (``population * generations`` DMP fits).
    max_basis : upper bound of the basis count (the weights per dimension).
    elite : individuals carried over unchanged.
    mutation : standard deviation of the Gaussian mutation, as a fraction of each gene's range.
    seed : RNG seed.
    """

    def __init__(self, population: int = 16, generations: int = 10, max_basis: int = 50,
                 elite: int = 2, mutation: float = 0.15, seed: int = 0):
        if population < 4 or generations < 1:
            raise ValueError(f"need population >= 4 and generations >= 1, got {population}, {generations}")
        self.population = population
        self.generations = generations
        self.max_basis = max_basis
        self.elite = min(elite, population - 1)
        self.mutation = mutation
        self.seed = seed

    def _bounds(self) -> np.ndarray:
        b = GENE_BOUNDS.copy()
        b[0, 1] = self.max_basis
        b[0, 0] = min(b[0, 0], self.max_basis)
        return b

    @staticmethod
    def _build(gene: np.ndarray) -> DMP:
        return DMP(n_basis=int(round(gene[0])), alpha_z=gene[1], alpha_x=gene[2], width=gene[3])

    def _score(self, gene: np.ndarray, t: np.ndarray, y: np.ndarray) -> float:
        try:
            _, yr = self._build(gene).fit(t, y).rollout()
        except (np.linalg.LinAlgError, FloatingPointError, ValueError):
            return np.inf
        mse = float(np.mean((yr - y) ** 2))
        return mse if np.isfinite(mse) else np.inf

    def fit(self, t: np.ndarray, y: np.ndarray) -> "DMPGA":
        t = np.asarray(t, float).ravel()
        y = np.asarray(y, float)
        y = y[:, None] if y.ndim == 1 else y
        rng = np.random.default_rng(self.seed)
        b = self._bounds()
        lo, hi = b[:, 0], b[:, 1]
        pop = lo + rng.random((self.population, 4)) * (hi - lo)
        pop[0] = [min(50.0, hi[0]), 25.0, 4.0, 1.0]          # the textbook setting competes too
        with np.errstate(all="ignore"):
            fit = np.array([self._score(g, t, y) for g in pop])
            self.history_ = [float(fit.min())]
            for _ in range(self.generations - 1):
                order = np.argsort(fit)
                children = [pop[i].copy() for i in order[: self.elite]]
                while len(children) < self.population:
                    p1, p2 = (self._tournament(rng, pop, fit) for _ in range(2))
                    alpha = 0.3
                    low, high = np.minimum(p1, p2), np.maximum(p1, p2)
                    ext = (high - low) * alpha
                    child = rng.uniform(low - ext, high + ext)
                    child += rng.normal(0.0, self.mutation, 4) * (hi - lo) * (rng.random(4) < 0.5)
                    children.append(np.clip(child, lo, hi))
                pop = np.array(children)
                fit = np.array([self._score(g, t, y) for g in pop])
                self.history_.append(float(fit.min()))
        best = pop[int(np.argmin(fit))]
        self.gene_ = best
        self.params_ = {"n_basis": int(round(best[0])), "alpha_z": float(best[1]),
                        "alpha_x": float(best[2]), "width": float(best[3])}
        self.dmp_ = self._build(best).fit(t, y)
        self.weights_ = self.dmp_.weights_
        return self

    @staticmethod
    def _tournament(rng: np.random.Generator, pop: np.ndarray, fit: np.ndarray, k: int = 3) -> np.ndarray:
        idx = rng.choice(len(pop), size=k, replace=False)
        return pop[idx[np.argmin(fit[idx])]]

    def rollout(self, start: np.ndarray | None = None, goal: np.ndarray | None = None,
                duration: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        if not hasattr(self, "dmp_"):
            raise RuntimeError("DMPGA is not fitted; call fit(t, y) first")
        return self.dmp_.rollout(start, goal, duration)

    def reset(self, start: np.ndarray, goal: np.ndarray) -> None:
        self.dmp_.reset(start, goal)

    def step(self, y: np.ndarray, t: float, dt: float, goal: np.ndarray | None = None) -> np.ndarray:
        return self.dmp_.step(y, t, dt, goal)
