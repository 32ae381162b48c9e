"""The primitive contract: a py_trees behaviour built from one plan step.

A primitive subclasses :class:`Primitive` and declares, as class attributes, its
``NAME``, its ``ARGS`` (each an :class:`Arg` with a kind), its ``PRE`` and ``POST``
conditions in the world's checks vocabulary (``held(o)``, ``on(o, l)``, with the
argument names as placeholders) and a one-line ``HELP``. It is built from the step's
values (``grasp(can)`` -> ``Grasp("can")``) and follows py_trees' lifecycle:

- ``setup(io=RobotIO, ...)``: what it may use (:mod:`.interface`), once per tree;
- ``initialise()``: plan, from the blackboard and the camera (no physics stepping);
- ``update()``: advance one control period, return RUNNING / SUCCESS / FAILURE;
- ``terminate()``: leave the arm safe (zero joint velocity, the gripper as it is).

It never blocks and never steps the physics: whoever ticks the tree does, once per tick.
A failure sets ``feedback_message`` to a sentence a person understands, starting with the
step ("grasp(bottle): the gripper closed on nothing").

Leaves share what they found on py_trees' blackboard: ``/objects/<name>`` holds the
latest :class:`~instruct2act.perception.analyzer.Located` estimate of an object,
``/held`` a :class:`Held` (the object's name and its estimated pose in the tool frame).
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import py_trees
from py_trees.common import Access, Status

KINDS = ("object", "location", "container", "person", "table", "tool")
NAME_RE = re.compile(r"[a-z][a-z0-9_]*\Z")


class PrimitiveError(ValueError):
    """A step that does not fit its primitive's declaration (bad input: exit 2)."""

    exit_code = 2


@dataclass(frozen=True)
class Arg:
    """One argument of a primitive: its placeholder name (``o``, ``d``) and kind."""

    name: str
    kind: str
    help: str = ""

    def __post_init__(self):
        if self.kind not in KINDS:
            raise PrimitiveError(f"argument {self.name}: unknown kind '{self.kind}' (valid: {', '.join(KINDS)})")


@dataclass
class Held:
    """What the gripper holds, as the leaves believe it: never the world's truth."""

    name: str
    T_tool_obj: np.ndarray        # the object's frame (bottom centre) in the tool frame, estimated


class Primitive(py_trees.behaviour.Behaviour):
    """Base class of every tree leaf (see the module docstring)."""

    NAME: ClassVar[str] = ""
    ARGS: ClassVar[tuple[Arg, ...]] = ()
    PRE: ClassVar[tuple[str, ...]] = ()
    POST: ClassVar[tuple[str, ...]] = ()
    HELP: ClassVar[str] = ""

    def __init__(self, *values: str, name: str | None = None):
        if len(values) != len(self.ARGS):
            want = ", ".join(a.name for a in self.ARGS)
            raise PrimitiveError(f"{self.NAME}({', '.join(values)}): {self.NAME} takes "
                                 f"{len(self.ARGS)} argument(s) ({want or 'none'}), got {len(values)}")
        self.values = tuple(values)
        self.bound = {a.name: v for a, v in zip(self.ARGS, values)}
        super().__init__(name=name or self.step)
        self.io = None
        self.bb = self.attach_blackboard_client(name=self.name)
        self.bb.register_key(key="/held", access=Access.WRITE)
        for v in values:
            if v and v not in ("?", "person", "table"):
                self.bb.register_key(key=f"/objects/{v}", access=Access.WRITE)

    @property
    def step(self) -> str:
        return f"{self.NAME}({', '.join(self.values)})"

    @classmethod
    def conditions(cls, which: str, values: tuple[str, ...]) -> list[str]:
        """``PRE`` or ``POST`` with the step's values in place of the argument names."""
        names = {a.name: v for a, v in zip(cls.ARGS, values)}
        out = []
        for c in getattr(cls, which):
            out.append(re.sub(r"\b[a-z]\b", lambda m: names.get(m.group(0), m.group(0)), c))
        return out

    # -- py_trees lifecycle -------------------------------------------------------
    def setup(self, **kwargs) -> None:
        if "io" not in kwargs:
            raise PrimitiveError(f"{self.step}: setup() needs io=RobotIO(...)")
        self.io = kwargs["io"]

    def terminate(self, new_status: Status) -> None:
        if self.io is not None and new_status != Status.SUCCESS:
            self.io.hold()

    # -- helpers for subclasses --------------------------------------------------------
    def fail(self, why: str) -> Status:
        """FAILURE with the reason a person reads: "<step>: <why>"."""
        self.feedback_message = f"{self.step}: {why}"
        if self.io is not None:
            self.io.hold()
        return Status.FAILURE

    def located(self, o: str):
        """The latest estimate of ``o`` on the blackboard, or None."""
        key = f"/objects/{o}"
        return self.bb.get(key) if self.bb.exists(key) else None

    def remember(self, located) -> None:
        self.bb.set(f"/objects/{located.name}", located, overwrite=True)

    @property
    def held(self) -> Held | None:
        return self.bb.get("/held") if self.bb.exists("/held") else None

    @held.setter
    def held(self, value: Held | None) -> None:
        self.bb.set("/held", value, overwrite=True)


def check_class(obj) -> None:
    """Raise PrimitiveError unless ``obj`` is a primitive class that keeps the contract."""
    if not (isinstance(obj, type) and issubclass(obj, Primitive)):
        raise PrimitiveError(f"{obj!r} is not a subclass of instruct2act.primitives.base.Primitive")
    if not NAME_RE.match(obj.NAME or ""):
        raise PrimitiveError(f"{obj.__name__}.NAME {obj.NAME!r} must match [a-z][a-z0-9_]*")
    if not isinstance(obj.HELP, str) or not obj.HELP.strip():
        raise PrimitiveError(f"{obj.__name__} ({obj.NAME}) has no one-line HELP")
    if not all(isinstance(a, Arg) for a in obj.ARGS):
        raise PrimitiveError(f"{obj.__name__} ({obj.NAME}): ARGS must be Arg(...) items")
    for attr in ("PRE", "POST"):
        if not all(isinstance(c, str) for c in getattr(obj, attr)):
            raise PrimitiveError(f"{obj.__name__} ({obj.NAME}): {attr} must be check strings")
    for meth in ("initialise", "update"):
        if getattr(obj, meth) is getattr(py_trees.behaviour.Behaviour, meth):
            raise PrimitiveError(f"{obj.__name__} ({obj.NAME}) does not implement {meth}()")
