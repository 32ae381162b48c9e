"""`instruct2act run MISSION.yaml` and `instruct2act tree MISSION.yaml`.

One runner owns the clock: each pass it ticks the tree once and steps the physics by one
control period (``World.control_dt``, 60 Hz, four 240 Hz physics steps); no leaf blocks or
steps the world. After the tree ends, the
mission's ``expect`` (default: the checks that follow from the plan's templates) is judged
by the *world's* checks: success only when every one holds. Every run writes
``summary.json`` and ``episode.jsonl`` into ``--log DIR``, also when it fails, halts or is
interrupted (Ctrl-C: the arm holds, exit 130).
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

EXIT_OK, EXIT_FAILED, EXIT_BAD, EXIT_INTERRUPTED = 0, 1, 2, 130


def _answers(pairs: list[str]) -> dict[str, str]:
    from .mission import SLOTS, MissionError

    out = {}
    for p in pairs:
        slot, eq, value = p.partition("=")
        if not eq or slot not in SLOTS or not value:
            raise MissionError(f"--answer {p!r}: expected SLOT=VALUE with SLOT one of {', '.join(SLOTS)}")
        out[slot] = value.strip().lower()
    return out


def build(mission, answers, registry, seed: int | None = None, gui: bool = False, backend: str = "yolo",
          inference: str = "auto"):
    """The world, the robot interface and the compiled tree of ``mission`` (nothing ticked yet)."""
    from instruct2act.primitives.interface import RobotIO
    from instruct2act.worlds.world import World

    from .compile import compile_plan, compile_tree

    world = World(mission.scene, seed=mission.seed if seed is None else seed, gui=gui,
                  overrides=mission.overrides or None)
    io = RobotIO(world, backend=backend, inference=inference)
    objects = list(world.objects)
    if mission.tree is not None:
        root = compile_tree(mission.tree, registry, answers, objects)
    else:
        root = compile_plan(mission.plan, registry, answers, objects)
    return world, io, root


class Episode:
    """``episode.jsonl``: one line per tick, the statuses of the nodes that ran and the tick's events."""

    def __init__(self, path: Path):
        self.f = path.open("w")
        self.last: dict[str, str] = {}

    def tick(self, k: int, t: float, root) -> list[str]:
        statuses, events = {}, []
        for node in root.iterate():
            s = node.status.value
            if s != "INVALID":
                statuses[node.name] = s
            if self.last.get(node.name) != s and s != "INVALID":
                msg = f"{node.name}: {s}" + (f" ({node.feedback_message})" if s == "FAILURE" and node.feedback_message else "")
                events.append(msg)
            self.last[node.name] = s
        self.f.write(json.dumps({"tick": k, "t": round(t, 4), "status": statuses, "events": events}) + "\n")
        return events

    def close(self):
        self.f.close()


class Recorder:
    """``--record FILE.mp4``: the fixed third-person camera at 15 frames per simulated second,
    with the running leaf and the simulated time written on each frame (opencv's writer)."""

    FPS = 15

    def __init__(self, world, path: Path, size: tuple[int, int] = (480, 360)):
        import cv2

        from instruct2act.worlds.camera import ThirdPersonCamera

        path.parent.mkdir(parents=True, exist_ok=True)
        self.cam = ThirdPersonCamera(world.client, *size)
        self.every = max(1, int(round(1.0 / (self.FPS * world.control_dt))))   # ticks per video frame
        self.out = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), self.FPS, size)
        if not self.out.isOpened():
            from .mission import MissionError
            raise MissionError(f"--record {path}: opencv cannot write this video file")

    def tick(self, k: int, t: float, root) -> None:
        if k % self.every:
            return
        import cv2

        from .live import running_step

        img = cv2.cvtColor(self.cam.capture(), cv2.COLOR_RGB2BGR)
        cv2.putText(img, f"{t:6.1f} s  {running_step(root) or ''}", (8, 22), cv2.FONT_HERSHEY_SIMPLEX,
                    0.55, (20, 20, 20), 2, cv2.LINE_AA)
        self.out.write(img)

    def close(self) -> None:
        self.out.release()


def run_mission(mission, given: dict[str, str], registry, log: Path, *, seed: int | None = None,
                gui: bool = False, detector: str = "yolo", inference: str = "auto", timeout: float = 600.0,
                record: Path | None = None,
                view: str = "lines", parser=None, interactive: bool | None = None) -> tuple[int, dict]:
    """Run one mission to its end; returns ``(exit code, summary)`` and writes both logs into ``log``.

    ``view``: ``live`` (the tree redrawn in place), ``lines`` (status changes line by line) or
    ``quiet``. ``parser``: a loaded ``Parser`` to reuse (benchmarks), else one is loaded if the
    mission has an instruction. The runner owns the clock: py_trees' ``BehaviourTree`` ticks
    the root, and its post-tick handler logs the tick, draws, and steps the physics once.
    """
    from py_trees.common import Status
    from py_trees.trees import BehaviourTree

    from .compile import Answers, default_checks, failure_reason
    from .live import LineView, LiveView
    from .mission import check_answer

    import py_trees

    py_trees.blackboard.Blackboard.storage.clear()    # a run starts with nothing located or answered
    log.mkdir(parents=True, exist_ok=True)
    summary = {"mission": mission.name, "success": False, "halted": None, "plan": mission.plan or [],
               "checks": {}, "parse_s": 0.0, "sim_s": 0.0, "wall_s": 0.0}
    w0 = time.perf_counter()
    episode = Episode(log / "episode.jsonl")
    world = video = live = None
    code = EXIT_FAILED
    answers = Answers(given, interactive=interactive)
    try:
        if mission.instruction is not None:
            if parser is None:
                from instruct2act.parser.inference import Parser
                parser = Parser()
            t0 = time.perf_counter()
            res = parser.parse(mission.instruction)
            summary["parse_s"] = round(time.perf_counter() - t0, 4)
            summary["plan"] = res.plan
            if res.unsupported or not res.plan:
                summary["halted"] = f"the instruction is not supported: {res.reason or 'nothing in it the robot can do'}"
                return _finish(summary, log, w0, EXIT_FAILED, view != "quiet")
            mission.plan = res.plan
            if res.uncertain:
                confirm = answers.get("confirm", f"I understood: {', '.join(res.plan)}. Go ahead?", ["yes", "no"])
                if confirm != "yes":
                    summary["halted"] = ("the person did not confirm the uncertain plan" if confirm == "no" else
                                         "the plan is uncertain and nobody confirmed it (--answer confirm=yes)")
                    return _finish(summary, log, w0, EXIT_FAILED, view != "quiet")
        world, io, root = build(mission, answers, registry, seed, gui, detector, inference)
        for slot, value in given.items():
            check_answer(slot, value, f"--answer {slot}", set(world.objects))
        tree = BehaviourTree(root)
        tree.setup(io=io)
        video = Recorder(world, record) if record else None
        lines = LineView() if view == "lines" else None
        live = LiveView() if view == "live" else None
        t_sim0 = world.t
        clock = {"k": 0}

        def after_tick(t: BehaviourTree) -> None:
            k, sim = clock["k"], world.t - t_sim0
            events = episode.tick(k, sim, t.root)
            if video is not None:
                video.tick(k, sim, t.root)
            if live is not None:
                live.update(t.root, sim, time.perf_counter() - w0)
            elif lines is not None:
                lines.events(events, sim)
            if t.root.status == Status.RUNNING:
                world.step(world.control_steps)
                clock["k"] = k + 1

        tree.add_post_tick_handler(after_tick)
        try:
            while True:
                tree.tick()
                if root.status != Status.RUNNING:
                    break
                if world.t - t_sim0 > timeout:
                    io.hold()
                    root.stop(Status.INVALID)
                    summary["halted"] = f"the mission did not finish within {timeout:g} simulated seconds"
                    break
        except KeyboardInterrupt:
            io.hold()
            summary["halted"] = "interrupted"
            code = EXIT_INTERRUPTED
        finally:
            if live is not None:
                live.close(root, world.t - t_sim0, time.perf_counter() - w0)
        summary["sim_s"] = round(world.t - t_sim0, 2)
        if code != EXIT_INTERRUPTED:
            if root.status == Status.FAILURE and summary["halted"] is None:
                summary["halted"] = failure_reason(root) or "a step failed"
            world.step(int(0.5 / world.dt))         # let things settle before the checks
            plan = summary["plan"] or (mission.tree.steps() if mission.tree else [])
            checks = mission.expect or default_checks(_resolved(plan, root))
            values = _evaluate(world, checks)
            summary["checks"] = values
            summary["collisions"] = world.arm_collisions()
            # what the plan does not name should be where it stood: knocking it over is no success
            summary["collateral"] = world.disturbed(_named(plan, root))
            summary["success"] = (summary["halted"] is None and all(values[c] is True for c in checks)
                                  and not summary["collisions"] and not summary["collateral"])
            code = EXIT_OK if summary["success"] else EXIT_FAILED
        return _finish(summary, log, w0, code, view != "quiet")
    except KeyboardInterrupt:           # during parsing or building: nothing moved yet
        summary["halted"] = "interrupted"
        return _finish(summary, log, w0, EXIT_INTERRUPTED, view != "quiet")
    finally:
        episode.close()
        if video is not None:
            video.close()
        if world is not None:
            world.close()
        py_trees.blackboard.Blackboard.storage.clear()    # nothing of this run leaks into the next


def run_main(argv: list[str], prog: str) -> int:
    ap = argparse.ArgumentParser(prog=prog, description=(
        "Run a mission: parse its instruction (if it has one), compile the plan or tree into a "
        "py_trees tree of the registered primitives, tick it against the PyBullet world (one tick, "
        "one 60 Hz control period of four physics steps), then judge the mission's checks with the world's own. Exit 0 success, "
        "1 failed or halted (reason printed), 2 bad input, 130 interrupted."))
    ap.add_argument("mission", help="the mission file (YAML; see missions/)")
    ap.add_argument("--seed", type=int, default=None, help="world seed (default: the mission's)")
    ap.add_argument("--answer", action="append", default=[], metavar="SLOT=VALUE",
                    help="answer an ask-user node ahead of time: object=can, target=box, confirm=yes (repeatable)")
    ap.add_argument("--log", type=Path, default=None, help="folder for summary.json and episode.jsonl "
                                                           "(default: a fresh folder under runs/)")
    ap.add_argument("--no-live", action="store_true", help="print status changes line by line instead of the "
                                                            "live tree (also when stdout is not a terminal)")
    ap.add_argument("--gui", action="store_true", help="open the PyBullet window (needs a display)")
    ap.add_argument("--detector", choices=("yolo", "oracle"), default="yolo",
                    help="the shipped YOLO detector (default) or the ground-truth segmentation oracle (ablations)")
    ap.add_argument("--backend", choices=("auto", "onnx", "openvino", "torch"), default="auto",
                    help="the YOLO detector's inference runtime (default auto: the first installed of "
                         "onnx, openvino, torch, fastest first as bench perception measured them)")
    ap.add_argument("--timeout", type=float, default=600.0, help="simulated seconds before the run halts (default 600)")
    ap.add_argument("--record", type=Path, default=None, metavar="FILE.mp4",
                    help="a third-person video of the run: a fixed camera, 15 frames per simulated second, "
                         "the step in progress written on each frame")
    args = ap.parse_args(argv)

    from instruct2act.primitives.registry import discover

    from .mission import MissionError, load

    if args.gui:
        import os
        if not os.environ.get("DISPLAY") and sys.platform.startswith("linux"):
            raise MissionError("--gui needs a display (DISPLAY is not set); run headless without it")
    registry = discover()
    mission = load(args.mission, registry)
    given = {**mission.answers, **_answers(args.answer)}
    log = args.log or Path("runs") / f"{mission.name}-{datetime.now(timezone.utc):%Y%m%d-%H%M%S}"
    view = "live" if not args.no_live and sys.stdout.isatty() else "lines"
    code, _ = run_mission(mission, given, registry, log, seed=args.seed, gui=args.gui, detector=args.detector,
                          inference=args.backend, timeout=args.timeout, record=args.record, view=view)
    return code


def _evaluate(world, checks: list[str]) -> dict:
    """Each check's value by the world; a check on an object the world lacks is false, not an error."""
    from instruct2act.worlds.errors import WorldError
    from instruct2act.worlds.scripted import evaluate

    out = {}
    for c in checks:
        try:
            out.update(evaluate(world, (c,)))
        except WorldError:
            out[c] = False
    return out


def _named(plan: list[str], root) -> set[str]:
    """The objects a plan (its ``?`` resolved) names as arguments."""
    from .mission import parse_step

    return {a for s in _resolved(plan, root) for a in parse_step(s, "")[1]}


def _resolved(plan: list[str], root) -> list[str]:
    """The plan with ``?`` replaced by what the ask-user nodes were told (for the default checks)."""
    import py_trees
    store = py_trees.blackboard.Blackboard.storage
    out = []
    for s in plan:
        if "?" in s:
            name, _, rest = s.partition("(")
            args = [a.strip() for a in rest.rstrip(")").split(",")] if rest.strip(")") else []
            for k in sorted(x for x in store if x.startswith("/answers/")):
                slot = k.rsplit("/", 1)[-1]
                i = 0 if slot == "object" else 1
                if len(args) > i and args[i] == "?":
                    args[i] = store[k]
            s = f"{name}({', '.join(args)})"
        out.append(s)
    return out


def _finish(summary: dict, log: Path, w0: float, code: int, show: bool = True) -> tuple[int, dict]:
    summary["wall_s"] = round(time.perf_counter() - w0, 2)
    (log / "summary.json").write_text(json.dumps(summary, indent=1))
    if not show:
        return code, summary
    verdict = "success" if summary["success"] else ("halted: " + summary["halted"] if summary["halted"] else "FAILED")
    for name, value in summary["checks"].items():
        print(f"  {name:34s} {value}")
    for hit in summary.get("collisions", []):
        print(f"  collision: {hit}")
    for hit in summary.get("collateral", []):
        print(f"  collateral: {hit}")
    print(f"{summary['mission']}: {verdict}  [sim {summary['sim_s']:.1f} s, wall {summary['wall_s']:.1f} s]  log: {log}")
    return code, summary


def tree_main(argv: list[str], prog: str) -> int:
    ap = argparse.ArgumentParser(prog=prog, description="Print a mission's compiled tree (py_trees' unicode "
                                 "tree, leaves in plan-string form) without running it. An instruction "
                                 "mission is parsed first.")
    ap.add_argument("mission")
    ap.add_argument("--answer", action="append", default=[], metavar="SLOT=VALUE")
    args = ap.parse_args(argv)
    import py_trees

    from instruct2act.primitives.registry import discover
    from instruct2act.worlds.scene import load_scene

    from .compile import Answers, compile_plan, compile_tree
    from .mission import load

    registry = discover()
    m = load(args.mission, registry)
    objects = list(load_scene(m.scene, m.overrides or None).objects)
    answers = Answers({**m.answers, **_answers(args.answer)}, interactive=False)
    if m.instruction is not None:
        from instruct2act.parser.inference import Parser
        res = Parser().parse(m.instruction)
        print(f"{m.instruction!r} -> {', '.join(res.plan) or 'unsupported'}" + (" (uncertain)" if res.uncertain else ""))
        if not res.plan:
            return EXIT_FAILED
        m.plan = res.plan
    root = compile_tree(m.tree, registry, answers, objects) if m.tree else compile_plan(m.plan, registry, answers, objects)
    print(py_trees.display.unicode_tree(root))
    return EXIT_OK


def replay_main(argv: list[str], prog: str) -> int:
    ap = argparse.ArgumentParser(prog=prog, description=(
        "Step through a recorded run from its episode.jsonl: every status change of every node, "
        "with its simulated time; --tick N shows the whole tree's statuses at tick N, --failure "
        "those at the first failure. On a terminal, Enter steps to the next change, f jumps to "
        "the failure, q quits; otherwise everything is printed."))
    ap.add_argument("run_dir", type=Path, help="a run's log folder (holds summary.json and episode.jsonl)")
    ap.add_argument("--tick", type=int, default=None, help="print the statuses at this tick and stop")
    ap.add_argument("--failure", action="store_true", help="print the statuses at the first failure and stop")
    args = ap.parse_args(argv)
    from .mission import MissionError

    ep, summ = args.run_dir / "episode.jsonl", args.run_dir / "summary.json"
    if not ep.is_file() or not summ.is_file():
        raise MissionError(f"{args.run_dir}: not a run log (needs summary.json and episode.jsonl)")
    try:
        summary = json.loads(summ.read_text())
        ticks = [json.loads(line) for line in ep.read_text().splitlines() if line.strip()]
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise MissionError(f"{args.run_dir}: broken log ({exc})") from None
    if not ticks:
        raise MissionError(f"{ep}: the log holds no ticks")

    def show(row):
        print(f"tick {row['tick']}  t = {row['t']:.2f} s")
        for name, status in row["status"].items():
            print(f"  {status:8s} {name}")
    first_fail = next((r for r in ticks if any(": FAILURE" in e for e in r["events"])), None)
    if args.tick is not None or args.failure:
        row = first_fail if args.failure else next((r for r in ticks if r["tick"] == args.tick), None)
        if row is None:
            raise MissionError(f"{ep}: " + ("no failure in this run" if args.failure else
                                            f"no tick {args.tick} (0..{ticks[-1]['tick']})"))
        show(row)
        return EXIT_OK
    interactive = sys.stdin.isatty() and sys.stdout.isatty()
    print(f"{summary.get('mission')}: plan {', '.join(summary.get('plan') or [])}")
    for row in ticks:
        if not row["events"]:
            continue
        for e in row["events"]:
            print(f"[{row['t']:7.2f} s] {e}")
        if interactive:
            key = input("(Enter: next, f: failure, q: quit) ").strip().lower()
            if key == "q":
                return EXIT_OK
            if key == "f" and first_fail is not None:
                show(first_fail)
                return EXIT_OK
    verdict = "success" if summary.get("success") else f"halted: {summary.get('halted')}" if summary.get("halted") else "FAILED"
    print(f"{summary.get('mission')}: {verdict}  [sim {summary.get('sim_s')} s, wall {summary.get('wall_s')} s]")
    return EXIT_OK
