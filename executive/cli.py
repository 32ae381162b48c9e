"""The `instruct2act` command.

Each sub-command lives in the module that owns it and is imported only when it
runs, so `instruct2act parse` never loads PyBullet and `--help` loads nothing
heavy. A handler has the signature ``handler(argv: list[str], prog: str) -> int``
and builds its own argparse parser with ``prog`` so its ``--help`` is complete.

Errors meant for the user (bad file, unknown object, malformed argument) are
exceptions carrying an ``exit_code`` attribute; they are printed as one line,
never as a traceback. Any project package can define such an exception without
importing this module.
"""
from __future__ import annotations

import argparse
import importlib
import sys
from typing import Callable, Sequence

# name -> (module:function, one-line help). Nested dicts are command groups.
COMMANDS: dict[str, object] = {
    "run": ("instruct2act.executive.run:run_main", "run a mission file: parse, compile the tree, tick it in the world, judge the checks"),
    "tree": ("instruct2act.executive.run:tree_main", "print a mission's compiled behaviour tree without running it"),
    "replay": ("instruct2act.executive.run:replay_main", "step through a recorded run's tree, tick by tick, from its log"),
    "parse": ("instruct2act.parser.cli:parse_main", "turn an instruction into a plan (JSON with --json)"),
    "primitives": ("instruct2act.executive.primitives_cmd:main", "list the registered primitives, their arguments and the distribution providing each"),
    "world": {
        "demo": ("instruct2act.worlds.cli:demo_main",
                 "run a task in the PyBullet world with the scripted oracle controller"),
    },
    "train": {
        "parser": ("instruct2act.parser.train:main", "train the instruction parser (reproduces the shipped weights)"),
        "detector": ("instruct2act.perception.train:main", "train the YOLOv8-n detector on rendered wrist frames"),
    },
    "bench": {
        "world": ("instruct2act.worlds.bench:main", "real-time factor and camera frame time of the world"),
        "datrn": ("instruct2act.primitives.bench_datrn:main", "DATRN vs DMP, DMP+GA and movement_primitives on LASA"),
        "leaves": ("instruct2act.primitives.bench_leaves:main",
                   "every plan template done by the built-in leaves in the physics world, 5 seeds of a split each"),
        "dirt": ("instruct2act.primitives.bench_dirt:main",
                 "the dirt finder as the wipe leaf uses it: found, recall, centre error on wide tables"),
        "parser": ("instruct2act.parser.bench:main", "the parser comparison table on the test split and the dev set"),
        "parser-generalisation": ("instruct2act.parser.research.generalisation:main",
                                  "compare parser designs on phrasings their training never saw (not the test split)"),
        "perception": ("instruct2act.perception.bench:main",
                       "detector mAP, 3-D localisation error and time per frame on held-out renders"),
        "tasks": ("instruct2act.executive.bench_tasks:main",
                  "the paper's experiment: every task on every object, tables laid anywhere, dev or test split"),
    },
    "demos": {
        "record": ("instruct2act.primitives.demos:record_main", "record a demonstration on the simulated arm from waypoints"),
        "import": ("instruct2act.primitives.demos:import_main", "import a CSV logged on a real arm as a demonstration"),
    },
}

EXIT_BAD_INPUT = 2


def _resolve(spec: str) -> Callable[[list[str], str], int]:
    module_name, _, func = spec.partition(":")
    module = importlib.import_module(module_name)
    return getattr(module, func)


def _group_help(prog: str, group: dict[str, object]) -> str:
    width = max(len(k) for k in group) + 2
    lines = [f"usage: {prog} <command> [options]", "", "commands:"]
    for name, entry in group.items():
        desc = entry[1] if isinstance(entry, tuple) else "(" + ", ".join(entry) + ")"
        lines.append(f"  {name.ljust(width)}{desc}")
    lines += ["", f"Run '{prog} <command> --help' for a command's options."]
    return "\n".join(lines)


def _dispatch(argv: list[str], prog: str, group: dict[str, object]) -> int:
    if not argv or argv[0] in ("-h", "--help"):
        print(_group_help(prog, group))
        return 0 if argv else EXIT_BAD_INPUT
    if argv[0] == "--version" and prog == "instruct2act":
        from importlib.metadata import version

        print(f"instruct2act {version('instruct2act')}")
        return 0
    name, rest = argv[0], argv[1:]
    if name not in group:
        valid = ", ".join(group)
        print(f"{prog}: error: unknown command '{name}' (valid: {valid})", file=sys.stderr)
        return EXIT_BAD_INPUT
    entry = group[name]
    if isinstance(entry, dict):
        return _dispatch(rest, f"{prog} {name}", entry)
    handler = _resolve(entry[0])
    return int(handler(rest, f"{prog} {name}") or 0)


def main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    try:
        code = _dispatch(args, "instruct2act", COMMANDS)
    except KeyboardInterrupt:
        print("instruct2act: interrupted", file=sys.stderr)
        code = 130
    except Exception as exc:  # noqa: BLE001 - only errors that declare an exit code are the user's
        exit_code = getattr(exc, "exit_code", None)
        if exit_code is None:
            raise
        print(f"instruct2act: error: {exc}", file=sys.stderr)
        code = int(exit_code)
    if argv is None:
        sys.exit(code)
    return code


def add_common_json(parser: argparse.ArgumentParser) -> None:
    """`--json OUT` as every benchmark takes it."""
    parser.add_argument("--json", metavar="OUT", help="also write the figures as JSON to OUT")


if __name__ == "__main__":
    main()
