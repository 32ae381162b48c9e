"""Mission files (``../shared/spec/interfaces.md``): parsed once, at the edge, into typed objects.

Everything is checked before anything moves: the keys, the world (the scene loader validates
its overrides), exactly one of ``instruction`` / ``plan`` / ``tree``, every step's syntax,
primitive and arity, every argument an object the world knows (or ``table``, ``person``,
``?``). Errors name the file, the line where known and what is wrong; they exit 2.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import yaml

TOP_KEYS = ("name", "world", "instruction", "plan", "tree", "answers", "expect")
WORLD_KEYS = ("scene", "seed", "objects", "dirt", "hand_over", "table", "only")
SLOTS = ("object", "target", "confirm")
COMPOSITES = ("sequence", "selector", "parallel")
DECORATORS = ("retry", "timeout", "inverter")
STEP_RE = re.compile(r"([a-z][a-z0-9_]*)\((.*)\)\Z")
ARG_RE = re.compile(r"[a-z][a-z0-9_]*\Z|\?\Z")


class MissionError(ValueError):
    exit_code = 2


@dataclass
class Node:
    """A tree node: a leaf (``step``), a composite or a decorator, with its file line."""

    kind: str                          # "step", one of COMPOSITES or DECORATORS
    line: int | None = None
    step: str | None = None
    children: list["Node"] = field(default_factory=list)
    params: dict = field(default_factory=dict)

    def steps(self) -> list[str]:
        return [self.step] if self.kind == "step" else [s for c in self.children for s in c.steps()]


@dataclass
class Mission:
    path: Path
    name: str
    scene: str
    seed: int
    overrides: dict
    instruction: str | None = None
    plan: list[str] | None = None
    tree: Node | None = None
    answers: dict[str, str] = field(default_factory=dict)
    expect: list[str] | None = None


def _lines(text: str) -> dict[tuple, int]:
    """Line (1-based) of every node, keyed by its path of keys and indices."""
    out: dict[tuple, int] = {}

    def walk(node, path):
        out[path] = node.start_mark.line + 1
        if isinstance(node, yaml.MappingNode):
            for k, v in node.value:
                walk(v, path + (k.value,))
        elif isinstance(node, yaml.SequenceNode):
            for i, v in enumerate(node.value):
                walk(v, path + (i,))
    root = yaml.compose(text)
    if root is not None:
        walk(root, ())
    return out


def parse_step(step, where: str) -> tuple[str, list[str]]:
    if not isinstance(step, str):
        raise MissionError(f"{where}: a step is a string like 'grasp(can)', got {step!r}")
    m = STEP_RE.match(step.strip())
    if not m:
        raise MissionError(f"{where}: malformed step '{step}' (expected name(arg, arg, ...), e.g. 'move(can, tray)')")
    args = [a.strip() for a in m.group(2).split(",")] if m.group(2).strip() else []
    bad = [a for a in args if not ARG_RE.match(a)]
    if bad:
        raise MissionError(f"{where}: malformed step '{step}': bad argument {bad[0]!r}")
    return m.group(1), args


def load(path: str | Path, registry=None) -> Mission:
    """Read and validate a mission file; raises MissionError (exit 2) with file and line."""
    from instruct2act.worlds.errors import WorldError
    from instruct2act.worlds.scene import load_scene

    p = Path(path)
    if not p.is_file():
        raise MissionError(f"{p}: no such mission file")
    text = p.read_text()
    try:
        raw = yaml.safe_load(text)
        lines = _lines(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        at = f" line {mark.line + 1}:" if mark is not None else ""
        raise MissionError(f"{p}:{at} not valid YAML ({getattr(exc, 'problem', None) or exc})") from None
    if raw is None:
        raise MissionError(f"{p}: the mission file is empty")
    if not isinstance(raw, dict):
        raise MissionError(f"{p}: a mission is a mapping of {', '.join(TOP_KEYS)}")

    def at(*keys) -> str:
        line = lines.get(tuple(keys))
        return f"{p}: line {line}" if line else f"{p}"

    unknown = [k for k in raw if k not in TOP_KEYS]
    if unknown:
        raise MissionError(f"{at(unknown[0])}: unknown key '{unknown[0]}' (valid: {', '.join(TOP_KEYS)})")
    if "world" not in raw:
        raise MissionError(f"{p}: missing key 'world' (e.g. world: {{scene: tabletop, seed: 0}})")
    given = [k for k in ("instruction", "plan", "tree") if k in raw]
    if len(given) != 1:
        raise MissionError(f"{p}: a mission has exactly one of instruction, plan or tree"
                           + (f" (got {', '.join(given)})" if given else ""))
    world = raw["world"] or {}
    if not isinstance(world, dict):
        raise MissionError(f"{at('world')}: world is a mapping (scene, seed and scene overrides)")
    bad = [k for k in world if k not in WORLD_KEYS]
    if bad:
        raise MissionError(f"{at('world', bad[0])}: world.{bad[0]}: unknown key (valid: {', '.join(WORLD_KEYS)})")
    seed = world.get("seed", 0)
    if not isinstance(seed, int) or isinstance(seed, bool):
        raise MissionError(f"{at('world', 'seed')}: world.seed must be an integer, got {seed!r}")
    scene = world.get("scene", "tabletop")
    overrides = {k: v for k, v in world.items() if k not in ("scene", "seed")}
    try:
        spec = load_scene(str(scene), overrides or None)
    except WorldError as exc:
        raise MissionError(f"{at('world')}: {exc}") from None
    present = set(spec.objects)

    m = Mission(p, str(raw.get("name") or p.stem), str(scene), seed, overrides)
    if "instruction" in raw:
        if not isinstance(raw["instruction"], str) or not raw["instruction"].strip():
            raise MissionError(f"{at('instruction')}: instruction must be a non-empty string")
        m.instruction = raw["instruction"].strip()
    elif "plan" in raw:
        if not isinstance(raw["plan"], list) or not raw["plan"]:
            raise MissionError(f"{at('plan')}: plan is a non-empty list of steps like 'reach(can)'")
        m.plan = [s.strip() if isinstance(s, str) else s for s in raw["plan"]]
        for i, s in enumerate(m.plan):
            check_step(s, at("plan", i), registry, present)
    else:
        m.tree = _node(raw["tree"], ("tree",), at, registry, present)
    answers = raw.get("answers") or {}
    if not isinstance(answers, dict):
        raise MissionError(f"{at('answers')}: answers is a mapping of slot: value (slots {', '.join(SLOTS)})")
    # YAML reads a bare yes / no as a boolean
    answers = {str(k): ("yes" if v is True else "no" if v is False else str(v)) for k, v in answers.items()}
    for k, v in answers.items():
        check_answer(k, v, at("answers", k), present)
    m.answers = answers
    if "expect" in raw:
        exp = raw["expect"]
        if not isinstance(exp, list) or not all(isinstance(e, str) for e in exp):
            raise MissionError(f"{at('expect')}: expect is a list of checks like 'on(can, tray)'")
        from instruct2act.worlds.world import CHECKS
        for i, e in enumerate(exp):
            name = e.split("(")[0].strip()
            if name not in CHECKS:
                raise MissionError(f"{at('expect', i)}: unknown check '{e}' (valid: {', '.join(CHECKS)})")
        m.expect = exp
    return m


def check_answer(slot: str, value: str, where: str, present) -> None:
    if slot not in SLOTS:
        raise MissionError(f"{where}: unknown answer slot '{slot}' (valid: {', '.join(SLOTS)})")
    if slot == "confirm":
        if value not in ("yes", "no"):
            raise MissionError(f"{where}: confirm is yes or no, got '{value}'")
    elif value not in present and value not in ("table", "person"):
        raise MissionError(f"{where}: {slot}={value}: not an object of this world "
                           f"(valid: {', '.join(sorted(present))}, table, person)")


def check_step(step, where: str, registry, present) -> None:
    name, args = parse_step(step, where)
    if registry is None:
        from instruct2act.primitives.registry import discover
        registry = discover()
    cls = registry.primitives.get(name)
    if cls is None:
        raise MissionError(f"{where}: unknown primitive '{name}' in '{step}' "
                           f"(registered: {', '.join(sorted(registry.primitives))})")
    if len(args) != len(cls.ARGS):
        raise MissionError(f"{where}: {step}: {name} takes {len(cls.ARGS)} argument(s) "
                           f"({', '.join(a.name + ':' + a.kind for a in cls.ARGS) or 'none'})")
    for a, spec in zip(args, cls.ARGS):
        if a == "?":
            continue
        if spec.kind == "person" and a != "person":
            raise MissionError(f"{where}: {step}: '{a}' is not a person (write person)")
        if spec.kind == "table" and a != "table":
            raise MissionError(f"{where}: {step}: '{a}' is not the table (write table)")
        if a not in present and a not in ("table", "person"):
            raise MissionError(f"{where}: {step}: unknown object '{a}' "
                               f"(this world has: {', '.join(sorted(present))})")


def _node(raw, path: tuple, at, registry, present) -> Node:
    where = at(*path)
    line = int(where.rsplit(" ", 1)[-1]) if "line" in where else None
    if isinstance(raw, str):
        check_step(raw, where, registry, present)
        return Node("step", line, step=raw.strip())
    if not isinstance(raw, dict) or len(raw) != 1:
        raise MissionError(f"{where}: a tree node is a step string or a mapping with one key "
                           f"({', '.join(COMPOSITES + DECORATORS)})")
    (kind, body), = raw.items()
    if kind in ("sequence", "selector"):
        if not isinstance(body, list) or not body:
            raise MissionError(f"{where}: {kind} takes a non-empty list of nodes")
        return Node(kind, line, children=[_node(c, path + (kind, i), at, registry, present) for i, c in enumerate(body)])
    if kind == "parallel":
        if not isinstance(body, dict) or set(body) - {"policy", "children"} or "children" not in body:
            raise MissionError(f"{where}: parallel takes {{policy: all|one, children: [...]}}")
        policy = body.get("policy", "all")
        if policy not in ("all", "one"):
            raise MissionError(f"{where}: parallel policy is all or one, got {policy!r}")
        kids = body["children"]
        if not isinstance(kids, list) or not kids:
            raise MissionError(f"{where}: parallel children is a non-empty list of nodes")
        return Node(kind, line, params={"policy": policy},
                    children=[_node(c, path + (kind, "children", i), at, registry, present) for i, c in enumerate(kids)])
    if kind in ("retry", "timeout"):
        key = "times" if kind == "retry" else "seconds"
        if not isinstance(body, dict) or set(body) != {key, "child"}:
            raise MissionError(f"{where}: {kind} takes {{{key}: N, child: NODE}}")
        n = body[key]
        if not isinstance(n, (int, float)) or isinstance(n, bool) or n <= 0:
            raise MissionError(f"{where}: {kind}.{key} must be a positive number, got {n!r}")
        return Node(kind, line, params={key: n}, children=[_node(body["child"], path + (kind, "child"), at, registry, present)])
    if kind == "inverter":
        return Node(kind, line, children=[_node(body, path + (kind,), at, registry, present)])
    raise MissionError(f"{where}: unknown tree node '{kind}' (valid: {', '.join(COMPOSITES + DECORATORS)})")
