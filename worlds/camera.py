"""The Gen3 wrist RGB-D camera and a third-person camera for videos (PyBullet, headless).

The wrist camera sits at the vision module's colour frame (``camera_color_frame``),
an optical frame: z forward along the tool axis, x right, y down in the image. Its
pose comes from ``Kinematics`` on the measured joints, the way a real robot's TF
tree gives it, and the pinhole model is a small ``Intrinsics`` object so a real
camera's calibration can replace it. Depth is metric (along the optical axis) and
rendered aligned with the colour image; segmentation holds PyBullet body ids.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as p

from .errors import WorldError

# Default calibration of the vision module's colour sensor (ros_kortex_vision
# default_color_calib_*.ini). The simulated pinhole takes fx = fy = their mean
# and puts the principal point at the image centre.
_GEN3_COLOR = {(320, 240): (331.289, 330.585), (640, 480): (653.682, 651.856)}

# Optical frame (x right, y down, z forward) -> OpenGL camera frame (x right, y up, z backward).
_OPTICAL_TO_GL = np.diag([1.0, -1.0, -1.0, 1.0])


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole intrinsics in pixels; pixel (u, v) has its centre at (u + 0.5, v + 0.5)."""

    fx: float
    fy: float
    cx: float
    cy: float
    width: int
    height: int

    @classmethod
    def gen3(cls, width: int = 320, height: int = 240) -> "Intrinsics":
        """The Gen3 colour sensor at 320x240 (fx = fy ~ 331, about 40 deg vertical FOV) or 640x480."""
        if (width, height) not in _GEN3_COLOR:
            valid = ", ".join(f"{w}x{h}" for w, h in _GEN3_COLOR)
            raise WorldError(f"camera resolution {width}x{height} is not a Gen3 colour mode; valid: {valid}")
        f = float(np.mean(_GEN3_COLOR[(width, height)]))
        return cls(fx=f, fy=f, cx=width / 2, cy=height / 2, width=width, height=height)

    @property
    def K(self) -> np.ndarray:
        """(3, 3) camera matrix."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    @property
    def vfov_deg(self) -> float:
        return float(np.degrees(2 * np.arctan(self.height / (2 * self.fy))))

    def projection(self, near: float, far: float) -> np.ndarray:
        """(4, 4) OpenGL projection matrix reproducing this pinhole (row-major)."""
        w, h = self.width, self.height
        return np.array([
            [2 * self.fx / w, 0.0, 1 - 2 * self.cx / w, 0.0],
            [0.0, 2 * self.fy / h, 2 * self.cy / h - 1, 0.0],
            [0.0, 0.0, -(far + near) / (far - near), -2 * far * near / (far - near)],
            [0.0, 0.0, -1.0, 0.0]])

    def backproject(self, u: float, v: float, depth: float) -> np.ndarray:
        """Point (3,) in the optical frame seen at pixel (u, v) (integer indices) at ``depth`` m."""
        x = (u + 0.5 - self.cx) / self.fx
        y = (v + 0.5 - self.cy) / self.fy
        return np.array([x * depth, y * depth, depth])


@dataclass
class Frame:
    """One wrist-camera capture."""

    rgb: np.ndarray          # (H, W, 3) uint8
    depth: np.ndarray        # (H, W) float32, metres along the optical axis, 0 where nothing was hit
    seg: np.ndarray          # (H, W) int32 PyBullet body unique id, -1 for background
    intrinsics: Intrinsics
    T_base_cam: np.ndarray   # (4, 4) optical frame in the base frame
    joints: np.ndarray | None = None  # (9,) the 7 joint angles and 2 finger positions at capture time

    def points(self) -> np.ndarray:
        """(H, W, 3) base-frame points of every pixel (NaN where depth is invalid)."""
        k = self.intrinsics
        u, v = np.meshgrid(np.arange(k.width), np.arange(k.height))
        z = np.where(self.depth > 0, self.depth, np.nan)
        cam = np.stack([(u + 0.5 - k.cx) / k.fx * z, (v + 0.5 - k.cy) / k.fy * z, z], axis=-1)
        return cam @ self.T_base_cam[:3, :3].T + self.T_base_cam[:3, 3]


def _render(client: int, width: int, height: int, view: np.ndarray, proj: np.ndarray):
    # PyBullet takes column-major 4x4 matrices.
    _, _, rgba, depth, seg = p.getCameraImage(
        width, height, viewMatrix=view.T.reshape(-1).tolist(), projectionMatrix=proj.T.reshape(-1).tolist(),
        renderer=p.ER_TINY_RENDERER, physicsClientId=client)
    return (np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4), np.asarray(depth, dtype=np.float32)
            .reshape(height, width), np.asarray(seg, dtype=np.int32).reshape(height, width))


class DepthNoise:
    """What a stereo RGB-D sensor (the Gen3 vision module's depth module is an Intel RealSense
    D410) does to a perfect depth image:

    - axial noise growing with the square of the distance, as stereo depth's does:
      sigma(z) = ``sigma0`` + ``k`` z^2 (1.2 mm + 4 mm/m^2: about 1.6 mm at 0.3 m, 2.6 mm at 0.6 m),
      drawn per pixel plus a smoother part over 8 x 8 pixel blocks (the matcher's window);
    - no reading at depth edges (a jump of more than ``edge_jump`` to a neighbour: one
      camera of the pair sees behind the edge), each such pixel missing with ``edge_drop``;
    - a few missing pixels anywhere (``dropout``) and none beyond ``max_range``.

    Missing pixels are 0, as the sensor reports them. Seeded: the same world seed gives
    the same noise frame after frame.
    """

    def __init__(self, seed: int = 0, sigma0: float = 0.0012, k: float = 0.004, edge_jump: float = 0.02,
                 edge_drop: float = 0.7, dropout: float = 0.005, max_range: float = 3.0):
        self.rng = np.random.default_rng(seed)
        self.sigma0, self.k, self.edge_jump, self.edge_drop = sigma0, k, edge_jump, edge_drop
        self.dropout, self.max_range = dropout, max_range

    def __call__(self, depth: np.ndarray) -> np.ndarray:
        d = depth.astype(np.float32).copy()
        valid = d > 0
        h, w = d.shape
        sigma = self.sigma0 + self.k * d ** 2
        blocks = self.rng.standard_normal(((h + 7) // 8, (w + 7) // 8)).repeat(8, 0).repeat(8, 1)[:h, :w]
        d = d + sigma * (0.8 * self.rng.standard_normal((h, w)) + 0.6 * blocks).astype(np.float32)
        z = np.where(valid, depth, 0.0)
        edge = np.zeros_like(valid)
        dx = np.abs(np.diff(z, axis=1)) > self.edge_jump
        dy = np.abs(np.diff(z, axis=0)) > self.edge_jump
        edge[:, 1:] |= dx
        edge[:, :-1] |= dx
        edge[1:, :] |= dy
        edge[:-1, :] |= dy
        drop = (edge & (self.rng.random((h, w)) < self.edge_drop)) | (self.rng.random((h, w)) < self.dropout)
        d[~valid | drop | (depth > self.max_range)] = 0.0
        return d


class WristCamera:
    """The vision module's colour camera with aligned depth and segmentation.

    ``noise``: a :class:`DepthNoise` (or any depth -> depth callable) applied to every
    frame's depth; None gives the renderer's exact depth (tests of the geometry).
    """

    def __init__(self, client: int, robot, intrinsics: Intrinsics | None = None, near: float = 0.02,
                 far: float = 3.0, frame: str = "camera", noise=None):
        if not 0 < near < far:
            raise WorldError(f"camera clip planes must satisfy 0 < near < far, got near={near}, far={far}")
        self.client, self.robot = client, robot
        self.intrinsics = intrinsics or Intrinsics.gen3()
        self.near, self.far, self.frame = float(near), float(far), frame
        self._proj = self.intrinsics.projection(self.near, self.far)
        self.noise = noise

    @property
    def T_base_cam(self) -> np.ndarray:
        return self.robot.frame_pose(self.frame)

    def joints(self) -> np.ndarray:
        """The joint state a frame is stamped with: 7 joint angles, then the 2 finger positions."""
        return np.concatenate([self.robot.q, self.robot.gripper.finger_positions])

    def capture(self) -> Frame:
        """Render RGB, metric depth and segmentation from the current joint state."""
        T = self.T_base_cam
        view = np.linalg.inv(T @ _OPTICAL_TO_GL)
        k = self.intrinsics
        rgba, buf, seg = _render(self.client, k.width, k.height, view, self._proj)
        n, f = self.near, self.far
        depth = (f * n / (f - (f - n) * buf)).astype(np.float32)   # the depth buffer is non-linear in z
        depth[(seg < 0) | (buf >= 1.0)] = 0.0                     # nothing hit: background
        if self.noise is not None:
            depth = self.noise(depth)
        return Frame(rgb=np.ascontiguousarray(rgba[..., :3]), depth=depth, seg=seg, intrinsics=k, T_base_cam=T,
                     joints=self.joints())


class ThirdPersonCamera:
    """A fixed orbit camera for recorded videos."""

    def __init__(self, client: int, width: int = 640, height: int = 480, target=(0.45, 0.0, 0.1),
                 distance: float = 1.4, yaw: float = 50.0, pitch: float = -30.0, fov_deg: float = 50.0):
        self.client, self.width, self.height = client, int(width), int(height)
        self.view = p.computeViewMatrixFromYawPitchRoll(cameraTargetPosition=list(target), distance=distance,
                                                        yaw=yaw, pitch=pitch, roll=0.0, upAxisIndex=2,
                                                        physicsClientId=client)
        self.proj = p.computeProjectionMatrixFOV(fov=fov_deg, aspect=self.width / self.height, nearVal=0.05,
                                                 farVal=6.0, physicsClientId=client)

    def capture(self) -> np.ndarray:
        """(H, W, 3) uint8 RGB."""
        _, _, rgba, _, _ = p.getCameraImage(self.width, self.height, viewMatrix=self.view, projectionMatrix=self.proj,
                                            renderer=p.ER_TINY_RENDERER, flags=p.ER_NO_SEGMENTATION_MASK,
                                            physicsClientId=self.client)
        return np.asarray(rgba, dtype=np.uint8).reshape(self.height, self.width, 4)[..., :3].copy()
