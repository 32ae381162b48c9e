"""``instruct2act world demo TASK``: one task run by the scripted oracle, with its success checks."""
from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
import time

from .errors import WorldError


@contextlib.contextmanager
def _quiet_stdout(active: bool):
    """Send file descriptor 1 to /dev/null (C-level prints included) while active."""
    if not active:
        yield
        return
    sys.stdout.flush()
    saved = os.dup(1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)


def demo_main(argv: list[str], prog: str) -> int:
    """Run TASK with the oracle (true poses, IK, joint-space moves); 0 when every check passes, else 1."""
    from .scripted import TASKS

    parser = argparse.ArgumentParser(
        prog=prog, description="Run one task in the PyBullet tabletop world with the scripted oracle controller "
                               "(true object poses, IK and joint-space moves; no perception, no learning) "
                               "and print its success checks.")
    parser.add_argument("task", help=f"one of: {', '.join(TASKS)}")
    parser.add_argument("--seed", type=int, default=0, help="scene seed (default 0)")
    parser.add_argument("--scene", default="tabletop", help="scene name or YAML file (default tabletop)")
    parser.add_argument("--gui", action="store_true", help="show the PyBullet GUI")
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    args = parser.parse_args(argv)
    if args.task not in TASKS:
        raise WorldError(f"world demo: unknown task '{args.task}' (valid: {', '.join(TASKS)})")

    t0 = time.perf_counter()
    # PyBullet's C code prints banners to stdout; keep stdout clean for --json
    with _quiet_stdout(args.json):
        from .scripted import run_task
        from .world import World

        with World(args.scene, seed=args.seed, gui=args.gui) as w:
            ok, values, reason = run_task(w, args.task)
            sim_s = w.t
    wall_s = time.perf_counter() - t0
    if args.json:
        print(json.dumps({"task": args.task, "seed": args.seed, "success": ok, "checks": values,
                          "failure": reason, "sim_s": round(sim_s, 3), "wall_s": round(wall_s, 3)}))
    else:
        for name, value in values.items():
            print(f"  {name:34s} {value}")
        print(f"{args.task} (seed {args.seed}): {'success' if ok else 'FAILED'}"
              + (f" - {reason}" if reason else "") + f"  [sim {sim_s:.1f} s, wall {wall_s:.1f} s]")
    return 0 if ok else 1
