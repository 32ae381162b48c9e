"""The sub-action grammar: steps, task templates, chains, plan strings and their validation.

Pure Python, no third-party imports. A *plan* is a list of step strings such as
``"move(can, box)"``; it is built from a *chain* of at most three *frames*, each a
task template with its slot values (``Frame("pick_place", o="can", d="box")``).
The parser's decoders enumerate the chains this module allows (:func:`skeletons`),
so whatever they output is a valid plan by construction; :func:`validate_plan`
is the independent check used on data and on output.
"""
from __future__ import annotations

import itertools
import re
from dataclasses import dataclass, field
from functools import lru_cache

from instruct2act.parser.errors import PlanError

ACTIONS: tuple[str, ...] = ("reach", "grasp", "lift", "move", "tilt", "place", "release",
                            "give", "wipe", "stir", "retract")
OBJECTS: tuple[str, ...] = ("bottle", "glass", "mug", "bowl", "spoon", "sponge", "tray",
                            "plate", "box", "can", "apple", "marker")
MISSING = "?"
#: Every value an argument can take, in a fixed order (the models' argument vocabulary).
VALUES: tuple[str, ...] = OBJECTS + ("table", "person", MISSING)

# Sensible arguments (plans.md, "Rules").
POUR_FROM = frozenset({"bottle", "glass", "mug", "bowl", "can", MISSING})
POUR_INTO = frozenset({"glass", "mug", "bowl", MISSING})
STIR_IN = frozenset({"bowl", "mug", "glass", MISSING})
STIR_TOOLS = frozenset({"spoon", "marker"})
CLEAN_TOOLS = frozenset({"sponge"})
PLACE_ON = frozenset({"tray", "plate", "box", "bowl", "table", MISSING})
PLACE_IN_CUP = frozenset({"mug", "glass"})  # only for a spoon or a marker
LONG_THIN = frozenset({"spoon", "marker"})
MOVABLE = frozenset(OBJECTS) | {MISSING}

# Task templates: slot names and the step patterns over them. Constants are written as-is.
TEMPLATES: dict[str, tuple[tuple[str, ...], tuple[tuple[str, tuple[str, ...]], ...]]] = {
    "pick_up": (("o",), (("reach", ("o",)), ("grasp", ("o",)), ("lift", ("o",)))),
    "pick_place": (("o", "d"), (("reach", ("o",)), ("grasp", ("o",)), ("lift", ("o",)),
                                ("move", ("o", "d")), ("place", ("o", "d")), ("release", ("o",)),
                                ("retract", ()))),
    "pour": (("o", "c"), (("reach", ("o",)), ("grasp", ("o",)), ("lift", ("o",)),
                          ("move", ("o", "c")), ("tilt", ("o", "c")), ("place", ("o", "table")),
                          ("release", ("o",)), ("retract", ()))),
    "pour_put": (("o", "c", "d"), (("reach", ("o",)), ("grasp", ("o",)), ("lift", ("o",)),
                                   ("move", ("o", "c")), ("tilt", ("o", "c")), ("move", ("o", "d")),
                                   ("place", ("o", "d")), ("release", ("o",)), ("retract", ()))),
    "stir": (("t", "c"), (("reach", ("t",)), ("grasp", ("t",)), ("lift", ("t",)),
                          ("move", ("t", "c")), ("stir", ("c",)), ("release", ("t",)),
                          ("retract", ()))),
    "clean": (("t",), (("reach", ("t",)), ("grasp", ("t",)), ("wipe", ("table",)),
                       ("release", ("t",)), ("retract", ()))),
    "give": (("o",), (("reach", ("o",)), ("grasp", ("o",)), ("lift", ("o",)),
                      ("move", ("o", "person")), ("give", ("o", "person")), ("release", ("o",)),
                      ("retract", ()))),
}
TASKS: tuple[str, ...] = tuple(TEMPLATES)
DEFAULT_TOOL = {"stir": "spoon", "clean": "sponge"}
MAX_CHAIN = 3
MAX_STEPS = 27  # three nine-step templates
CONSTANTS = frozenset({"table", "person"})

_STEP_RE = re.compile(r"^([a-z]+)\(([^()]*)\)$")


@dataclass(frozen=True)
class Frame:
    """One task template with its slot values, e.g. ``Frame("pour", {"o": "bottle", "c": "mug"})``."""

    task: str
    args: dict[str, str] = field(default_factory=dict)

    def __hash__(self) -> int:  # dict field: hash by content
        return hash((self.task, tuple(sorted(self.args.items()))))

    def steps(self) -> list[str]:
        slots, pattern = TEMPLATES[self.task]
        vals = {s: self.args.get(s, DEFAULT_TOOL.get(self.task, MISSING) if s == "t" else MISSING)
                for s in slots}
        return [format_step(a, [vals.get(x, x) for x in xs]) for a, xs in pattern]


def format_step(action: str, args: list[str] | tuple[str, ...]) -> str:
    """``format_step("move", ["can", "box"]) -> "move(can, box)"``."""
    return f"{action}({', '.join(args)})"


def parse_step(step: str) -> tuple[str, tuple[str, ...]]:
    """``"move(can, box)" -> ("move", ("can", "box"))``; raises :class:`PlanError` when malformed."""
    m = _STEP_RE.match(step.strip())
    if not m or m.group(1) not in ACTIONS:
        raise PlanError(f"malformed step {step!r} (expected action(arg, ...) with action one of "
                        f"{', '.join(ACTIONS)})")
    inner = m.group(2).strip()
    args = tuple(a.strip() for a in inner.split(",")) if inner else ()
    for a in args:
        if a not in VALUES:
            raise PlanError(f"unknown argument {a!r} in step {step!r} (valid: {', '.join(VALUES)})")
    return m.group(1), args


def chain_steps(frames: list[Frame] | tuple[Frame, ...]) -> list[str]:
    """The plan of a chain: the templates' steps concatenated (each keeps its own retract)."""
    return [s for f in frames for s in f.steps()]


def frame_ok(frame: Frame) -> bool:
    """Whether a frame's slot values are sensible for its template (plans.md, "Rules")."""
    a = frame.args
    slots, _ = TEMPLATES.get(frame.task, ((), ()))
    if frame.task not in TEMPLATES or set(a) - set(slots):
        return False
    o, d, c, t = a.get("o", MISSING), a.get("d", MISSING), a.get("c", MISSING), a.get("t")
    if frame.task in ("pick_up", "give"):
        return o in MOVABLE
    if frame.task == "pick_place" or frame.task == "pour_put":
        if frame.task == "pour_put" and (o not in POUR_FROM or c not in POUR_INTO
                                         or d == "table"):
            return False
        ok_d = d in PLACE_ON or (d in PLACE_IN_CUP and o in LONG_THIN | {MISSING})
        return o in MOVABLE and ok_d and (o != d or o == MISSING)
    if frame.task == "pour":
        return o in POUR_FROM and c in POUR_INTO and (o != c or o == MISSING)
    if frame.task == "stir":
        return (t or "spoon") in STIR_TOOLS and c in STIR_IN
    if frame.task == "clean":
        return (t or "sponge") in CLEAN_TOOLS
    return False


def canonical(frames: list[Frame]) -> tuple[list[Frame], list[list[int]]]:
    """A chain in the grammar's own form, and for each template which input frames it holds.

    A pour followed by a put of the poured vessel is one template (plans.md): the pour-then-put,
    or with the table as the put's place the plain pour, whose ``place(o, table)`` already puts
    the vessel back. The decoders read such words as two frames now and then; the generated
    material never says them as a chain (but where the pour's container is ``?``)."""
    out: list[Frame] = []
    held: list[list[int]] = []
    for i, f in enumerate(frames):
        prev = out[-1] if out else None
        if prev and prev.task == "pour" and f.task == "pick_place" and MISSING not in prev.args.values() \
                and f.args["o"] == prev.args["o"]:
            merged = Frame("pour_put", {**prev.args, "d": f.args["d"]})
            if f.args["d"] == "table" or frame_ok(merged):
                out[-1] = prev if f.args["d"] == "table" else merged
                held[-1].append(i)
                continue
        out.append(f)
        held.append([i])
    return out, held


def chain_ok(tasks: tuple[str, ...]) -> bool:
    """At most three templates; pick-up (object left in the gripper) only last."""
    return 0 < len(tasks) <= MAX_CHAIN and all(t != "pick_up" for t in tasks[:-1])


@lru_cache(maxsize=1)
def skeletons() -> tuple[tuple[str, ...], ...]:
    """Every allowed chain of template names, the empty chain (unsupported) first."""
    out: list[tuple[str, ...]] = [()]
    for n in range(1, MAX_CHAIN + 1):
        out += [c for c in itertools.product(TASKS, repeat=n) if chain_ok(c)]
    return tuple(out)


def slot_values(task: str, slot: str) -> tuple[str, ...]:
    """Values a slot may take in a sensible frame (the decoders search only these)."""
    if task == "stir" and slot == "t":
        return tuple(sorted(STIR_TOOLS))
    if task == "clean":
        return ("sponge",)
    if slot == "o":
        return tuple(v for v in VALUES if v in (POUR_FROM if task.startswith("pour") else MOVABLE))
    if slot == "c":
        return tuple(v for v in VALUES if v in (STIR_IN if task == "stir" else POUR_INTO))
    if slot == "d":
        return tuple(v for v in VALUES if v in PLACE_ON | PLACE_IN_CUP
                     and not (task == "pour_put" and v == "table"))
    raise KeyError(slot)


def plan_to_frames(plan: list[str]) -> list[Frame]:
    """Recover the chain of templates behind a plan; raises :class:`PlanError` if none fits."""
    steps = [parse_step(s) for s in plan]
    result = _match(tuple(steps))
    if result is None:
        raise PlanError(f"plan {plan!r} is not a chain of the grammar's templates")
    return result


def _match(steps: tuple) -> list[Frame] | None:
    if not steps:
        return []
    for task, (slots, pattern) in TEMPLATES.items():
        if len(pattern) > len(steps):
            continue
        vals: dict[str, str] = {}
        ok = True
        for (act, xs), (sact, sargs) in zip(pattern, steps):
            if act != sact or len(xs) != len(sargs):
                ok = False
                break
            for x, v in zip(xs, sargs):
                if x in slots:
                    if vals.setdefault(x, v) != v:
                        ok = False
                elif x != v:
                    ok = False
            if not ok:
                break
        if not ok:
            continue
        frame = Frame(task, vals)
        rest = _match(steps[len(pattern):])
        if rest is not None and frame_ok(frame):
            return [frame] + rest
    return None


def validate_plan(plan: list[str], unsupported: bool = False) -> list[Frame]:
    """Check a plan against the grammar; returns its frames or raises :class:`PlanError`."""
    if unsupported:
        if plan:
            raise PlanError("an unsupported instruction has the empty plan")
        return []
    if not plan:
        raise PlanError("a supported instruction needs a non-empty plan")
    frames = plan_to_frames(plan)
    if not chain_ok(tuple(f.task for f in frames)):
        raise PlanError(f"chain {[f.task for f in frames]} breaks the chain rules "
                        f"(at most {MAX_CHAIN} templates, pick-up only last)")
    return frames
