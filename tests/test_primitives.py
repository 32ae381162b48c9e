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


def test_what_a_run_located_does_not_reach_the_next_run():
    """What one run's leaves put on the blackboard (in its world) is gone when the next run
    starts (tree logic only: a stand-in clock for a world)."""
    seen = []

    class Peek(py_trees.behaviour.Behaviour):
        def update(self):
            seen.append(dict(py_trees.blackboard.Blackboard.storage))
            py_trees.blackboard.Blackboard.storage["/objects/glass"] = "where this world's glass stood"
            return Status.SUCCESS

    class Clock:
        t, control_steps = 0.0, 4

        def step(self, n):
            self.t += n / 240

    for _ in range(2):
        assert tick(Peek("peek"), Clock(), io=None).status == Status.SUCCESS
    assert seen == [{}, {}]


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


def _record_touches(w, name: str) -> list[int]:
    """The robot links that touch ``name``, appended after every physics step of ``w``."""
    import pybullet as p

    touched, step = [], w.step

    def step_and_look(n=1):
        step(n)
        touched.extend(c[4] for c in p.getContactPoints(bodyA=w.robot.body, bodyB=w.objects[name],
                                                         physicsClientId=w.client))
    w.step = step_and_look
    return touched


def test_a_side_grasp_comes_in_from_a_side_clear_of_a_located_neighbour():
    # the glass stands where the bottle's first choice of side grasp would bring the open hand
    bottle = np.array([0.42, -0.17])
    radial = bottle / np.linalg.norm(bottle)
    glass = bottle - 0.10 * np.array([-radial[1], radial[0]])
    objects = {"bottle": {"x": float(bottle[0]), "y": float(bottle[1]), "yaw": 0.0},
               "glass": {"x": float(glass[0]), "y": float(glass[1])}, "tray": None, "apple": None, "plate": None}
    with World("tabletop", seed=0, overrides={"objects": objects}) as w:
        touched = _record_touches(w, "glass")
        out, _ = _run(w, [B.Locate("glass"), B.Locate("bottle"), B.Reach("bottle"), B.Grasp("bottle"),
                          B.Lift("bottle")])
        assert out.status == Status.SUCCESS, out.failed
        assert w.held("bottle") and w.upright("glass")
        assert not touched, f"the hand touched the glass (links {sorted(set(touched))})"
        # the pads hold the bottle by its round grip band, not on the corners of its 12-sided wall
        import pybullet as p

        from instruct2act.worlds.objects import grip_band_link

        band = grip_band_link("bottle")
        pads = {c[3] for c in p.getContactPoints(bodyA=w.objects["bottle"], bodyB=w.robot.body,
                                                 physicsClientId=w.client)}
        assert pads == {band}, pads


def test_a_survey_around_a_pours_container_maps_a_neighbour_the_locating_views_missed():
    # bench leaves' pour, seed 2: the can stands 38 cm from the glass, where neither locate's
    # views looked, and the pour's forearm swung over it; the tilt plans against this map
    counts, joints = [], []

    class CountNearCan(py_trees.behaviour.Behaviour):
        def update(self):
            pts = io.analyzer.seen_points()
            counts.append(int(np.sum(np.linalg.norm(pts[:, :2] - can[:2], axis=1) < 0.05)))
            joints.append(w.robot.q.copy())
            return Status.SUCCESS

    with World("tabletop", seed=2) as w:
        can = w.pose("can")[0]                      # the test's knowledge, not the leaves'
        io = RobotIO(w)
        root = py_trees.composites.Sequence("plan", memory=True, children=[
            B.Locate("bottle"), B.Locate("glass"), CountNearCan("before"), B.Survey("glass"), CountNearCan("after"),
            B.Survey("glass"), CountNearCan("again")])
        out = tick(root, w, io, timeout_s=60.0)
        assert out.status == Status.SUCCESS, out.failed
        assert counts[0] == 0 and counts[1] > 20, counts
        # a second survey finds every target near the glass looked at already: the arm stays
        assert np.allclose(joints[2], joints[1], atol=0.01)


def test_a_top_grasp_turns_its_fingers_clear_of_an_unlocated_neighbour():
    # the bench's pick_up trial 8: the bowl stands 6 mm from the apple across the robot's line of
    # sight, where the tangent grasp's finger comes down; only the apple is located
    apple = np.array([0.512, -0.022])
    radial = apple / np.linalg.norm(apple)
    bowl = apple + 0.117 * np.array([-radial[1], radial[0]])
    objects = {"apple": {"x": float(apple[0]), "y": float(apple[1])}, "bowl": {"x": float(bowl[0]), "y": float(bowl[1])},
               "tray": None, "plate": None, "glass": None}
    with World("tabletop", seed=0, overrides={"objects": objects}) as w:
        touched = _record_touches(w, "bowl")
        out, _ = _run(w, [B.Locate("apple"), B.Reach("apple"), B.Grasp("apple"), B.Lift("apple")])
        assert out.status == Status.SUCCESS, out.failed
        assert w.held("apple")
        assert not touched, f"the hand touched the bowl (links {sorted(set(touched))})"


def test_fingers_clear_sees_what_stands_under_a_finger_and_not_the_object_itself():
    from instruct2act.worlds import grasping as G

    T = G.grasp_candidates("apple", G.object_pose(np.array([0.5, 0.0, 0.036]), 0.0, "apple"), np.eye(3))
    assert len(T) == 4                                  # a round thing: four diameters, the tangent first
    assert abs(T[0][1, 0]) > 0.99                        # the tangent closes across the line of sight (y)
    apple = np.random.default_rng(0).normal([0.5, 0.0, 0.04], 0.01, (200, 3))
    finger_y = np.array([[0.5, 0.05, 0.05]])            # a neighbour's rim where the tangent's finger goes
    assert G.fingers_clear(T[0], apple, own_xy=(0.5, 0.0), own_radius=0.044)
    assert not G.fingers_clear(T[0], finger_y, own_xy=(0.5, 0.0), own_radius=0.044)
    assert G.fingers_clear(T[1], finger_y, own_xy=(0.5, 0.0), own_radius=0.044)   # turned a quarter
    assert G.fingers_clear(T[0], finger_y - [0, 0, 0.04], own_xy=(0.5, 0.0), own_radius=0.044)  # below the tips


def test_a_pitched_side_grasp_keeps_its_pads_upright_and_its_object_upright_on_any_heading():
    import math

    from instruct2act.worlds import grasping as G

    pitch = math.radians(25)
    R = G.side_on(np.array([0.6, 0.8]), pitch)
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    assert abs(R[2, 0]) < 1e-12                          # the pads close horizontally: their faces are upright
    assert R[2, 2] == pytest.approx(-math.sin(pitch))    # the tool points 25 deg down
    np.testing.assert_allclose(R[:2, 2] / np.linalg.norm(R[:2, 2]), [0.6, 0.8])
    T_obj = G.object_pose(np.array([0.45, -0.15, 0.1]), 0.4, "bottle")
    Tg = G.grasp_candidates("bottle", T_obj, np.eye(3))[0]
    R_to = (np.linalg.inv(Tg) @ T_obj)[:3, :3]
    for a in np.linspace(-math.pi, math.pi, 9):
        h = np.array([math.cos(a), math.sin(a), 0.0])
        Rh = G.heading_on(R_to, h)
        assert (Rh @ R_to)[2, 2] == pytest.approx(1.0)   # the bottle stands upright as it was grasped
        assert Rh[2, 2] == pytest.approx(Tg[2, 2])        # at the grasp's pitch
        np.testing.assert_allclose(Rh[:2, 2] / np.linalg.norm(Rh[:2, 2]), h[:2], atol=1e-12)


def test_clear_of_points_sees_a_point_at_the_forearm_and_not_one_beside_it():
    from types import SimpleNamespace

    from instruct2act.worlds.kinematics import HOME, Kinematics

    kin = Kinematics()
    leaf = B.Reach("bottle")
    leaf.io = SimpleNamespace(kin=kin)
    a, b, r = kin.link_segments(HOME)
    mid = (a[1] + b[1]) / 2                               # the forearm's axis
    away = np.cross(b[1] - a[1], [0.0, 0.0, 1.0])
    away /= np.linalg.norm(away)
    far = np.array([[5.0, 5.0, 5.0]])
    assert leaf.clear_of_points(HOME, far)
    assert not leaf.clear_of_points(HOME, np.vstack([far, mid]))
    assert not leaf.clear_of_points(HOME, (mid + away * (r[1] + B.ARM_OBSTACLE_GAP - 0.003))[None])
    assert leaf.clear_of_points(HOME, (mid + away * (r[1] + B.ARM_OBSTACLE_GAP + 0.1))[None])


class _PressIntoTable(B._Leaf):
    NAME = "press"
    HELP = "push the open fingers 1.5 cm into the table (a motion something holds back)"

    def run(self):
        from instruct2act.worlds import grasping as G

        T = self.io.tool_pose().copy()
        T[2, 3] = G.PAD_OFFSET + G.PAD_HALF - 0.015
        yield from self.line_to(T, speed=0.15)


def test_a_blocked_motion_fails_with_its_reason_not_the_leaf_timeout():
    empty = {n: None for n in ("tray", "box", "bowl", "bottle", "glass", "mug", "can", "apple", "plate", "sponge",
                               "spoon", "marker")}
    with World("tabletop", seed=0, overrides={"objects": empty}) as w:
        out, _ = _run(w, [_PressIntoTable()], timeout_s=60.0)
        assert out.status == Status.FAILURE
        assert out.failed.startswith("press(): the arm stopped ") and "short of its goal" in out.failed, out.failed
        assert out.sim_s < B._Leaf.TIMEOUT / 2, out.sim_s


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


def test_a_pose_the_arm_would_reach_with_its_elbow_on_the_table_is_not_reachable():
    from instruct2act.worlds.robot import HOME

    # the arm as it held the bottle over the glass in a pour (bench tasks pick_pour #4)
    elbow_down = np.array([-1.29, -2.12, 4.35, -1.55, 0.69, -1.47, 3.91])
    with World("tabletop", seed=0) as w:
        leaf = B.Tilt("bottle", "glass")
        leaf.setup(io=RobotIO(w))
        T = leaf.io.kin.fk(elbow_down)
        w.robot.reset(elbow_down)                 # from here the IK, like the PD loop, keeps the elbow down
        assert not leaf.clear_of_table(leaf.io.q)
        assert not leaf.reachable([T]) and not leaf.reachable([T], continuous=True)
        w.robot.reset(HOME)                       # from home it finds the same tool pose with the elbow up
        assert leaf.reachable([T])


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
