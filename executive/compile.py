"""Plans and mission trees compiled into py_trees trees of the registered primitives.

A plan is cut into its templates (plans.md: each ends with ``retract()``; a pick-up, last,
ends the plan). Each template becomes::

    selector  template k
      sequence (memory)
        ask-user nodes        one per missing slot (``?``), before anything moves
        locate(goal) ...      the goals, located before the grasp (the paper's order); a pour's
                              container is then surveyed around (``survey``), for the forearm's way
        retry x2: sequence    locate(source), reach, grasp: a missed grasp re-locates and tries again
        the remaining steps
      halt                    holds the arm and records the reason the sequence failed

Steps with ``?`` are :class:`Deferred`: the leaf is built when it first runs, from the
answers the ask-user node put on the blackboard. A mission's explicit ``tree:`` maps onto
py_trees' own composites and decorators; the objects its leaves act on are located first.
Every leaf carries its own timeout in simulated time; ``timeout:`` nodes add one.
"""
from __future__ import annotations

import io
import select
import sys

import py_trees
from py_trees.common import Access, Status

from instruct2act.worlds.objects import CATALOGUE

from .mission import Node, parse_step

GOAL_STEPS = {"move": 1, "tilt": 1, "stir": 0, "place": 1}     # step -> index of its goal argument
QUESTIONS = {"object": "Which object should I {verb}?", "target": "Where should it go?"}
VERBS = {"reach": "pick up", "grasp": "pick up", "locate": "find", "stir": "stir", "tilt": "pour into"}


def split_templates(plan: list[str]) -> list[list[str]]:
    out, cur = [], []
    for s in plan:
        cur.append(s)
        if s.replace(" ", "") == "retract()":
            out.append(cur)
            cur = []
    if cur:
        out.append(cur)
    return out


class Answers:
    """Answers for ask-user slots: given ahead (``--answer``, the mission's ``answers``) or asked."""

    def __init__(self, given: dict[str, str], interactive: bool | None = None, timeout_s: float = 60.0,
                 stdin=None, stdout=None):
        self.given = dict(given)
        self.stdin = stdin or sys.stdin
        self.stdout = stdout or sys.stdout
        self.interactive = self.stdin.isatty() if interactive is None else interactive
        self.timeout_s = timeout_s

    def get(self, slot: str, question: str, choices: list[str]) -> str | None:
        if slot in self.given:
            return self.given[slot]
        if not self.interactive:
            return None
        self.stdout.write(f"{question} [{', '.join(choices)}] ")
        self.stdout.flush()
        try:
            ready = select.select([self.stdin], [], [], self.timeout_s)[0]
        except (OSError, ValueError, io.UnsupportedOperation):   # not a real file (a test's text stream)
            ready = [self.stdin]
        if not ready:
            self.stdout.write("(no answer)\n")
            return None
        value = self.stdin.readline().strip().lower()
        return value if value in choices else None


class AskUser(py_trees.behaviour.Behaviour):
    """Fills a missing slot (``object`` or ``target``) of a template, or fails naming it."""

    def __init__(self, slot: str, step: str, choices: list[str], answers: Answers, template: int):
        super().__init__(name=f"ask {slot} for {step}")
        self.slot, self.step, self.choices, self.answers = slot, step, choices, answers
        self.key = f"/answers/{template}/{slot}"
        self.bb = self.attach_blackboard_client(name=self.name)
        self.bb.register_key(key=self.key, access=Access.WRITE)

    def update(self) -> Status:
        verb = VERBS.get(parse_step(self.step, "")[0], "use")
        q = QUESTIONS[self.slot].format(verb=verb)
        value = self.answers.get(self.slot, q, self.choices)
        if value is None or value not in self.choices:
            self.feedback_message = f"no answer for the {self.slot} of {self.step}"
            return Status.FAILURE
        self.bb.set(self.key, value, overwrite=True)
        self.feedback_message = f"{self.slot} = {value}"
        return Status.SUCCESS


class Deferred(py_trees.behaviour.Behaviour):
    """A step with ``?`` arguments: the leaf is built from the template's answers when it first runs."""

    def __init__(self, step: str, template: int, registry):
        super().__init__(name=step)
        self.step, self.registry, self.leaf, self.io = step, registry, None, None
        self.keys = {s: f"/answers/{template}/{s}" for s in ("object", "target")}
        self.bb = self.attach_blackboard_client(name=f"deferred {step} {id(self)}")
        for k in self.keys.values():
            self.bb.register_key(key=k, access=Access.READ)

    def setup(self, **kwargs) -> None:
        self.io = kwargs.get("io")

    def initialise(self) -> None:
        if self.leaf is None:
            name, args = parse_step(self.step, "")
            vals = []
            for i, a in enumerate(args):
                key = self.keys["object" if i == 0 else "target"]
                vals.append(self.bb.get(key) if a == "?" and self.bb.exists(key) else a)
            self.leaf = self.registry.build(f"{name}({', '.join(vals)})")
            self.leaf.setup(io=self.io)
            self.name = self.leaf.name

    def update(self) -> Status:
        self.leaf.tick_once()
        self.feedback_message = self.leaf.feedback_message
        return self.leaf.status

    def terminate(self, new_status: Status) -> None:
        if self.leaf is not None and self.leaf.status == Status.RUNNING:
            self.leaf.stop(new_status)


class Halt(py_trees.behaviour.Behaviour):
    """Stops safely: the arm holds its pose (a held object stays held), the reason is recorded."""

    def __init__(self, guarded: py_trees.behaviour.Behaviour, template: int):
        super().__init__(name=f"halt (template {template + 1})")
        self.guarded, self.io = guarded, None
        self.bb = self.attach_blackboard_client(name=self.name)
        self.bb.register_key(key="/halted", access=Access.WRITE)

    def setup(self, **kwargs) -> None:
        self.io = kwargs.get("io")

    def update(self) -> Status:
        if self.io is not None:
            self.io.hold()
        self.feedback_message = failure_reason(self.guarded) or "a step failed"
        self.bb.set("/halted", self.feedback_message, overwrite=True)
        return Status.FAILURE


def failure_reason(root) -> str | None:
    """The deepest failed node's feedback message under ``root``."""
    found = None
    for node in root.iterate():
        if node.status == Status.FAILURE and node.feedback_message and not isinstance(node, Halt):
            found = node.feedback_message if not node.children else (found or node.feedback_message)
            if not node.children:
                return found
    return found


def _choices(world_objects, slot: str) -> list[str]:
    objs = sorted(world_objects)
    return objs + (["table", "person"] if slot == "target" else [])


def compile_plan(plan: list[str], registry, answers: Answers, world_objects) -> py_trees.behaviour.Behaviour:
    """The tree of a plan (see the module docstring)."""
    templates = []
    for k, steps in enumerate(split_templates(plan)):
        parsed = [parse_step(s, "") for s in steps]
        kids: list[py_trees.behaviour.Behaviour] = []
        for slot, pos in (("object", 0), ("target", 1)):
            first = next((s for s, (_, a) in zip(steps, parsed) if len(a) > pos and a[pos] == "?"), None)
            if first is not None:
                kids.append(AskUser(slot, first, _choices(world_objects, slot), answers, k))

        def leaf(step: str):
            return Deferred(step, k, registry) if "?" in step else registry.build(step)
        source = next((a[0] for n, a in parsed if n in ("reach", "grasp") and a), None)
        goals = []
        for n, a in parsed:
            i = GOAL_STEPS.get(n)
            if i is not None and len(a) > i and a[i] not in ("table", "person") and a[i] not in goals + [source]:
                goals.append(a[i])
        poured_into = {a[1] for n, a in parsed if n == "tilt" and len(a) > 1}
        for g in goals:
            # a pour's forearm swings low around its container once the vessel blocks the camera:
            # its surroundings are mapped first
            kids += [leaf(f"locate({g})")] + ([leaf(f"survey({g})")] if g in poured_into else [])
        rest = list(steps)
        if source is not None and rest and parse_step(rest[0], "")[0] == "reach" and len(rest) > 1 \
                and parse_step(rest[1], "")[0] == "grasp":
            grab = py_trees.composites.Sequence(f"locate, reach, grasp {source}", memory=True,
                                                children=[leaf(f"locate({source})"), leaf(rest[0]), leaf(rest[1])])
            kids.append(py_trees.decorators.Retry(f"retry x2: {source}", grab, num_failures=2))
            rest = rest[2:]
        elif source is not None:
            kids.append(leaf(f"locate({source})"))
        kids += [leaf(s) for s in rest]
        seq = py_trees.composites.Sequence(f"template {k + 1}", memory=True, children=kids)
        templates.append(py_trees.composites.Selector(f"template {k + 1} or halt", memory=True,
                                                      children=[seq, Halt(seq, k)]))
    if len(templates) == 1:
        return templates[0]
    return py_trees.composites.Sequence("plan", memory=True, children=templates)


class SimTimeout(py_trees.decorators.Decorator):
    """FAILURE when the child runs longer than ``seconds`` of simulated time."""

    def __init__(self, name: str, child, seconds: float):
        super().__init__(name=name, child=child)
        self.seconds, self.io, self.t0 = float(seconds), None, None

    def setup(self, **kwargs) -> None:
        self.io = kwargs.get("io")

    def initialise(self) -> None:
        self.t0 = self.io.t if self.io is not None else 0.0

    def update(self) -> Status:
        if self.io is not None and self.io.t - self.t0 > self.seconds and self.decorated.status == Status.RUNNING:
            self.decorated.stop(Status.INVALID)
            self.feedback_message = f"timed out after {self.seconds:g} s"
            return Status.FAILURE
        return self.decorated.status


def compile_tree(node: Node, registry, answers: Answers, world_objects) -> py_trees.behaviour.Behaviour:
    """A mission's explicit tree, after a sequence that locates every object its leaves act on."""
    objs = []
    for s in node.steps():
        n, a = parse_step(s, "")
        if n in ("locate", "reach", "grasp", "push") and a and a[0] != "?":
            objs.append(a[0])
        i = GOAL_STEPS.get(n)
        if n == "push" and len(a) > 1:
            i = 1
        if i is not None and len(a) > i and a[i] not in ("table", "person", "?"):
            objs.append(a[i])
    objs = list(dict.fromkeys(objs))

    def build(n: Node):
        if n.kind == "step":
            return Deferred(n.step, 0, registry) if "?" in n.step else registry.build(n.step)
        kids = [build(c) for c in n.children]
        if n.kind == "sequence":
            return py_trees.composites.Sequence("sequence", memory=True, children=kids)
        if n.kind == "selector":
            return py_trees.composites.Selector("selector", memory=True, children=kids)
        if n.kind == "parallel":
            pol = (py_trees.common.ParallelPolicy.SuccessOnAll() if n.params["policy"] == "all"
                   else py_trees.common.ParallelPolicy.SuccessOnOne())
            return py_trees.composites.Parallel("parallel", policy=pol, children=kids)
        if n.kind == "retry":
            return py_trees.decorators.Retry(f"retry x{n.params['times']}", kids[0], num_failures=int(n.params["times"]))
        if n.kind == "timeout":
            return SimTimeout(f"timeout {n.params['seconds']:g} s", kids[0], n.params["seconds"])
        return py_trees.decorators.Inverter("inverter", kids[0])
    ask = []
    steps = node.steps()
    for slot, pos in (("object", 0), ("target", 1)):
        first = next((s for s in steps if len(parse_step(s, "")[1]) > pos and parse_step(s, "")[1][pos] == "?"), None)
        if first is not None:
            ask.append(AskUser(slot, first, _choices(world_objects, slot), answers, 0))
    body = py_trees.composites.Sequence("mission", memory=True,
                                        children=ask + [registry.build(f"locate({o})") for o in objs] + [build(node)])
    return py_trees.composites.Selector("mission or halt", memory=True, children=[body, Halt(body, 0)])


def default_checks(plan: list[str]) -> list[str]:
    """The success checks that follow from a plan's templates (a mission's default ``expect``)."""
    out = []
    for steps in split_templates(plan):
        parsed = [parse_step(s, "") for s in steps]
        names = [n for n, _ in parsed]
        args = {n: a for n, a in parsed}
        o = args.get("reach", args.get("grasp", ["?"]))[0]
        if "tilt" in names:
            c = args["tilt"][1]
            out += [f"poured({o}, {c}) >= 0.8", f"upright({o})"]
            d = args.get("place", [o, "table"])[1]
            out.append(f"on({o}, {d})")
        elif "stir" in names:
            c = args["stir"][0]
            out += [f"stirred({c}) >= 2", f"upright({c})"]
        elif "wipe" in names:
            out.append("wiped(table) >= 0.9")
        elif "give" in names:
            out.append(f"given({o})")
        elif "place" in names:
            d = args["place"][1]
            out.append(f"on({o}, {d})")
            # a ball-shaped object has no up: it may come to rest turned any way
            if o not in CATALOGUE or CATALOGUE[o].has_up:
                out.append(f"upright({o})")
        elif names[-1] == "lift":
            # picked up means held and raised, not squeezed where it stood
            out += [f"held({o})", f"lifted({o}) >= 0.05"]
    return [c for c in dict.fromkeys(out) if "?" not in c]
