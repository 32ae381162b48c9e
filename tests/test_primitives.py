"""The built-in leaves ticked in the real PyBullet world with the shipped YOLO detector.

Success is the world's checks after the tree, never a leaf's belief. One tick is one
physics step; the loop in ``primitives.loop`` is the only place the physics is stepped.
"""
import ast
from pathlib import Path

import numpy as np
import py_trees
import pytest
from py_trees.common import Status

from instruct2act.perception.analyzer import Located
from instruct2act.primitives import builtin as B
from instruct2act.primitives.base import Primitive, PrimitiveError, check_class
from instruct2act.primitives.interface import RobotIO
from instruct2act.primitives.loop import tick
from instruct2act.worlds.world import CHECKS, World

PRIMITIVES = Path(__file__).resolve().parents[1] / "primitives"
BUILTINS = [B.Locate, B.Reach, B.Grasp, B.Lift, B.Move, B.Place, B.Release, B.Retract]
FORBIDDEN = {"pose", "transform", "getBasePositionAndOrientation", "resetBasePositionAndOrientation",
             "createConstraint", "object_centre", "getAABB"}


def test_no_module_under_primitives_reads_a_true_pose_or_moves_an_object():
    calls = []
    for path in sorted(PRIMITIVES.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Call):
                f = node.func
                name = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", None)
                if name in FORBIDDEN:
                    calls.append(f"{path.name}:{node.lineno} {name}()")
    assert not calls, calls
    assert not any(hasattr(RobotIO, m) for m in ("pose", "transform", "world")), "RobotIO must not expose truth"


@pytest.mark.parametrize("cls", BUILTINS)
def test_every_builtin_keeps_the_contract(cls):
    check_class(cls)
    for cond in cls.PRE + cls.POST:
        assert cond.split("(")[0] in CHECKS, cond
    assert cls.conditions("POST", tuple("xyz"[:len(cls.ARGS)])) == [
        c.replace("(o", "(x") for c in cls.POST]
    with pytest.raises(PrimitiveError, match=rf"{cls.NAME}\(.*takes {len(cls.ARGS)} argument"):
        cls(*(["can"] * (len(cls.ARGS) + 1)))


@pytest.fixture(autouse=True)
def _fresh_blackboard():
    # what earlier tests' leaves located is not in this test's world (run_mission clears it too)
    py_trees.blackboard.Blackboard.storage.clear()
    yield
    py_trees.blackboard.Blackboard.storage.clear()


def _run(world, leaves, timeout_s=120.0):
    io = RobotIO(world)            # the shipped YOLO detector
    root = py_trees.composites.Sequence("plan", memory=True, children=leaves)
    return tick(root, world, io, timeout_s=timeout_s), io


def test_pick_up_tick_by_tick_ends_with_the_can_held():
    with World("tabletop", seed=0) as w:
        out, _ = _run(w, [B.Locate("can"), B.Reach("can"), B.Grasp("can"), B.Lift("can")])
        assert out.status == Status.SUCCESS, out.failed
        names = ["locate(can)", "reach(can)", "grasp(can)", "lift(can)"]
        assert out.statuses == [(n, s) for n in names for s in ("RUNNING", "SUCCESS")]
        assert w.held("can") and w.pose("can")[0][2] > 0.10       # the world says so, not the leaves
        assert 5.0 < out.sim_s < 40.0


def test_pick_and_place_ends_on_the_tray_upright():
    with World("tabletop", seed=1) as w:
        out, _ = _run(w, [B.Locate("can"), B.Locate("tray"), B.Reach("can"), B.Grasp("can"), B.Lift("can"),
                          B.Move("can", "tray"), B.Place("can", "tray"), B.Release("can"), B.Retract()])
        assert out.status == Status.SUCCESS, out.failed
        w.step(120)
        assert w.on("can", "tray") and w.upright("can") and not w.held("can"), (w.pose("can"), w.pose("tray"))


def test_a_side_grasp_comes_in_from_a_side_clear_of_a_located_neighbour():
    # the glass stands where the bottle's first choice of side grasp would bring the open hand
    bottle = np.array([0.42, -0.17])
    radial = bottle / np.linalg.norm(bottle)
    glass = bottle - 0.10 * np.array([-radial[1], radial[0]])
    objects = {"bottle": {"x": float(bottle[0]), "y": float(bottle[1]), "yaw": 0.0},
               "glass": {"x": float(glass[0]), "y": float(glass[1])}, "tray": None, "apple": None, "plate": None}
    import pybullet as p

    with World("tabletop", seed=0, overrides={"objects": objects}) as w:
        touched, step = [], w.step

        def step_and_look(n=1):
            step(n)
            touched.extend(c[4] for c in p.getContactPoints(bodyA=w.robot.body, bodyB=w.objects["glass"],
                                                             physicsClientId=w.client))
        w.step = step_and_look
        out, _ = _run(w, [B.Locate("glass"), B.Locate("bottle"), B.Reach("bottle"), B.Grasp("bottle"),
                          B.Lift("bottle")])
        assert out.status == Status.SUCCESS, out.failed
        assert w.held("bottle") and w.upright("glass")
        assert not touched, f"the hand touched the glass (links {sorted(set(touched))})"


def test_a_grasp_where_nothing_stands_fails_with_its_reason():
    with World("tabletop", seed=0) as w:
        reach, grasp = B.Reach("can"), B.Grasp("can")
        # the leaves' belief: the can stands on an empty spot of the table (a wrong estimate)
        wrong = Located("can", np.array([0.36, 0.05, 0.061]), np.array([0.36, 0.05, 0.12]), 0.9,
                        (0, 0, 1, 1), 0.3, np.eye(4))
        reach.remember(wrong)
        out, _ = _run(w, [reach, grasp])
        assert out.status == Status.FAILURE
        assert out.failed == "grasp(can): the gripper closed on nothing"
        assert not w.held("can")


def test_reach_explains_a_missing_estimate_and_an_unreachable_one():
    with World("tabletop", seed=0) as w:
        out, _ = _run(w, [B.Reach("apple")])
        assert out.failed == "reach(apple): the apple has not been located (a locate(apple) step comes first)"
        reach = B.Reach("can")
        reach.remember(Located("can", np.array([1.6, 0.0, 0.061]), np.array([1.6, 0.0, 0.12]), 0.9,
                               (0, 0, 1, 1), 1.2, np.eye(4)))
        out, _ = _run(w, [reach])
        assert out.status == Status.FAILURE and out.failed == "reach(can): the can is out of reach at 1.60 m"


def test_locate_of_an_object_not_on_the_table_fails_after_the_scan():
    with World("tabletop", seed=0, overrides={"objects": {"plate": None}}) as w:
        assert "plate" not in w.objects
        out, _ = _run(w, [B.Locate("plate")])
        assert out.status == Status.FAILURE
        assert out.failed.startswith("locate(plate): plate not found in the wrist camera view after scanning")


def test_a_leaf_is_a_py_trees_behaviour_that_terminates_safely():
    leaf = B.Lift("can")
    assert isinstance(leaf, py_trees.behaviour.Behaviour) and isinstance(leaf, Primitive)
    assert leaf.name == "lift(can)"
    with pytest.raises(PrimitiveError, match="setup\\(\\) needs io"):
        leaf.setup()


def test_the_object_names_agree_across_parser_scene_and_catalogue():
    from instruct2act.parser.grammar import OBJECTS
    from instruct2act.worlds.objects import CATALOGUE
    from instruct2act.worlds.scene import OBJECT_NAMES, load_scene

    assert set(OBJECTS) == set(OBJECT_NAMES) == set(CATALOGUE) == set(load_scene("tabletop").objects)
    assert len(OBJECTS) == 12


def test_only_the_executive_imports_every_folder():
    root = Path(__file__).resolve().parents[1]
    for folder in ("parser", "worlds", "perception", "primitives"):
        for path in (root / folder).glob("*.py"):
            text = path.read_text()
            assert "from instruct2act.executive" not in text and "import instruct2act.executive" not in text, \
                f"{folder}/{path.name} imports the executive"
