"""The Gen3 and its gripper in PyBullet: URDF inertias and limits, held commands, friction grasps."""
import numpy as np
import pybullet as p
import pytest

from instruct2act.worlds.errors import WorldError
from instruct2act.worlds.robot import HOME, RETRACT, Gen3
from instruct2act.worlds.urdf import load_numbers

DT = 1 / 240
DOWN = np.diag([1.0, -1.0, -1.0])   # tool z pointing at the table, fingers closing along base x


@pytest.fixture
def sim():
    client = p.connect(p.DIRECT)
    p.setGravity(0, 0, -9.81, physicsClientId=client)
    p.setTimeStep(DT, physicsClientId=client)
    plane = p.createMultiBody(0, p.createCollisionShape(p.GEOM_PLANE, physicsClientId=client), physicsClientId=client)
    p.changeDynamics(plane, -1, lateralFriction=0.6, physicsClientId=client)
    yield client, Gen3(client)
    p.disconnect(client)


def step(client, n, robot=None, watch=None):
    """Step ``n`` times; with ``robot``, return the largest |dq| / limit seen."""
    worst = 0.0
    for _ in range(n):
        p.stepSimulation(physicsClientId=client)
        if robot is not None:
            worst = max(worst, np.max(np.abs(robot.dq) / (robot.velocity_limit if watch is None else watch)))
    return worst


def move_tool(client, robot, target, speed=0.1, steps_per_mm=1.2):
    """Straight tool line at ``speed`` m/s, streamed as IK position targets (tool pointing down)."""
    start = robot.frame_pose()[:3, 3]
    target = np.asarray(target, dtype=float)
    n = max(1, int(np.linalg.norm(target - start) / (speed * DT * 5)))
    for s in np.linspace(0, 1, n + 1)[1:]:
        robot.command_positions(robot.kin.ik(start + s * (target - start), DOWN, q0=robot.q))
        step(client, 5)
    step(client, 60)


def test_fixed_base_at_origin_with_urdf_inertias(sim):
    client, robot = sim
    numbers = load_numbers()
    com, _ = p.getBasePositionAndOrientation(robot.body, physicsClientId=client)
    np.testing.assert_allclose(com, numbers["links"]["base_link"]["com"], atol=1e-9)   # base frame at the origin
    np.testing.assert_allclose(robot.frame_pose("base"), np.eye(4), atol=1e-12)
    for name, link in robot.link_by_name.items():
        mass = p.getDynamicsInfo(robot.body, link, physicsClientId=client)[0]
        if name in numbers["links"] and link >= 0:
            assert mass == pytest.approx(numbers["links"][name]["mass"])
            inertia = p.getDynamicsInfo(robot.body, link, physicsClientId=client)[2]
            assert sum(inertia) == pytest.approx(sum(numbers["links"][name]["inertia"][i] for i in (0, 3, 5)), rel=0.05)
    gripper = sum(p.getDynamicsInfo(robot.body, robot.link_by_name[n], physicsClientId=client)[0]
                  for n in ("gripper_base_link", "left_finger", "right_finger"))
    assert 0.85 <= gripper <= 0.95
    np.testing.assert_allclose(robot.effort_limit, [39] * 4 + [9] * 3)
    np.testing.assert_allclose(robot.velocity_limit, robot.kin.velocity_limit)
    assert robot.links() == set(range(-1, p.getNumJoints(robot.body, physicsClientId=client)))


def test_commands_do_not_step_the_simulation(sim):
    client, robot = sim
    before = robot.q
    robot.command_positions(RETRACT)
    robot.command_velocities(np.ones(7))
    robot.gripper.close()
    robot.frame_pose()
    np.testing.assert_array_equal(robot.q, before)
    np.testing.assert_allclose(robot.q, HOME, atol=1e-12)     # constructed at home


def test_commanded_move_reaches_target_within_velocity_limits(sim):
    client, robot = sim
    robot.command_positions(RETRACT)
    worst = step(client, int(4.0 / DT), robot)
    np.testing.assert_allclose(robot.q, RETRACT, atol=2e-3)
    assert worst <= 1.0 + 1e-6
    assert worst > 0.95                       # the long move ran at the limit
    # A slower cap is respected too, and the target is held once reached.
    robot.command_positions(HOME, max_velocity=0.5)
    worst = step(client, int(5.0 / DT), robot, watch=np.full(7, 0.5))
    assert worst <= 1.01                      # a motor cap, solved to within a fraction of a percent
    np.testing.assert_allclose(robot.q, HOME, atol=2e-3)
    step(client, 240)
    np.testing.assert_allclose(robot.q, HOME, atol=2e-3)


def test_velocity_command_is_held_and_robust_under_gravity(sim):
    client, robot = sim
    robot.reset(HOME)
    dq = np.array([0.2, -0.15, 0.1, 0.2, -0.3, 0.25, 0.4])
    q0 = robot.q
    robot.command_velocities(dq)
    step(client, 240)                                  # 1 s, commanded once
    np.testing.assert_allclose(robot.q - q0, dq * 1.0, atol=5e-3)
    robot.command_velocities(np.zeros(7))              # stop: held where it is, no sag
    q1 = robot.q
    step(client, 480)
    np.testing.assert_allclose(robot.q, q1, atol=2e-3)
    robot.command_velocities(np.full(7, 10.0))         # clipped to the URDF limits
    worst = step(client, 120, robot)
    assert 0.99 <= worst <= 1.0 + 1e-6


def test_gripper_opens_and_closes_at_its_speed(sim):
    client, robot = sim
    g = robot.gripper
    assert g.opening == pytest.approx(0.085, abs=1e-4)
    g.close(force=40, speed=0.05)
    step(client, 120)                                  # 0.5 s at 50 mm/s
    assert g.opening == pytest.approx(0.085 - 0.025, abs=3e-3)
    step(client, 360)
    assert g.opening < 1e-3 and g.holding() is None
    g.set_opening(0.04, speed=0.15)
    step(client, 240)
    assert g.opening == pytest.approx(0.04, abs=1e-3)
    g.open()
    step(client, 240)
    assert g.opening == pytest.approx(0.085, abs=1e-3)


@pytest.mark.parametrize("call, match", [
    (lambda g: g.close(force=300), r"force 300 N is out of range; valid: 20 to 235 N"),
    (lambda g: g.close(force=5), r"force 5 N is out of range"),
    (lambda g: g.open(speed=1.0), r"speed 1 m/s is out of range; valid: 0.02 to 0.15 m/s"),
    (lambda g: g.set_opening(0.1), r"width 0.1 m is out of range; valid: 0 to 0.085 m"),
])
def test_gripper_rejects_values_outside_the_datasheet(sim, call, match):
    with pytest.raises(WorldError, match=match):
        call(sim[1].gripper)


@pytest.mark.parametrize("shape", ["box", "cylinder"])
def test_friction_grasp_lifts_and_holds_without_slip(sim, shape):
    client, robot = sim
    if shape == "box":
        half_height = 0.04
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=[0.025, 0.025, half_height], physicsClientId=client)
    else:
        half_height = 0.05
        col = p.createCollisionShape(p.GEOM_CYLINDER, radius=0.03, height=2 * half_height, physicsClientId=client)
    obj = p.createMultiBody(0.3, col, basePosition=[0.5, 0.0, half_height], physicsClientId=client)
    p.changeDynamics(obj, -1, lateralFriction=0.6, physicsClientId=client)
    robot.reset(robot.kin.ik([0.5, 0.0, 0.25], DOWN))
    grasp_z = 2 * half_height - 0.03                   # pads 3 cm below the top face
    move_tool(client, robot, [0.5, 0.0, grasp_z])
    assert robot.gripper.holding() is None
    robot.gripper.close(force=60, speed=0.1)
    step(client, 240)
    assert robot.gripper.in_contact(obj) and robot.gripper.holding() == obj
    move_tool(client, robot, [0.5, 0.0, grasp_z + 0.10])
    z = p.getBasePositionAndOrientation(obj, physicsClientId=client)[0][2]
    assert z - half_height == pytest.approx(0.10, abs=0.01)
    rel0 = np.array(p.getBasePositionAndOrientation(obj, physicsClientId=client)[0]) - robot.frame_pose()[:3, 3]
    step(client, 480)                                  # 2 s held in the air
    rel1 = np.array(p.getBasePositionAndOrientation(obj, physicsClientId=client)[0]) - robot.frame_pose()[:3, 3]
    assert np.linalg.norm(rel1 - rel0) < 0.005
    assert robot.gripper.holding() == obj
    np.testing.assert_allclose(robot.gripper.contact_forces(obj), [60.0, 60.0], rtol=0.1)   # the commanded grip
    for i in range(p.getNumConstraints(physicsClientId=client)):   # friction only: no constraint to the object
        info = p.getConstraintInfo(p.getConstraintUniqueId(i, physicsClientId=client), physicsClientId=client)
        assert info[0] == info[2] == robot.body
    robot.gripper.open()
    step(client, 240)
    assert robot.gripper.holding() is None
    assert p.getBasePositionAndOrientation(obj, physicsClientId=client)[0][2] < half_height + 0.01


def test_side_grasp_survives_a_pouring_turn(sim):
    """A 0.5 kg bottle-sized cylinder gripped 6 cm above its centre of mass, turned 100 deg about the tool axis."""
    client, robot = sim
    side = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])   # tool along +x, fingers along y
    obj = p.createMultiBody(0.5, p.createCollisionShape(p.GEOM_CYLINDER, radius=0.033, height=0.2,
                                                        physicsClientId=client),
                            basePosition=[0.6, 0.0, 0.1], physicsClientId=client)
    p.changeDynamics(obj, -1, lateralFriction=0.5, physicsClientId=client)

    def line(target, n=60):
        start = robot.frame_pose()[:3, 3]
        for s in np.linspace(0, 1, n)[1:]:
            robot.command_positions(robot.kin.ik(start + s * (np.asarray(target) - start), side, q0=robot.q))
            step(client, 5)
        step(client, 60)

    robot.reset(robot.kin.ik([0.5, 0.0, 0.16], side))
    line([0.6, 0.0, 0.16])
    robot.gripper.close(force=40, speed=0.1)
    step(client, 240)
    line([0.6, 0.0, 0.26])

    def in_tool():
        pos, orn = p.getBasePositionAndOrientation(obj, physicsClientId=client)
        T = np.eye(4)
        T[:3, :3] = np.reshape(p.getMatrixFromQuaternion(orn, physicsClientId=client), (3, 3))
        T[:3, 3] = pos
        return np.linalg.inv(robot.frame_pose()) @ T

    before = in_tool()
    q = robot.q
    q[6] += np.radians(100)
    robot.command_positions(q, max_velocity=0.5)
    step(client, 600)
    after = in_tool()
    assert robot.gripper.holding() == obj
    assert np.linalg.norm(after[:3, 3] - before[:3, 3]) < 0.005
    turned = np.degrees(np.arccos(np.clip((np.trace(before[:3, :3].T @ after[:3, :3]) - 1) / 2, -1, 1)))
    assert turned < 3.0


def test_the_foam_sponge_yields_to_the_grip_and_lifts_flat():
    """The sponge is compliant: squeezed by the default grip it gives about 2 mm a side, so the
    pads hold it over a patch rather than at edges (a rigid box once tipped 36 degrees in the grip)."""
    import math

    from instruct2act.worlds import grasping as G
    from instruct2act.worlds.objects import CATALOGUE
    from instruct2act.worlds.world import World

    sponge = CATALOGUE["sponge"]
    over = {"objects": {n: None for n in CATALOGUE if n != "sponge"}}
    over["objects"]["sponge"] = {"x": 0.25, "y": 0.30, "yaw": -0.2}
    with World("tabletop", seed=0, overrides=over) as w:
        body = w.objects["sponge"]
        damping, stiffness = p.getDynamicsInfo(body, -1, physicsClientId=w.client)[8:10]
        assert (stiffness, damping) == pytest.approx(sponge.compliance)
        Tg = G.grasp_candidates("sponge", w.transform("sponge"), w.robot.frame_pose("tool")[:3, :3])[0]
        q = w.robot.kin.ik(Tg[:3, 3], Tg[:3, :3], q0=w.robot.q)
        w.robot.reset(q, opening=0.085)
        w.robot.command_positions(q)
        w.step(60)
        w.robot.gripper.close(force=sponge.grasp.force, speed=0.1, firm=sponge.grasp.firm)
        w.step(240)
        assert w.robot.gripper.opening < 2 * sponge.extra["half"][1] - 0.001   # pressed in, not a rigid 60 mm
        for k in range(1, 121):
            T = Tg.copy()
            T[2, 3] += 0.05 * k / 120
            q = w.robot.kin.ik(T[:3, 3], T[:3, :3], q0=q)
            w.robot.command_positions(q)
            w.step(2)
        w.step(120)
        T = w.transform("sponge")
        assert T[2, 3] == pytest.approx(0.05, abs=0.005)
        assert math.degrees(math.acos(min(1.0, T[2, 2]))) < 3.0
