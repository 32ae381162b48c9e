"""``instruct2act world demo TASK``: one task run by the scripted oracle, with its success checks."""
from __future__ import annotations

import argparse
import json
import time

from .errors import WorldError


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

    from .scripted import run_task
    from .world import World

    t0 = time.perf_counter()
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
