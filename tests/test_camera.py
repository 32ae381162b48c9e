"""The wrist RGB-D camera: Gen3 intrinsics, optical frame from the kinematics, metric depth, segmentation."""
import numpy as np
import pybullet as p
import pytest

from instruct2act.worlds.camera import Intrinsics, ThirdPersonCamera, WristCamera
from instruct2act.worlds.errors import WorldError
from instruct2act.worlds.robot import Gen3

DOWN = np.diag([1.0, -1.0, -1.0])
BOX_CENTRE = np.array([0.47, 0.03, 0.025])
BOX_HALF = np.array([0.03, 0.04, 0.025])


@pytest.fixture(scope="module")
def scene():
    """A red box on nothing (no ground, no stepping) under the wrist camera, 0.3 m above it."""
    client = p.connect(p.DIRECT)
    robot = Gen3(client)
    robot.reset(robot.kin.ik([0.45, 0.0, 0.35], DOWN))
    box = p.createMultiBody(
        0.3, p.createCollisionShape(p.GEOM_BOX, halfExtents=BOX_HALF.tolist(), physicsClientId=client),
        p.createVisualShape(p.GEOM_BOX, halfExtents=BOX_HALF.tolist(), rgbaColor=[0.9, 0.1, 0.1, 1],
                            physicsClientId=client),
        basePosition=BOX_CENTRE.tolist(), physicsClientId=client)
    yield client, robot, box
    p.disconnect(client)


def test_gen3_intrinsics():
    k = Intrinsics.gen3()
    assert (k.width, k.height, k.cx, k.cy) == (320, 240, 160.0, 120.0)
    assert k.fx == k.fy == pytest.approx(331.0, abs=0.5)
    assert k.vfov_deg == pytest.approx(40.0, abs=0.5)
    np.testing.assert_allclose(k.K, [[k.fx, 0, 160], [0, k.fy, 120], [0, 0, 1]])
    big = Intrinsics.gen3(640, 480)
    assert big.fx == pytest.approx(652.8, abs=0.5) and (big.cx, big.cy) == (320.0, 240.0)
    with pytest.raises(WorldError, match=r"1280x720 is not a Gen3 colour mode; valid: 320x240, 640x480"):
        Intrinsics.gen3(1280, 720)


def test_camera_pose_is_the_optical_frame_from_the_kinematics(scene):
    client, robot, _ = scene
    cam = WristCamera(client, robot)
    T = cam.capture().T_base_cam
    np.testing.assert_allclose(T, robot.kin.fk(robot.q, "camera_color_frame"), atol=1e-12)
    tool = robot.frame_pose("tool")
    assert T[:3, 2] @ tool[:3, 2] == pytest.approx(1.0, abs=1e-9)   # looks along the tool axis
    flange = robot.frame_pose("flange")
    np.testing.assert_allclose(T[:3, :3], flange[:3, :3] @ np.diag([-1.0, -1.0, 1.0]), atol=1e-9)
    np.testing.assert_allclose(np.linalg.inv(flange) @ T[:, 3], [0.0, 0.05639, -0.00305, 1.0], atol=1e-9)


CALIBRATED = Intrinsics(fx=331.289, fy=330.585, cx=156.143, cy=117.923, width=320, height=240)   # a real file


@pytest.mark.parametrize("k", [Intrinsics.gen3(), Intrinsics.gen3(640, 480), CALIBRATED],
                         ids=["320x240", "640x480", "calibrated"])
def test_depth_backprojects_to_the_box_top(scene, k):
    client, robot, box = scene
    frame = WristCamera(client, robot, k).capture()
    assert frame.rgb.shape == (k.height, k.width, 3) and frame.rgb.dtype == np.uint8
    assert frame.depth.dtype == np.float32 and frame.seg.dtype == np.int32
    top = BOX_CENTRE + [0, 0, BOX_HALF[2]]
    # The pixel where the top-face centre projects, read back through depth, intrinsics and pose.
    x_cam = np.linalg.inv(frame.T_base_cam) @ np.append(top, 1.0)
    u, v = (k.K @ (x_cam[:3] / x_cam[2]))[:2] - 0.5
    u, v = int(round(u)), int(round(v))
    assert frame.seg[v, u] == box
    x = frame.T_base_cam @ np.append(k.backproject(u, v, frame.depth[v, u]), 1.0)
    np.testing.assert_allclose(x[:3], top, atol=2e-3)
    # Independently of that projection: the back-projected top-face pixels span the top face.
    pts = frame.points()[frame.seg == box]
    face = pts[np.abs(pts[:, 2] - top[2]) < 2e-3]
    assert len(face) > 0.5 * (frame.seg == box).sum()
    np.testing.assert_allclose((face.min(0) + face.max(0)) / 2, top, atol=2e-3)
    np.testing.assert_allclose((face.max(0) - face.min(0))[:2], 2 * BOX_HALF[:2], atol=4e-3)
    # Background is -1 with depth 0; the red box is red; the robot's fingertips show at the bottom.
    assert frame.seg[0, 0] == -1 and frame.depth[0, 0] == 0.0
    r, g, b = frame.rgb[v, u].astype(int)
    assert r > 150 and g < 60 and b < 60
    assert robot.body in set(np.unique(frame.seg[-k.height // 6:]))


def test_third_person_camera_renders_the_robot(scene):
    client, _, _ = scene
    img = ThirdPersonCamera(client, width=160, height=120).capture()
    assert img.shape == (120, 160, 3) and img.dtype == np.uint8
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 5


def test_bad_clip_planes(scene):
    client, robot, _ = scene
    with pytest.raises(WorldError, match="0 < near < far"):
        WristCamera(client, robot, near=0.5, far=0.1)
