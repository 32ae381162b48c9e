"""A plain loop that ticks a tree of primitives against a world: one tick, one control period (``World.control_steps`` physics steps).

The executive's runner will replace it for missions; until then it runs plans for the
tests and ``instruct2act bench leaves``. Success is the world's checks, never the tree's.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import py_trees
from py_trees.common import Status


@dataclass
class Outcome:
    status: Status
    failed: str | None        # the failing leaf's feedback message
    sim_s: float
    wall_s: float
    statuses: list[tuple[str, str]]   # (leaf, status) each time a leaf's status changed


def plan_tree(steps: list[str], registry=None) -> py_trees.composites.Sequence:
    """A memory sequence of the leaves of ``steps`` (plan strings such as ``grasp(can)``)."""
    if registry is None:
        from .registry import discover
        registry = discover()
    return py_trees.composites.Sequence("plan", memory=True, children=[registry.build(s) for s in steps])


def tick(root: py_trees.behaviour.Behaviour, world, io, timeout_s: float = 180.0) -> Outcome:
    """Set ``root`` up with ``io`` and tick it once per control period until it stops.

    The run's blackboard goes with it, as the executive's runner clears its own: what these
    leaves located in this world must not steer the next run, in another world (``bench
    leaves`` runs many in one process: its pour on seed 0 halted after the 25 runs before it,
    and passed alone). What was put there before the run (a test's belief) stays for it."""
    try:
        return _tick(root, world, io, timeout_s)
    finally:
        py_trees.blackboard.Blackboard.storage.clear()


def _tick(root, world, io, timeout_s: float) -> Outcome:
    for node in root.iterate():
        node.setup(io=io) if hasattr(node, "io") else node.setup()
    t0, w0 = world.t, time.perf_counter()
    last: dict[str, Status] = {}
    changes: list[tuple[str, str]] = []
    while True:
        root.tick_once()
        for node in root.iterate():
            if node is not root and last.get(node.name) != node.status:
                last[node.name] = node.status
                if node.status != Status.INVALID:
                    changes.append((node.name, node.status.value))
        if root.status != Status.RUNNING:
            break
        if world.t - t0 > timeout_s:
            root.stop(Status.INVALID)
            return Outcome(Status.FAILURE, f"the plan did not finish within {timeout_s:.0f} s", world.t - t0,
                           time.perf_counter() - w0, changes)
        world.step(world.control_steps)
    failed = next((n.feedback_message for n in root.iterate()
                   if n is not root and n.status == Status.FAILURE and n.feedback_message), None)
    return Outcome(root.status, failed, world.t - t0, time.perf_counter() - w0, changes)
