"""`instruct2act bench datrn`: DATRN (the project's task-frame form and the paper's
equation as written) against DMP, DMP+GA and movement_primitives' DMP.

On the 30 LASA handwriting shapes and the project's discrete robot demonstrations
(``primitives/demos``, reported in mm under ``robot_demos``), per shape and method:

- aligned MSE: the reproduction's position MSE against the demonstration after the best
  time shift of at most ``ALIGN`` samples, searched the same way for every method over the
  same core samples, so no method's time-labelling convention (movement_primitives returns
  its positions one sample ahead of its time vector) decides the ranking; per axis too;
- path error: the mean distance from the reproduced points to the demonstrated path
  (a polyline), which ignores timing altogether;
- endpoint error of the reproduction, and of a rollout to a goal shifted by 20 % of the
  start-goal distance, perpendicular to the start-goal line;
- the fit time (best of three).

Every method gets 50 weights per dimension (DATRN: its two networks together; DMP+GA: at
most 50) and runs in this process on the same data. The peer is configured from each
demonstration: execution time = its duration, dt = its mean step.
"""
from __future__ import annotations

import argparse
import json
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from .datrn import DATRN
from .dmp import DMP
from .dmp_ga import DMPGA

METHODS = ("datrn", "datrn_paper", "dmp", "dmp_ga", "movement_primitives_dmp")
N_WEIGHTS = 50
GOAL_SHIFT = 0.2
ALIGN = 3          # samples: the time shift searched for every method's best alignment
HOW = (f"aligned MSE: position MSE after the best time shift of at most {ALIGN} samples (same search, "
       "same samples for every method); path error: mean distance from the reproduced points to the "
       "demonstrated path; end error: distance between the reproduction's and the demonstration's last point")


class BenchError(ValueError):
    exit_code = 2


@dataclass
class Result:
    mse: float                # after the best alignment (see ``aligned_mse``)
    mse_axis: list[float]
    shift: int                # the best shift, in samples (positive: the reproduction runs late)
    mse_unaligned: float
    path_err: float
    endpoint_err: float
    fit_s: float
    shifted_err: float        # fraction of the shifted task's start-goal distance
    shifted_err_abs: float    # in the data's units
    y_fit: np.ndarray = field(repr=False)
    y_shift: np.ndarray = field(repr=False)


def _interp(t_src: np.ndarray, y_src: np.ndarray, t: np.ndarray) -> np.ndarray:
    return np.column_stack([np.interp(t, t_src, y_src[:, j]) for j in range(y_src.shape[1])])


def aligned_mse(y_hat: np.ndarray, y: np.ndarray, max_shift: int = ALIGN) -> tuple[float, np.ndarray, int]:
    """(MSE, per-axis MSE, shift) of ``y_hat`` against ``y`` at the shift in -max_shift..max_shift
    samples that fits best; every shift is scored on the same core samples of ``y``."""
    n = len(y)
    core = y[max_shift:n - max_shift]
    best = (np.inf, None, 0)
    for s in range(-max_shift, max_shift + 1):
        err = ((y_hat[max_shift + s:n - max_shift + s] - core) ** 2).mean(0)
        if err.mean() < best[0]:
            best = (float(err.mean()), err, s)
    return best


def path_error(y_hat: np.ndarray, y: np.ndarray, chunk: int = 256) -> float:
    """Mean distance from the points of ``y_hat`` to the polyline through ``y``."""
    a, ab = y[:-1], np.diff(y, axis=0)
    ab2 = np.maximum((ab * ab).sum(1), 1e-18)
    out = []
    for i in range(0, len(y_hat), chunk):
        p = y_hat[i:i + chunk, None, :]
        t = np.clip(((p - a) * ab).sum(-1) / ab2, 0.0, 1.0)
        out.append(np.linalg.norm(p - (a + t[..., None] * ab), axis=-1).min(1))
    return float(np.concatenate(out).mean())


def shifted_goal(y: np.ndarray, fraction: float = GOAL_SHIFT) -> np.ndarray:
    """The goal moved by ``fraction`` of the start-goal distance, perpendicular to that line."""
    d = y[0] - y[-1]
    dist = float(np.linalg.norm(d))
    u = d / dist
    e = np.eye(y.shape[1])[int(np.argmin(np.abs(u)))]
    n = e - (e @ u) * u
    return y[-1] + fraction * dist * n / np.linalg.norm(n)


class _Peer:
    """movement_primitives' DMP configured from the demonstration."""

    def __init__(self):
        from movement_primitives.dmp import DMP as MPDMP  # needs pytransform3d
        self._cls = MPDMP

    def fit(self, t: np.ndarray, y: np.ndarray) -> "_Peer":
        self.t = t
        self.m = self._cls(n_dims=y.shape[1], execution_time=float(t[-1] - t[0]),
                           dt=float(np.mean(np.diff(t))), n_weights_per_dim=N_WEIGHTS)
        self.m.imitate(t - t[0], y)
        return self

    def rollout(self, start: np.ndarray, goal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        self.m.configure(start_y=start, goal_y=goal)
        tp, yp = self.m.open_loop()
        return self.t, _interp(tp, yp, self.t)


def _builders(ga_population: int, ga_generations: int, seed: int) -> dict[str, Callable[[], object]]:
    return {
        "datrn": lambda: DATRN(n_centres=N_WEIGHTS),
        "datrn_paper": lambda: DATRN(n_centres=N_WEIGHTS, task_frame=False),
        "dmp": lambda: DMP(n_basis=N_WEIGHTS),
        "dmp_ga": lambda: DMPGA(population=ga_population, generations=ga_generations,
                                max_basis=N_WEIGHTS, seed=seed),
        "movement_primitives_dmp": _Peer,
    }


def evaluate(method: str, build: Callable[[], object], t: np.ndarray, y: np.ndarray, repeats: int = 3) -> Result:
    """Fit (best of ``repeats`` timings for the fast learners), reproduce, and shift the goal."""
    n = 1 if method == "dmp_ga" else repeats
    fit_s = np.inf
    for _ in range(n):
        model = build()
        t0 = time.perf_counter()
        model.fit(t, y)
        fit_s = min(fit_s, time.perf_counter() - t0)
    _, y_fit = model.rollout(y[0], y[-1])
    mse, axis, shift = aligned_mse(y_fit, y)
    g2 = shifted_goal(y)
    _, y_shift = model.rollout(y[0], g2)
    abs_err = float(np.linalg.norm(y_shift[-1] - g2))
    return Result(mse, axis.tolist(), shift, float(((y_fit - y) ** 2).mean()), path_error(y_fit, y),
                  float(np.linalg.norm(y_fit[-1] - y[-1])), float(fit_s),
                  abs_err / float(np.linalg.norm(y[0] - g2)), abs_err, y_fit, y_shift)


def _evaluate_all(items, methods, builders, bar) -> tuple[list[dict], dict]:
    rows, curves = [], {}
    for name, t, y in items:
        row = {"name": name, "n_points": int(t.size)}
        curves[name] = {"t": t, "y": y, "goal_shifted": shifted_goal(y)}
        for m in methods:
            bar.set_postfix_str(f"{name} {m}")
            r = evaluate(m, builders[m], t, y)
            row[f"{m}_mse"] = r.mse
            row[f"{m}_mse_axis"] = r.mse_axis
            row[f"{m}_shift"] = r.shift
            row[f"{m}_mse_unaligned"] = r.mse_unaligned
            row[f"{m}_path_err"] = r.path_err
            row[f"{m}_endpoint_err"] = r.endpoint_err
            row[f"{m}_fit_s"] = r.fit_s
            row[f"{m}_shifted_goal_endpoint_err"] = r.shifted_err
            row[f"{m}_shifted_goal_endpoint_err_abs"] = r.shifted_err_abs
            curves[name][m] = (r.y_fit, r.y_shift)
            bar.update()
        rows.append(row)
    return rows, curves


def run(shapes: list[str], methods: tuple[str, ...] = METHODS, ga_population: int = 16,
        ga_generations: int = 10, demo_index: int = 0, seed: int = 0, progress: bool = True,
        robot_demos: bool = True) -> dict:
    """Benchmark ``methods`` on the given LASA shapes (and the robot demos); the JSON report plus curves."""
    from tqdm import tqdm

    from . import demos as library
    from .lasa import load_demo

    builders = _builders(ga_population, ga_generations, seed)
    unknown = [m for m in methods if m not in builders]
    if unknown:
        raise BenchError(f"unknown method(s) {', '.join(unknown)} (valid: {', '.join(METHODS)})")
    lasa = [(n, d.t, d.y) for n, d in ((n, load_demo(n, demo_index)) for n in shapes)]
    robot = []
    if robot_demos:   # discrete robot demonstrations, in mm so the figures read like LASA's
        robot = [(n, d.t, d.y * 1e3) for n, d in ((n, library.load(n)) for n in library.names())
                 if not d.periodic]
    bar = tqdm(total=(len(lasa) + len(robot)) * len(methods), desc="bench datrn", unit="fit", disable=not progress)
    rows, curves = _evaluate_all(lasa, methods, builders, bar)
    report = summarise(rows, methods)
    if robot:
        robot_rows, robot_curves = _evaluate_all(robot, methods, builders, bar)
        report["robot_demos"] = summarise(robot_rows, methods, dataset="robot_demos")
    bar.close()
    return {"report": report, "curves": curves, "robot_curves": robot_curves if robot else {}}


def summarise(rows: list[dict], methods: tuple[str, ...], dataset: str = "lasa") -> dict:
    summary = {}
    for m in methods:
        col = {k: np.array([r[f"{m}_{k}"] for r in rows], dtype=float)
               for k in ("mse", "mse_unaligned", "path_err", "endpoint_err", "fit_s", "shifted_goal_endpoint_err")}
        axis = np.array([r[f"{m}_mse_axis"] for r in rows])
        shifts = [int(r[f"{m}_shift"]) for r in rows]
        summary[m] = {"mse_median": float(np.median(col["mse"])), "mse_mean": float(col["mse"].mean()),
                      "mse_unaligned_median": float(np.median(col["mse_unaligned"])),
                      "path_err_median": float(np.median(col["path_err"])),
                      "path_err_mean": float(col["path_err"].mean()),
                      "endpoint_err_median": float(np.median(col["endpoint_err"])),
                      "fit_s_median": float(np.median(col["fit_s"])),
                      "shifted_goal_endpoint_err_median": float(np.median(col["shifted_goal_endpoint_err"])),
                      "shifted_goal_endpoint_err_max": float(col["shifted_goal_endpoint_err"].max()),
                      "shift_counts": {str(k): shifts.count(k) for k in sorted(set(shifts))},
                      "mse_axis_mean": axis.mean(0).tolist(), "mse_axis_median": np.median(axis, 0).tolist(),
                      "mse_axis_q25": np.percentile(axis, 25, axis=0).tolist(),
                      "mse_axis_q75": np.percentile(axis, 75, axis=0).tolist()}
    report = {"dataset": dataset, "units": {"mse": "mm^2", "path_err": "mm", "endpoint_err": "mm", "fit_s": "s",
                                           "shifted_goal_endpoint_err": "fraction of start-goal distance"},
              "metrics": HOW, "align_max_shift": ALIGN,
              "goal_shift": GOAL_SHIFT, "weights_per_dim": N_WEIGHTS, "methods": summary, "shapes": rows}
    for m in methods:
        if m != "datrn" and "datrn" in methods:
            report[f"datrn_beats_{m}"] = int(sum(r["datrn_mse"] < r[f"{m}_mse"] for r in rows))
            report[f"datrn_beats_{m}_path"] = int(sum(r["datrn_path_err"] < r[f"{m}_path_err"] for r in rows))
    return report


def table(report: dict, title: str = "LASA") -> str:
    """A readable terminal table: per-shape aligned MSE and path error, then the per-method summary."""
    methods = list(report["methods"])
    w = max(len(m) for m in methods) + 2
    head = "shape".ljust(18) + "".join(m.rjust(w) for m in methods)
    lines = [f"{title}: aligned position MSE per shape (mm^2) | path error (mm)", head]
    for r in report["shapes"]:
        lines.append(r["name"].ljust(18) + "".join(f"{r[m + '_mse']:{w}.2e}" for m in methods))
        lines.append("".ljust(18) + "".join(f"{r[m + '_path_err']:{w}.4g}" for m in methods))   # .4g: a diverged rollout stays one column
    lines += ["", "method".ljust(w + 2) + "aligned mse median / mean".rjust(26) + "path err med".rjust(14)
              + "end err med".rjust(13) + "fit median".rjust(13)
              + "shifted-goal end err, % (median / max)".rjust(40)]
    for m, s in report["methods"].items():
        lines.append(m.ljust(w + 2) + f"{s['mse_median']:15.2e} / {s['mse_mean']:.2e}"
                     + f"{s['path_err_median']:11.4g} mm{s['endpoint_err_median']:10.4g} mm"
                     + f"{s['fit_s_median'] * 1e3:10.2f} ms"
                     + f"{100 * s['shifted_goal_endpoint_err_median']:26.4g} / {100 * s['shifted_goal_endpoint_err_max']:.4g}")
    n = len(report["shapes"])
    for k, v in report.items():
        if k.startswith("datrn_beats_") and not k.endswith("_path"):
            other = k[len("datrn_beats_"):]
            lines.append(f"DATRN aligned MSE below {other} on {v} of {n} shapes; "
                         f"path error below on {report[k + '_path']} of {n}")
    lines.append("best shifts (samples, count): " + "; ".join(
        f"{m} " + ", ".join(f"{s}: {c}" for s, c in report["methods"][m]["shift_counts"].items()) for m in methods))
    lines.append(report["metrics"])
    if "robot_demos" in report:
        lines += ["", table(report["robot_demos"], "robot demonstrations (in mm)")]
    return "\n".join(lines)


COLOURS = ("tab:red", "tab:orange", "tab:blue", "tab:green", "tab:purple")


def _overlays(plt, report: dict, curves: dict, path: Path, three_d: bool = False) -> Path:
    methods = list(report["methods"])
    colours = dict(zip(methods, COLOURS))
    names = [r["name"] for r in report["shapes"]]
    cols = min(6, len(names))
    rows = int(np.ceil(len(names) / cols))
    fig = plt.figure(figsize=(3 * cols, 3 * rows))
    for i, name in enumerate(names):
        ax = fig.add_subplot(rows, cols, i + 1, **({"projection": "3d"} if three_d else {}))
        c = curves[name]
        xyz = slice(0, 3 if three_d else 2)
        ax.plot(*c["y"][:, xyz].T, color="k", lw=2.5, alpha=0.35, label="demonstration")
        for m in methods:
            ax.plot(*c[m][0][:, xyz].T, color=colours[m], lw=1, label=m)
        if "datrn" in c:
            ax.plot(*c["datrn"][1][:, xyz].T, color=colours["datrn"], lw=1, ls="--", label="datrn, shifted goal")
            ax.plot(*c["goal_shifted"][xyz, None], "x", color=colours["datrn"])
        ax.set_title(name, fontsize=9)
        if three_d:                 # a cube around the data, so millimetre wiggles do not look like metres
            pts = np.vstack([c["y"], c["datrn"][1]]) if "datrn" in c else c["y"]
            mid, half = (pts.max(0) + pts.min(0)) / 2, (pts.max(0) - pts.min(0)).max() / 2
            ax.set(xlim=(mid[0] - half, mid[0] + half), ylim=(mid[1] - half, mid[1] + half),
                   zlim=(mid[2] - half, mid[2] + half))
        else:
            ax.set_aspect("equal", "datalim")
        ax.tick_params(labelsize=6)
    handles, labels = fig.axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def _axis_bars(plt, report: dict, path: Path, title: str) -> Path:
    methods = list(report["methods"])
    fig, ax = plt.subplots(figsize=(6, 3.5))
    n_axes = len(report["methods"][methods[0]]["mse_axis_median"])
    width = 0.8 / len(methods)
    for i, (m, colour) in enumerate(zip(methods, COLOURS)):
        s = report["methods"][m]
        x = np.arange(n_axes) + (i - (len(methods) - 1) / 2) * width
        med = np.array(s["mse_axis_median"])
        err = np.array([med - np.array(s["mse_axis_q25"]), np.array(s["mse_axis_q75"]) - med])
        ax.bar(x, med, width, yerr=err, capsize=3, color=colour, label=m)
    ax.set_xticks(np.arange(n_axes), ["XYZ"[k] if k < 3 else str(k) for k in range(n_axes)])
    ax.set_yscale("log")
    ax.set_ylabel("position MSE (mm$^2$)\nmedian, quartiles")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def plot(result: dict, out_dir: Path) -> list[Path]:
    """Trajectory overlays per shape and per-axis MSE bars (the paper's two figures), LASA and robot demos."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    report = result["report"]
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = [_overlays(plt, report, result["curves"], out_dir / "datrn_overlays.png"),
             _axis_bars(plt, report, out_dir / "datrn_axis_mse.png", "LASA, per axis")]
    if "robot_demos" in report:
        paths += [_overlays(plt, report["robot_demos"], result["robot_curves"],
                            out_dir / "datrn_overlays_robot.png", three_d=True),
                  _axis_bars(plt, report["robot_demos"], out_dir / "datrn_axis_mse_robot.png",
                             "robot demonstrations, per axis")]
    return paths


def main(argv: list[str], prog: str) -> int:
    from .lasa import shape_names

    parser = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0])
    parser.add_argument("--json", metavar="OUT", help="also write the figures as JSON to OUT")
    parser.add_argument("--shapes", help="comma-separated LASA shape names (default: all 30)")
    parser.add_argument("--demo", type=int, default=0, help="which of a shape's 7 demonstrations (default 0)")
    parser.add_argument("--methods", default=",".join(METHODS), help=f"comma-separated subset of {', '.join(METHODS)}")
    parser.add_argument("--ga-population", type=int, default=16, help="DMP+GA population (default 16)")
    parser.add_argument("--ga-generations", type=int, default=10, help="DMP+GA generations (default 10)")
    parser.add_argument("--plots", metavar="DIR", default="runs/bench_datrn",
                        help="folder for the overlay and per-axis figures (default runs/bench_datrn)")
    parser.add_argument("--no-plots", action="store_true", help="skip the figures")
    parser.add_argument("--no-robot-demos", action="store_true", help="LASA only, not the project's robot demos")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)

    valid = shape_names()
    shapes = valid if not args.shapes else [s.strip() for s in args.shapes.split(",") if s.strip()]
    bad = [s for s in shapes if s not in valid]
    if bad:
        raise BenchError(f"--shapes: unknown LASA shape(s) {', '.join(bad)} (valid: {', '.join(valid)})")
    methods = tuple(m.strip() for m in args.methods.split(",") if m.strip())
    result = run(shapes, methods, args.ga_population, args.ga_generations, args.demo, args.seed,
                 robot_demos=not args.no_robot_demos)
    report = result["report"]
    print(table(report))
    if not args.no_plots:
        for p in plot(result, Path(args.plots)):
            print(f"figure: {p}")
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps(report, indent=1))
        print(f"json: {args.json}")
    return 0
