"""``instruct2act bench world``: real-time factor of the tabletop world and camera frame times.

The real-time factor is simulated seconds per wall second, headless, for the full
scene (twelve objects, the bottle's 30 water particles, the dirt, the person), with
the arm sweeping through a joint-space motion above the table the whole time:

* ``physics``: ``World.step`` only (physics plus the world's bookkeeping), after the
  water has come to rest in the bottle;
* ``camera_10hz``: the same with one wrist-camera frame (RGB, depth, segmentation)
  every 0.1 simulated seconds;
* ``water_awake``: physics with the bottle carried and tilted, so every particle
  is moving (the costliest moment of any task).
"""
from __future__ import annotations

import argparse
import json
import math
import statistics
import time

import numpy as np


def _sweep(w, seconds: float, camera_hz: float | None = None) -> float:
    """Simulate ``seconds`` with the arm swinging; returns the real-time factor."""
    q0 = w.robot.q.copy()
    n = int(round(seconds / w.dt))
    every = int(round(1.0 / (camera_hz * w.dt))) if camera_hz else 0
    t0 = time.perf_counter()
    for k in range(n):
        if k % 4 == 0:
            s = k * w.dt
            q = q0.copy()
            q[0] += 0.5 * math.sin(2 * math.pi * s / 4.0)      # swing across the table ...
            q[1] += 0.15 * math.sin(2 * math.pi * s / 3.0)     # ... and up and down
            w.robot.command_positions(q)
        w.step(1)
        if every and k % every == 0:
            w.camera.capture()
    return seconds / (time.perf_counter() - t0)


def _water(seed: int, seconds: float) -> float:
    """Real-time factor while the oracle holds the bottle tilted: all particles awake."""
    from .scripted import Oracle
    from .world import World

    with World("tabletop", seed=seed, camera=None) as w:
        o = Oracle(w)
        o.pick("bottle", lift=0.12)
        T = o.tool()
        qs, q = [], w.robot.q
        for k in range(1, 7):                     # rock the bottle +-40 degrees about the tool axis
            a = math.radians(40 * (-1) ** k)
            Ta = T.copy()
            Ta[:3, :3] = T[:3, :3] @ np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
            q = o.ik(Ta, q)
            qs.append(q)
        t0, s0 = time.perf_counter(), w.t
        while w.t - s0 < seconds:
            for q in qs:
                o.move_q(q, speed=1.0)
        return (w.t - s0) / (time.perf_counter() - t0)


def _frame_ms(w, size: tuple[int, int], n: int) -> float:
    from .camera import Intrinsics, WristCamera

    cam = WristCamera(w.client, w.robot, Intrinsics.gen3(*size))
    cam.capture()                                  # warm-up
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        cam.capture()
        times.append(time.perf_counter() - t0)
    return 1e3 * statistics.median(times)


def main(argv: list[str], prog: str) -> int:
    """Print (and with --json write) the real-time factors and the camera frame times."""
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.split("\n\n")[0] + " Headless (DIRECT).")
    parser.add_argument("--json", metavar="OUT", help="also write the figures as JSON to OUT")
    parser.add_argument("--seconds", type=float, default=10.0, help="simulated seconds per measurement (default 10)")
    parser.add_argument("--frames", type=int, default=30, help="camera frames per resolution (default 30)")
    parser.add_argument("--seed", type=int, default=0, help="scene seed (default 0)")
    args = parser.parse_args(argv)

    from tqdm import tqdm

    from .world import World

    out: dict[str, object] = {"scene": "tabletop", "seed": args.seed, "dt": 1 / 240, "particles": 0}
    steps = tqdm(total=5, desc="bench world", leave=False)
    with World("tabletop", seed=args.seed) as w:
        out["particles"] = len(w.particles)
        w.step(int(2.5 / w.dt))        # the water comes to rest in the bottle (resting bodies sleep)
        out["rtf_physics"] = _sweep(w, args.seconds)
        steps.update()
        out["rtf_camera_10hz"] = _sweep(w, args.seconds, camera_hz=10.0)
        steps.update()
        out["camera_ms_320x240"] = _frame_ms(w, (320, 240), args.frames)
        steps.update()
        out["camera_ms_640x480"] = _frame_ms(w, (640, 480), args.frames)
        steps.update()
    out["rtf_water_awake"] = _water(args.seed, args.seconds)
    steps.update()
    steps.close()
    for k, v in out.items():
        print(f"{k:20s} {v:.4g}" if isinstance(v, float) else f"{k:20s} {v}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=2)
    return 0
