"""The demonstration library: end-effector paths each primitive's DATRN learns from.

The paper records a demonstration by guiding the arm and logging the end effector.
Here a demonstration is recorded the same way on the simulated Gen3: the arm is
driven along a smooth path through scripted waypoints (the PD tracker of
``control``), and the *measured* tool position (from the joint encoders through the
kinematics, as a real arm's TF would give it) is logged. A CSV logged on a real arm
can be imported instead. Either way the file is the library's CSV format:

    # name: approach
    # source: ...            (provenance lines, '#' comments)
    t,x,y,z[,tilt]
    0.000000,0.450000,...

``t`` in seconds from 0, positions in metres in the robot's base frame, ``tilt``
(pouring only) in radians: the tool's rotation away from its starting orientation.
The built-in scripts (``SCRIPTS``) reproduce the shipped files:
``instruct2act demos record NAME`` for each name, and ``PROVENANCE.md`` beside them.
"""
from __future__ import annotations

import argparse
import csv
import hashlib
import io
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["Demo", "DemoError", "SCRIPTS", "DEMO_DIR", "load", "names", "save", "record", "import_csv",
           "record_main", "import_main"]

DEMO_DIR = Path(__file__).with_name("demos")
MIN_POINTS, MAX_POINTS = 400, 900


class DemoError(ValueError):
    """A bad demonstration file, column, waypoint list or unknown name."""

    exit_code = 2


@dataclass(frozen=True)
class Demo:
    name: str
    t: np.ndarray                       # (N,) s
    y: np.ndarray                       # (N, 3) m, base frame
    tilt: np.ndarray | None = None      # (N,) rad, pouring only
    periodic: bool = False
    provenance: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class Script:
    """Waypoints (x, y, z[, tilt_deg]) driven through by a smooth path in ``duration`` seconds.

    A periodic script's waypoints are one closed cycle (the last equals the first) lasting
    ``duration``; it is driven ``cycles + 1`` times and the first cycle, the arm getting up
    to speed, is not logged.
    """

    waypoints: tuple[tuple[float, ...], ...]
    duration: float
    description: str
    periodic: bool = False
    rate: float = 200.0                 # Hz of the log
    cycles: int = 3


def _circle(centre, radius, n=12):
    a = np.linspace(0, 2 * np.pi, n + 1)
    return tuple((centre[0] + radius * np.cos(x), centre[1] + radius * np.sin(x), centre[2]) for x in a)


def _wipe(centre, half_x, half_y, strokes):
    """Zig-zag strokes across y while stepping along x, then back: one closed cycle."""
    pts = [(centre[0] - half_x + 2 * half_x * i / strokes, centre[1] + (half_y if i % 2 else -half_y), centre[2])
           for i in range(strokes + 1)]
    return tuple(pts + pts[-2::-1])


SCRIPTS: dict[str, Script] = {
    "approach": Script(((0.42, 0.12, 0.36), (0.50, 0.05, 0.28), (0.55, 0.0, 0.20), (0.55, 0.0, 0.12),
                        (0.55, 0.0, 0.08)), 3.5, "approach from above: forward and down, then a vertical descent"),
    "transport": Script(((0.50, -0.20, 0.12), (0.50, -0.15, 0.22), (0.50, 0.0, 0.27), (0.50, 0.15, 0.22),
                         (0.50, 0.20, 0.12)), 3.5, "transport arc: lift, carry sideways, lower"),
    "place": Script(((0.55, 0.10, 0.26), (0.55, 0.10, 0.16), (0.55, 0.10, 0.09), (0.55, 0.10, 0.07)),
                    2.8, "place descent: fast, then slowing down onto the surface"),
    "pour": Script(((0.50, 0.0, 0.22, 0.0), (0.50, 0.02, 0.20, 45.0), (0.50, 0.04, 0.19, 95.0),
                    (0.50, 0.04, 0.19, 95.0), (0.50, 0.02, 0.21, 40.0), (0.50, 0.0, 0.25, 0.0)),
                   6.0, "tilt-and-return: tilt the held bottle over the glass, hold, tilt back, lift", rate=140.0),
    "wipe": Script(_wipe((0.52, 0.0, 0.06), 0.06, 0.04, 4), 4.5,
                   "wipe pattern: zig-zag strokes across the surface and back, 3 cycles", periodic=True,
                   rate=60.0),
    "stir": Script(_circle((0.55, 0.0, 0.14), 0.03), 1.6, "stir circle: a 3 cm circle, 3 turns",
                   periodic=True, rate=150.0),
}

DOWN = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])   # tool z pointing down


# -- files ------------------------------------------------------------------------------------------------
def names() -> list[str]:
    return sorted(p.stem for p in DEMO_DIR.glob("*.csv"))


def load(name_or_path: str | Path) -> Demo:
    """A library demonstration by name, or any file in the library's CSV format."""
    path = Path(name_or_path)
    if path.suffix != ".csv":
        path = DEMO_DIR / f"{name_or_path}.csv"
        if not path.is_file():
            raise DemoError(f"unknown demonstration '{name_or_path}' (valid: {', '.join(names())})")
    if not path.is_file():
        raise DemoError(f"{path}: no such file")
    prov, rows = {}, []
    for line in path.read_text().splitlines():
        if line.startswith("#"):
            key, _, value = line[1:].partition(":")
            prov[key.strip()] = value.strip()
        elif line.strip():
            rows.append(line)
    reader = csv.reader(rows)
    header = [h.strip() for h in next(reader, [])]
    if header[:4] != ["t", "x", "y", "z"]:
        raise DemoError(f"{path}: header must start with t,x,y,z, got {','.join(header)}")
    try:
        data = np.array([[float(v) for v in r] for r in reader])
    except ValueError as exc:
        raise DemoError(f"{path}: non-numeric value ({exc})") from exc
    tilt = data[:, header.index("tilt")] if "tilt" in header else None
    _check(path, data[:, 0], data[:, 1:4])
    return Demo(prov.get("name", path.stem), data[:, 0], data[:, 1:4], tilt,
                prov.get("periodic", "no") == "yes", prov)


def _check(where, t: np.ndarray, y: np.ndarray) -> None:
    if t.size < 4 or np.any(np.diff(t) <= 0):
        raise DemoError(f"{where}: time must be strictly increasing with at least 4 samples")
    if not np.all(np.isfinite(y)):
        raise DemoError(f"{where}: positions contain NaN or infinite values")


def save(demo: Demo, path: Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    buf = io.StringIO()
    for k, v in {"name": demo.name, "periodic": "yes" if demo.periodic else "no", **demo.provenance}.items():
        buf.write(f"# {k}: {v}\n")
    cols = ["t", "x", "y", "z"] + (["tilt"] if demo.tilt is not None else [])
    buf.write(",".join(cols) + "\n")
    data = np.column_stack([demo.t, demo.y] + ([demo.tilt] if demo.tilt is not None else []))
    for r in data:
        buf.write(",".join(f"{v:.6f}" for v in r) + "\n")
    path.write_text(buf.getvalue())
    return path


# -- recording on the simulated arm ------------------------------------------------------------------------
def _path(script: Script, dt: float):
    """A C2 spline through the waypoints (chord-length knots).

    A discrete script is timed by a minimum-jerk law (rest to rest); a periodic one is a
    periodic spline run at a steady rhythm for ``cycles + 1`` cycles.
    """
    from scipy.interpolate import CubicSpline

    w = np.asarray(script.waypoints, float)
    seg = np.linalg.norm(np.diff(w[:, :3], axis=0), axis=1)
    if w.shape[1] > 3:                  # a tilt takes time too (5 cm per radian), and so does a hold
        seg = seg + 0.05 * np.radians(np.abs(np.diff(w[:, 3]))) + 0.02
    seg = seg + 1e-3
    knots = np.concatenate([[0.0], np.cumsum(seg)]) / seg.sum()
    if script.periodic:
        if not np.allclose(w[0], w[-1]):
            raise DemoError("a periodic script's last waypoint must equal its first (one closed cycle)")
        spline = CubicSpline(knots, w, bc_type="periodic")
        total = script.duration * (script.cycles + 1)
        t = np.arange(int(round(total / dt)) + 1) * dt
        return t, spline((t / script.duration) % 1.0)
    spline = CubicSpline(knots, w, bc_type="clamped")
    t = np.arange(int(round(script.duration / dt)) + 1) * dt
    s = t / script.duration
    return t, spline(10 * s**3 - 15 * s**4 + 6 * s**5)


def _tilt_rotation(r0: np.ndarray, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    rx = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])     # about the base x axis
    return rx @ r0


def record(name: str, script: Script, gui: bool = False, progress: bool = True) -> Demo:
    """Drive the simulated Gen3 along ``script`` and log the measured tool position (and tilt)."""
    import pybullet as p
    from tqdm import tqdm

    from ..worlds.robot import HOME, Gen3
    from .control import CartesianTracker, Limits, PDGains, TrajectoryReference, rotation_error

    dt = 1.0 / 240.0
    t_ref, ref = _path(script, dt)
    has_tilt = ref.shape[1] > 3
    cid = p.connect(p.GUI if gui else p.DIRECT)
    try:
        p.setGravity(0, 0, -9.81, physicsClientId=cid)
        p.setTimeStep(dt, physicsClientId=cid)
        robot = Gen3(cid)
        q0 = robot.kin.ik(ref[0, :3], DOWN, q0=HOME)
        robot.reset(q0)
        tilt_of = (lambda tr: np.radians(np.interp(tr, t_ref, ref[:, 3]))) if has_tilt else (lambda tr: 0.0)
        tracker = CartesianTracker(robot.kin, TrajectoryReference(t_ref, ref[:, :3]),
                                   rotation=lambda tr: _tilt_rotation(DOWN, tilt_of(tr)),
                                   gains=PDGains(kp=8.0, kr=6.0),
                                   limits=Limits.gen3(kin=robot.kin, linear_speed=0.3, angular_speed=1.5),
                                   eps=0.001, eps_rot=0.01)
        t_log, y_log, tilt_log = [], [], []
        start_log = script.duration if script.periodic else 0.0     # periodic: skip the run-up cycle
        end = t_ref[-1] + (0.0 if script.periodic else 2.0)
        for k in tqdm(range(int(end / dt) + 1), desc=f"record {name}", unit="tick", disable=not progress):
            q = robot.q
            tk = k * dt
            if tk >= start_log + len(t_log) / script.rate - 1e-9:
                pose = robot.kin.fk(q)
                t_log.append(tk - start_log)
                y_log.append(pose[:3, 3])
                tilt_log.append(np.linalg.norm(rotation_error(pose[:3, :3], DOWN)))
            if tracker.done:
                break
            robot.command_velocities(tracker.step(q, robot.dq, tk))
            p.stepSimulation(physicsClientId=cid)
    finally:
        p.disconnect(cid)
    t, y = np.array(t_log), np.array(y_log)
    prov = {"source": "recorded on the simulated Gen3 (PyBullet): measured tool_frame position through the "
                      "pinocchio kinematics while the PD tracker followed scripted waypoints",
            "description": script.description,
            "waypoints": ";".join(",".join(f"{v:g}" for v in w) for w in script.waypoints),
            "duration_s": f"{script.duration:g}", "rate_hz": f"{script.rate:g}"}
    if script.periodic:
        prov["period_s"] = f"{script.duration:g}"
        prov["cycles"] = str(script.cycles)
    return Demo(name, t, y, np.array(tilt_log) if has_tilt else None, script.periodic, prov)


# -- importing a real arm's log ----------------------------------------------------------------------------
def import_csv(path: Path, name: str, columns: dict[str, str], time_scale: float = 1.0,
               position_scale: float = 1.0, points: int | None = None) -> Demo:
    """A CSV logged on a real arm -> a library demonstration.

    ``columns`` maps ``t``, ``x``, ``y``, ``z`` (and optionally ``tilt``) to the log's column
    names; ``time_scale`` / ``position_scale`` convert to seconds / metres (e.g. 1e-3 for
    ms or mm); ``points`` resamples uniformly in time (the library keeps 400-900).
    """
    path = Path(path)
    if not path.is_file():
        raise DemoError(f"{path}: no such file")
    raw = path.read_bytes()
    lines = [ln for ln in raw.decode("utf-8", "replace").splitlines() if ln.strip() and not ln.startswith("#")]
    reader = csv.DictReader(lines)
    header = reader.fieldnames or []
    for key in ("t", "x", "y", "z"):
        if key not in columns:
            raise DemoError(f"--columns: missing '{key}=COLUMN' (the log's columns: {', '.join(header)})")
    for key, col in columns.items():
        if key not in ("t", "x", "y", "z", "tilt"):
            raise DemoError(f"--columns: unknown key '{key}' (valid: t, x, y, z, tilt)")
        if col not in header:
            raise DemoError(f"{path}: no column '{col}' for {key} (columns: {', '.join(header)})")
    rows = list(reader)
    try:
        data = {k: np.array([float(r[c]) for r in rows]) for k, c in columns.items()}
    except (TypeError, ValueError) as exc:
        raise DemoError(f"{path}: non-numeric value in a selected column ({exc})") from exc
    t = (data["t"] - data["t"][0]) * time_scale
    y = np.column_stack([data["x"], data["y"], data["z"]]) * position_scale
    tilt = data.get("tilt")
    _check(path, t, y)
    if points is not None:
        if not MIN_POINTS <= points <= MAX_POINTS:
            raise DemoError(f"--points {points}: the library keeps {MIN_POINTS}-{MAX_POINTS} points")
        tn = np.linspace(0.0, t[-1], points)
        y = np.column_stack([np.interp(tn, t, y[:, j]) for j in range(3)])
        tilt = None if tilt is None else np.interp(tn, t, tilt)
        t = tn
    prov = {"source": f"imported from a log of a real arm: {path.name}",
            "sha256": hashlib.sha256(raw).hexdigest(),
            "columns": ",".join(f"{k}={v}" for k, v in columns.items()),
            "time_scale": f"{time_scale:g}", "position_scale": f"{position_scale:g}"}
    return Demo(name, t, y, tilt, False, prov)


# -- commands ----------------------------------------------------------------------------------------------
def _parse_waypoints(text: str) -> tuple[tuple[float, ...], ...]:
    try:
        pts = tuple(tuple(float(v) for v in w.split(",")) for w in text.split(";") if w.strip())
    except ValueError as exc:
        raise DemoError(f"--waypoints: '{text}' is not 'x,y,z;x,y,z;...' in metres ({exc})") from exc
    if len(pts) < 2 or any(len(w) not in (3, 4) for w in pts):
        raise DemoError("--waypoints: need at least two waypoints of x,y,z (or x,y,z,tilt_deg)")
    return pts


def record_main(argv: list[str], prog: str) -> int:
    parser = argparse.ArgumentParser(
        prog=prog, description="Record a demonstration on the simulated Gen3 by driving it through waypoints.")
    parser.add_argument("name", help=f"demonstration name; a built-in script for {', '.join(SCRIPTS)}")
    parser.add_argument("--waypoints", help="'x,y,z;x,y,z;...' (m, base frame; optional 4th value: tilt in deg)")
    parser.add_argument("--duration", type=float, help="seconds along the path (default: the script's, or 3)")
    parser.add_argument("--periodic", action="store_true", help="a rhythmic pattern (wipe, stir)")
    parser.add_argument("--rate", type=float, help="log rate in Hz (default 200)")
    parser.add_argument("--out", help="output CSV (default: the library's demos/NAME.csv)")
    parser.add_argument("--gui", action="store_true", help="watch it in the PyBullet GUI")
    args = parser.parse_args(argv)
    if args.waypoints:
        script = Script(_parse_waypoints(args.waypoints), args.duration or 3.0, "scripted waypoints",
                        args.periodic, args.rate or 200.0)
    elif args.name in SCRIPTS:
        base = SCRIPTS[args.name]
        script = Script(base.waypoints, args.duration or base.duration, base.description, base.periodic,
                        args.rate or base.rate)
    else:
        raise DemoError(f"no built-in script '{args.name}' (valid: {', '.join(SCRIPTS)}); give --waypoints")
    if script.duration <= 0:
        raise DemoError(f"--duration must be > 0, got {script.duration}")
    demo = record(args.name, script, gui=args.gui)
    cmd = f"instruct2act demos record {' '.join(argv)}"
    demo = Demo(demo.name, demo.t, demo.y, demo.tilt, demo.periodic, {**demo.provenance, "command": cmd})
    out = save(demo, Path(args.out) if args.out else DEMO_DIR / f"{args.name}.csv")
    print(f"{out}: {demo.t.size} points over {demo.t[-1]:.2f} s")
    return 0


def import_main(argv: list[str], prog: str) -> int:
    parser = argparse.ArgumentParser(prog=prog, description="Import a CSV logged on a real arm as a demonstration.")
    parser.add_argument("csv", help="the arm's log")
    parser.add_argument("--name", required=True, help="demonstration name")
    parser.add_argument("--columns", default="t=t,x=x,y=y,z=z",
                        help="mapping of t,x,y,z[,tilt] to the log's columns (default t=t,x=x,y=y,z=z)")
    parser.add_argument("--time-unit", choices=("s", "ms", "us", "ns"), default="s")
    parser.add_argument("--position-unit", choices=("m", "mm"), default="m")
    parser.add_argument("--points", type=int, help=f"resample to this many points ({MIN_POINTS}-{MAX_POINTS})")
    parser.add_argument("--out", help="output CSV (default: the library's demos/NAME.csv)")
    args = parser.parse_args(argv)
    columns = {}
    for item in args.columns.split(","):
        key, sep, col = item.partition("=")
        if not sep or not col:
            raise DemoError(f"--columns: '{item}' is not KEY=COLUMN")
        columns[key.strip()] = col.strip()
    ts = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "ns": 1e-9}[args.time_unit]
    ps = {"m": 1.0, "mm": 1e-3}[args.position_unit]
    demo = import_csv(Path(args.csv), args.name, columns, ts, ps, args.points)
    demo = Demo(demo.name, demo.t, demo.y, demo.tilt, False,
                {**demo.provenance, "command": f"instruct2act demos import {' '.join(argv)}"})
    out = save(demo, Path(args.out) if args.out else DEMO_DIR / f"{args.name}.csv")
    print(f"{out}: {demo.t.size} points over {demo.t[-1]:.2f} s")
    return 0
