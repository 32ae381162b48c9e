"""Gen3 URDF and kinematics: generated from the numbers, pinocchio agrees with PyBullet, Jacobians, IK."""
import numpy as np
import pybullet as p
import pytest
from scipy.spatial.transform import Rotation

from instruct2act.worlds import urdf
from instruct2act.worlds.errors import UnreachableError, WorldError
from instruct2act.worlds.kinematics import Kinematics
from instruct2act.worlds.robot import HOME, RETRACT


@pytest.fixture(scope="module")
def kin():
    return Kinematics()


def random_q(kin, rng, n):
    lo = np.where(kin.continuous, -2 * np.pi, kin.lower)   # continuous joints beyond one turn too
    hi = np.where(kin.continuous, 2 * np.pi, kin.upper)
    return rng.uniform(lo, hi, size=(n, 7))


def rotation_angle(Ra, Rb):
    return np.linalg.norm(Rotation.from_matrix(Ra.T @ Rb).as_rotvec())


def test_committed_urdf_is_the_generators_output():
    assert urdf.URDF_PATH.read_text() == urdf.generate()


def test_joint_limits_come_from_the_urdf(kin):
    assert np.array_equal(kin.continuous, [True, False, True, False, True, False, True])
    assert np.all(np.isinf(kin.lower[kin.continuous])) and np.all(np.isinf(kin.upper[kin.continuous]))
    np.testing.assert_allclose(kin.upper[~kin.continuous], [2.24, 2.57, 2.09])
    np.testing.assert_allclose(kin.lower, -kin.upper)
    np.testing.assert_allclose(kin.velocity_limit, [1.3963] * 4 + [1.2218] * 3)
    np.testing.assert_allclose(kin.effort_limit, [39] * 4 + [9] * 3)


def test_pinocchio_and_pybullet_agree_on_every_link(kin):
    rng = np.random.default_rng(0)
    client = p.connect(p.DIRECT)
    try:
        body = p.loadURDF(str(urdf.URDF_PATH), useFixedBase=True, physicsClientId=client)
        names = {p.getJointInfo(body, j, physicsClientId=client)[1].decode(): j
                 for j in range(p.getNumJoints(body, physicsClientId=client))}
        links = {p.getJointInfo(body, j, physicsClientId=client)[12].decode(): j
                 for j in range(p.getNumJoints(body, physicsClientId=client))}
        assert set(links) | {"base_link"} == set(kin.link_names())
        arm = [names[n] for n in urdf.ARM_JOINTS]
        fingers = [names[n] for n in urdf.FINGER_JOINTS]
        worst_pos = worst_rot = 0.0
        for q in random_q(kin, rng, 50):
            f = rng.uniform(0, urdf.load_numbers()["gripper"]["stroke"] / 2, size=2)
            for j, a in zip(arm + fingers, list(q) + list(f)):
                p.resetJointState(body, j, a, physicsClientId=client)
            poses = kin.fk_all(q, fingers=f)
            for name, link in links.items():
                s = p.getLinkState(body, link, computeForwardKinematics=True, physicsClientId=client)
                R_pb = Rotation.from_quat(s[5]).as_matrix()
                worst_pos = max(worst_pos, np.abs(np.array(s[4]) - poses[name][:3, 3]).max())
                worst_rot = max(worst_rot, rotation_angle(R_pb, poses[name][:3, :3]))
        assert worst_pos < 1e-6 and worst_rot < 1e-6, (worst_pos, worst_rot)
    finally:
        p.disconnect(client)


# the arm as it held the bottle over the glass in a pour (bench tasks pick_pour #4): its elbow
# pressed on the table at the shoulder's full torque
ELBOW_ON_TABLE = np.array([-1.29, -2.12, 4.35, -1.55, 0.69, -1.47, 3.91])


def test_body_heights_bound_the_links_distance_to_the_table_as_pybullet_measures_it(kin):
    from instruct2act.worlds.kinematics import CLEARANCE_LINKS

    rng = np.random.default_rng(1)
    client = p.connect(p.DIRECT)
    try:
        body = p.loadURDF(str(urdf.URDF_PATH), useFixedBase=True, physicsClientId=client)
        plane = p.createMultiBody(0, p.createCollisionShape(p.GEOM_PLANE, physicsClientId=client),
                                  physicsClientId=client)                       # the table top, z = 0
        links = {p.getJointInfo(body, j, physicsClientId=client)[12].decode(): j
                 for j in range(p.getNumJoints(body, physicsClientId=client))}
        arm = [j for j in range(p.getNumJoints(body, physicsClientId=client))
               if p.getJointInfo(body, j, physicsClientId=client)[1].decode() in urdf.ARM_JOINTS]
        gaps = {}
        for q in [HOME, ELBOW_ON_TABLE, *random_q(kin, rng, 30)]:
            for j, a in zip(arm, q):
                p.resetJointState(body, j, a, physicsClientId=client)
            z, radius, J = kin.body_heights(q)
            est = (z - radius).reshape(len(CLEARANCE_LINKS), 2).min(1)      # two ends a link
            for name, e in zip(CLEARANCE_LINKS, est):
                d = min(c[8] for c in p.getClosestPoints(body, plane, 2.0, linkIndexA=links[name],
                                                         physicsClientId=client))
                assert e <= d + 2e-3, (name, e, d)           # never more clearance than there is (to a mm)
                assert d - e < 0.05, (name, e, d)            # and near it (a tilted cylinder's rim)
            gaps[tuple(q)] = est.min()
            eps = 1e-6                                        # the derivative is the heights'
            Jn = np.array([(kin.body_heights(q + eps * np.eye(7)[i])[0] - z) / eps for i in range(7)]).T
            np.testing.assert_allclose(J, Jn, atol=1e-5)
        assert gaps[tuple(HOME)] > 0.15 and gaps[tuple(ELBOW_ON_TABLE)] < 0.0
    finally:
        p.disconnect(client)


def test_link_segments_give_the_forearm_and_wrist_distance_to_a_point_as_pybullet_measures_it(kin):
    """A point beside a link's cylinder, off its ends: the segment's distance less the radius is
    PyBullet's distance to that link (the bracelet's camera housing may only come nearer)."""
    from instruct2act.worlds.kinematics import REACH_LINKS

    rng = np.random.default_rng(2)
    client = p.connect(p.DIRECT)
    try:
        body = p.loadURDF(str(urdf.URDF_PATH), useFixedBase=True, physicsClientId=client)
        dot = p.createMultiBody(0, p.createCollisionShape(p.GEOM_SPHERE, radius=1e-4, physicsClientId=client),
                                physicsClientId=client)
        links = {p.getJointInfo(body, j, physicsClientId=client)[12].decode(): j
                 for j in range(p.getNumJoints(body, physicsClientId=client))}
        arm = [j for j in range(p.getNumJoints(body, physicsClientId=client))
               if p.getJointInfo(body, j, physicsClientId=client)[1].decode() in urdf.ARM_JOINTS]
        for q in [HOME, *random_q(kin, rng, 10)]:
            for j, a in zip(arm, q):
                p.resetJointState(body, j, a, physicsClientId=client)
            a, b, radius = kin.link_segments(q)
            for name, a_, b_, r in zip(REACH_LINKS, a, b, radius):
                axis = (b_ - a_) / np.linalg.norm(b_ - a_)
                side = np.cross(axis, rng.normal(size=3))
                side /= np.linalg.norm(side)
                point = a_ + rng.uniform(0.2, 0.8) * (b_ - a_) + side * (r + 0.03)
                p.resetBasePositionAndOrientation(dot, point.tolist(), [0, 0, 0, 1], physicsClientId=client)
                d = min(c[8] for c in p.getClosestPoints(body, dot, 1.0, linkIndexA=links[name],
                                                         physicsClientId=client))
                assert d <= 0.03 + 2e-3, (name, d)
                if name != "bracelet_link":
                    assert d >= 0.03 - 2e-3, (name, d)
    finally:
        p.disconnect(client)


def test_flange_at_zero_angles(kin):
    T = kin.fk(np.zeros(7), "flange")
    np.testing.assert_allclose(T[:3, 3], [0.0, -0.02485, 1.187385], atol=1e-6)
    np.testing.assert_allclose(T[:3, :3], np.eye(3), atol=1e-9)
    np.testing.assert_allclose(kin.fk(np.zeros(7), "tool")[:3, 3], [0.0, -0.02485, 1.307385], atol=1e-6)
    np.testing.assert_allclose(kin.fk(np.zeros(7), "camera")[:3, 3], [0.0, 0.03154, 1.18433], atol=1e-5)


@pytest.mark.parametrize("name, q, ee_pos, z_axis", [
    ("home", HOME, [0.4567, 0.0013, 0.4337], [1, 0, 0]),
    ("retract", RETRACT, [0.1221, 0.0013, 0.3284], [0, 0, -1]),
])
def test_named_poses_match_the_spec(kin, name, q, ee_pos, z_axis):
    # gen3.yaml's ee_pos_in_base is the flange (end_effector_link); rounded to 0.1 mm.
    flange = kin.fk(q, "flange")
    np.testing.assert_allclose(flange[:3, 3], ee_pos, atol=1e-4)
    assert flange[:3, 2] @ np.array(z_axis) > 0.99
    tool = kin.fk(q, "tool")
    np.testing.assert_allclose(tool[:3, 3], flange[:3, 3] + 0.120 * flange[:3, 2], atol=1e-9)


@pytest.mark.parametrize("frame", ["tool", "camera", "flange"])
def test_jacobian_matches_finite_differences(kin, frame):
    rng = np.random.default_rng(1)
    h = 1e-6
    for q in random_q(kin, rng, 5):
        J = kin.jacobian(q, frame)
        assert J.shape == (6, 7)
        T0 = kin.fk(q, frame)
        for i in range(7):
            dq = np.zeros(7)
            dq[i] = h
            T1 = kin.fk(q + dq, frame)
            v = (T1[:3, 3] - T0[:3, 3]) / h
            w = Rotation.from_matrix(T1[:3, :3] @ T0[:3, :3].T).as_rotvec() / h   # base axes
            np.testing.assert_allclose(J[:3, i], v, atol=1e-5)
            np.testing.assert_allclose(J[3:, i], w, atol=1e-5)


def test_ik_round_trip_on_random_reachable_poses(kin):
    rng = np.random.default_rng(2)
    for q_true in random_q(kin, rng, 20):
        T = kin.fk(q_true, "tool")
        q = kin.ik(T[:3, 3], T[:3, :3], q0=HOME)
        assert np.all(q >= kin.lower) and np.all(q <= kin.upper)
        T_ik = kin.fk(q, "tool")
        assert np.linalg.norm(T_ik[:3, 3] - T[:3, 3]) <= 1e-4
        assert rotation_angle(T_ik[:3, :3], T[:3, :3]) <= 1e-3
        assert np.all(np.abs(q - HOME)[kin.continuous] <= np.pi + 1e-9)   # nearest turn of q0


def test_ik_position_only_and_tool_down(kin):
    down = np.diag([1.0, -1.0, -1.0])
    for target in ([0.5, 0.0, 0.05], [0.4, 0.25, 0.2], [0.3, -0.3, 0.1]):
        q = kin.ik(target, down)
        T = kin.fk(q)
        np.testing.assert_allclose(T[:3, 3], target, atol=1e-4)
        assert T[:3, 2] @ np.array([0, 0, -1.0]) > 0.999
        q = kin.ik(target, q0=q)
        np.testing.assert_allclose(kin.fk(q)[:3, 3], target, atol=1e-4)


def test_ik_on_an_unreachable_pose_raises(kin):
    with pytest.raises(UnreachableError, match=r"unreachable: .*'tool' at position \[2\.0, 0\.0, 0\.5\].* m off") as exc:
        kin.ik([2.0, 0.0, 0.5], restarts=3)
    assert exc.value.exit_code == 1
    with pytest.raises(UnreachableError, match="with rotation"):
        kin.ik([0.0, 0.0, 0.05], np.eye(3), restarts=3)   # inside the base, pointing up


def test_ik_rejects_a_malformed_target(kin):
    with pytest.raises(WorldError, match="not a rotation matrix"):
        kin.ik([0.5, 0.0, 0.2], np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(WorldError, match="must be finite"):
        kin.ik([np.nan, 0.0, 0.2])


def test_unknown_frame_names_the_valid_ones(kin):
    with pytest.raises(WorldError, match=r"unknown frame 'elbow'; valid: .*camera.*flange.*tool"):
        kin.fk(HOME, "elbow")
    with pytest.raises(WorldError, match="7 angles"):
        kin.fk(np.zeros(6))
