"""push(o, d): found through its entry point, keeps the contract, plans a sensible path, pushes.

Needs the package installed (``pip install -e plugins/instruct2act-push``). The tree-logic
checks use a stand-in io that only records what the leaf asks of it; the last test runs
locate, locate, push in PyBullet (DIRECT) on the real camera pipeline.
"""
import numpy as np
import py_trees
import pytest
from py_trees.common import Status

from instruct2act.primitives import registry
from instruct2act.primitives.base import Held, PrimitiveError, check_class
from instruct2act_push import (BEHIND, HOUSING_TO_TIP, SHORT_OF, TIP_HEIGHT, TOOL_TO_TIP, TOP_CLEARANCE, Push,
                               plan_path)


@pytest.fixture(autouse=True)
def _clean():
    py_trees.blackboard.Blackboard.clear()
    registry.clear_cache()
    yield
    registry.clear_cache()


class RecordingIO:
    """Tree logic only: the leaf must fail before it touches the arm, and leave it held."""

    t, dt = 0.0, 1.0 / 240.0

    def __init__(self):
        self.calls = []

    def hold(self):
        self.calls.append("hold")

    def __getattr__(self, name):        # anything else would be the leaf moving the arm
        raise AssertionError(f"push touched io.{name} before failing")


def test_discovery_finds_push_from_its_distribution():
    reg = registry.discover(refresh=True)
    e = reg.entry("push")
    assert e is not None, "instruct2act-push is not installed: pip install -e plugins/instruct2act-push"
    assert (e.dist, e.value, e.error) == ("instruct2act-push", "instruct2act_push:Push", None)
    assert reg.primitives["push"] is Push
    assert not [c for c in reg.clashes if c.startswith("'push'")]


def test_contract_and_build():
    check_class(Push)
    assert [(a.name, a.kind) for a in Push.ARGS] == [("o", "object"), ("d", "location")]
    p = Push("can", "tray")
    assert p.name == p.step == "push(can, tray)"
    assert registry.discover(refresh=True).build("push(can, tray)").values == ("can", "tray")
    with pytest.raises(PrimitiveError, match=r"push\(can\): push takes 2 argument\(s\) \(o, d\), got 1"):
        Push("can")


@pytest.mark.parametrize("known, why", [((), "the can has not been located"),
                                        (("can",), "the tray has not been located")])
def test_initialise_without_estimates_fails_readably(known, why):
    p = Push("can", "tray")
    io = RecordingIO()
    p.setup(io=io)
    for name in known:
        p.remember(type("Located", (), {"name": name, "position": np.array([0.5, 0.0, 0.06])})())
    p.tick_once()
    assert p.status == Status.FAILURE
    assert p.feedback_message == f"push(can, tray): {why} (a locate({why.split()[1]}) step comes first)"
    assert io.calls and set(io.calls) == {"hold"}          # left safe, nothing else asked of the arm


def test_initialise_with_something_held_fails():
    p = Push("can", "tray")
    p.setup(io=RecordingIO())
    for name in ("can", "tray"):
        p.remember(type("Located", (), {"name": name, "position": np.array([0.5, 0.0, 0.06])})())
    p.held = Held("apple", np.eye(4))
    p.tick_once()
    assert p.status == Status.FAILURE
    assert p.feedback_message == "push(can, tray): the gripper holds the apple; push needs it empty"


def test_path_geometry():
    tool, can, tray = np.array([0.35, 0.0, 0.30]), np.array([0.50, 0.10, 0.061]), np.array([0.50, -0.20, 0.01])
    legs = plan_path(tool, can, tray)
    assert [leg.label for leg in legs] == ["moving behind the object", "descending behind the object",
                                           "lowering the pads to the table", "pushing"]
    u = np.array([0.0, -1.0, 0.0])
    start, end = legs[-1].start, legs[-1].end
    np.testing.assert_allclose(start[:2], can[:2] - BEHIND * u[:2], atol=1e-12)
    housing_bottom = start[2] - TOOL_TO_TIP + HOUSING_TO_TIP
    assert housing_bottom == pytest.approx(2 * can[2] + TOP_CLEARANCE)   # passes over the can's top
    pushed_centre = can[:2] + (end - start)[:2]            # the object moves with the pads
    assert np.linalg.norm(pushed_centre - tray[:2]) == pytest.approx(SHORT_OF, abs=1e-9)
    assert legs[0].start[2] == legs[0].end[2] == tool[2]   # transit high, descend only behind the object
    for a, b in zip(legs, legs[1:]):
        np.testing.assert_array_equal(a.end, b.start)
    # a low object is pushed with the tips TIP_HEIGHT above the table
    apple = np.array([0.50, 0.10, 0.037])
    assert plan_path(tool, apple, tray)[-1].start[2] - TOOL_TO_TIP == pytest.approx(TIP_HEIGHT)
    # low tool: rise first; already close: nothing to do
    assert plan_path(np.array([0.4, 0.0, 0.05]), can, tray)[0].label == "rising clear of the table"
    assert plan_path(tool, can, can + np.array([0.0, 0.05, 0.0])) == []


@pytest.mark.parametrize("obj", ["can", "apple"])
def test_push_in_physics(obj):
    """locate(o), locate(tray), push(o, tray) ticked once per control period, seeing through the
    shipped YOLO detector on the wrist camera."""
    from instruct2act.primitives.interface import RobotIO
    from instruct2act.worlds.world import World

    over = {"only": [obj, "tray"], "objects": {obj: {"x": 0.40, "y": 0.10}, "tray": {"x": 0.60, "y": -0.28}}}
    with World("tabletop", seed=0, overrides=over) as w:
        io = RobotIO(w)
        reg = registry.discover(refresh=True)
        seq = py_trees.composites.Sequence("push", memory=True, children=[
            reg.build(s) for s in (f"locate({obj})", "locate(tray)", f"push({obj}, tray)")])
        for leaf in seq.children:
            leaf.setup(io=io)
        start, tray = w.pose(obj)[0].copy(), w.pose("tray")[0].copy()
        for _ in range(int(60 / w.control_dt)):
            seq.tick_once()
            if seq.status != Status.RUNNING:
                break
            w.step(w.control_steps)
        end = w.pose(obj)[0]
        assert [c.status for c in seq.children] == [Status.SUCCESS] * 3, [c.feedback_message for c in seq.children]
        assert seq.children[-1].feedback_message == f"push({obj}, tray): pushed"
        assert w.upright(obj)
        assert np.linalg.norm(end[:2] - start[:2]) > 0.25                  # it went most of the 0.38 m
        assert np.linalg.norm(end[:2] - tray[:2]) == pytest.approx(SHORT_OF, abs=0.02)
