"""Back-projection (the paper's equation), robust depth, and the camera-to-base transform."""
import numpy as np
import pytest

from instruct2act.perception import geometry as g

K = np.array([[331.0, 0, 160.0], [0, 331.0, 120.0], [0, 0, 1]])


def _pose(rng):
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    if np.linalg.det(q) < 0:
        q[:, 0] *= -1
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = q, rng.normal(size=3)
    return T


def test_back_project_is_the_papers_equation():
    p = g.back_project(200.0, 60.0, 0.5, K)
    np.testing.assert_allclose(p, [(200 - 160) / 331 * 0.5, (60 - 120) / 331 * 0.5, 0.5], atol=1e-12)
    np.testing.assert_allclose(g.back_project(160.0, 120.0, 0.7, K), [0, 0, 0.7], atol=1e-12)


def test_project_and_back_project_round_trip_through_the_base_frame():
    rng = np.random.default_rng(0)
    for _ in range(20):
        T = _pose(rng)
        pc = np.array([rng.uniform(-0.2, 0.2), rng.uniform(-0.15, 0.15), rng.uniform(0.1, 1.5)])
        pb = g.to_base(pc, T)
        u, v, d = g.project(pb, K, T)
        np.testing.assert_allclose(g.to_base(g.back_project(u, v, d, K), T), pb, atol=1e-9)


def test_to_base_applies_rotation_then_translation():
    T = np.eye(4)
    T[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]  # 90 deg about z
    T[:3, 3] = [1, 2, 3]
    np.testing.assert_allclose(g.to_base([1, 0, 0], T), [1, 3, 3])
    np.testing.assert_allclose(g.to_base(np.array([[1, 0, 0], [0, 0, 1]]), T), [[1, 3, 3], [1, 2, 4]])


def test_robust_depth_ignores_invalid_pixels_and_outliers():
    depth = np.full((240, 320), 0.42, np.float32)
    box = (100.0, 80.0, 140.0, 120.0)  # centre (120, 100), patch about 13 x 13
    rows, cols = g.central_patch(box, depth.shape)
    patch = depth[rows, cols]
    patch[::2, :] = 0.0  # half the rows have no depth
    patch[1, 1] = np.nan
    patch[3, :3] = 5.0  # a few far outliers (background through a hole)
    assert g.robust_depth(depth, box) == pytest.approx(0.42, abs=1e-6)
    depth[rows, cols] = 0.0
    assert g.robust_depth(depth, box) is None


def test_robust_depth_mask_and_small_boxes_at_the_border():
    depth = np.full((240, 320), 1.0, np.float32)
    depth[:, 160:] = 0.3
    mask = np.zeros(depth.shape, bool)
    mask[:, 160:] = True
    box = (150.0, 100.0, 170.0, 110.0)
    assert g.robust_depth(depth, box, mask=mask) == pytest.approx(0.3)
    # a box touching the corner still yields a patch of at least one pixel
    assert g.robust_depth(depth, (318.0, 238.0, 320.0, 240.0)) == pytest.approx(0.3)


def test_depth_to_points_matches_single_pixel_back_projection():
    rng = np.random.default_rng(1)
    T = _pose(rng)
    depth = rng.uniform(0.2, 1.0, size=(24, 32)).astype(np.float32)
    depth[3, 4] = 0
    pts = g.depth_to_points(depth, K, T)
    assert np.isnan(pts[3, 4]).all()
    np.testing.assert_allclose(pts[10, 20], g.to_base(g.back_project(20.5, 10.5, depth[10, 20], K), T), atol=1e-6)


def test_a_plane_seen_by_a_tilted_camera_lands_on_the_plane():
    # camera 0.6 m above the table looking down at 45 deg: every back-projected pixel has z = 0
    c, s = np.cos(np.pi / 4), np.sin(np.pi / 4)
    T = np.eye(4)
    # optical z forward/down, x right (= -y base), y down in the image
    z_axis = np.array([c, 0, -s])
    x_axis = np.array([0, -1, 0])
    T[:3, :3] = np.column_stack([x_axis, np.cross(z_axis, x_axis), z_axis])
    T[:3, 3] = [0.2, 0.0, 0.6]
    h, w = 240, 320
    v, u = np.mgrid[0:h, 0:w] + 0.5
    rays = np.stack([(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], np.ones_like(u)], -1)
    dirs_base = rays @ T[:3, :3].T
    depth = (-T[2, 3] / dirs_base[..., 2]).astype(np.float32)  # z-depth where the ray meets z = 0
    depth[depth <= 0] = 0
    pts = g.depth_to_points(depth, K, T)
    ok = depth > 0
    assert ok.mean() > 0.9
    np.testing.assert_allclose(pts[ok][:, 2], 0.0, atol=1e-5)
