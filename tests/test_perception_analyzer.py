"""The environment analyzer: locate, instance choice, not-found, scan, re-localisation.

locate, relocalise and scan run twice: with the shipped YOLO weights (what the robot
uses) and with the segmentation ORACLE (``OracleDetector``, exact boxes), which measures
the analyzer's geometry alone. The geometry-only cases (surface point, instance choice,
the self filter) use the oracle and say so.
"""
import numpy as np
import pytest

from instruct2act.perception import analyzer as an
from instruct2act.perception import dataset as ds
from instruct2act.perception import geometry as g
from instruct2act.perception.detector import Detection, OracleDetector


@pytest.fixture(scope="module")
def rw():
    w = ds.RenderWorld()
    yield w
    w.close()


@pytest.fixture(scope="module")
def yolo():
    from instruct2act.perception.detector import YoloDetector
    return YoloDetector()


DETECTORS = ["yolo", "oracle"]   # both are held to the same centimetre


def _detector(kind, world, yolo):
    return yolo if kind == "yolo" else OracleDetector(world.name_of)


def _stage(w, placements, eye, target):
    """Only the named objects on the table at (x, y, yaw); the camera at ``eye`` looking at ``target``."""
    import pybullet as p

    rnd = ds.SceneRandomiser(w, np.random.default_rng(0))
    for n, b in w.objects.items():
        p.resetBasePositionAndOrientation(b, [0, 0, -5], [0, 0, 0, 1], physicsClientId=w.client)
    for n, (x, y, yaw) in placements.items():
        rnd._place(n, x, y, yaw)
    eye, target = np.asarray(eye, float), np.asarray(target, float)
    w.robot.reset(w.robot.kin.ik(eye, g.look_at(target - eye), frame="camera"))
    return {n: ds.object_centre(w, n) for n in placements}


@pytest.mark.parametrize("kind", DETECTORS)
@pytest.mark.parametrize("name", ["can", "apple", "mug", "glass", "bowl", "sponge"])
def test_locate_finds_the_centre_within_a_centimetre(rw, yolo, kind, name):
    truth = _stage(rw, {name: (0.52, 0.06, 0.4)}, eye=[0.38, 0.02, 0.40], target=[0.52, 0.06, 0.0])[name]
    a = an.EnvironmentAnalyzer(rw.camera.capture, _detector(kind, rw, yolo))
    hit = a.locate(name)
    assert hit.found and hit.name == name
    assert np.linalg.norm(hit.position - truth) < 0.01
    cam = rw.camera.T_base_cam[:3, 3]
    if name in ("can", "apple", "sponge"):
        # a solid's surface point (the paper's) is nearer the camera than its centre
        assert np.linalg.norm(hit.surface - cam) < np.linalg.norm(truth - cam)
    else:
        # into a hollow one the centre ray meets the inside: farther than the centre
        assert np.linalg.norm(hit.surface - cam) > np.linalg.norm(truth - cam)


def test_surface_point_is_the_back_projected_box_centre_oracle(rw):
    _stage(rw, {"box": (0.5, 0.0, 0.0)}, eye=[0.5, 0.0, 0.45], target=[0.5, 0.0, 0.0])
    f = rw.camera.capture()
    a = an.EnvironmentAnalyzer(lambda: f, OracleDetector(rw.name_of), centre_offsets={})
    hit = a.locate("box")
    u, v = g.box_centre(hit.box)
    np.testing.assert_allclose(hit.surface, g.to_base(g.back_project(u, v, hit.depth, f.intrinsics.K),
                                                      f.T_base_cam), atol=1e-9)


@pytest.mark.parametrize("kind", DETECTORS)
def test_absent_object_is_not_found_never_guessed(rw, yolo, kind):
    _stage(rw, {"can": (0.5, 0.0, 0.0)}, eye=[0.4, 0.0, 0.4], target=[0.5, 0.0, 0.0])
    res = an.EnvironmentAnalyzer(rw.camera.capture, _detector(kind, rw, yolo)).locate("bottle")
    assert not res.found and res.reason == "bottle not found in the wrist camera view"
    assert not hasattr(res, "position")


class _Fixed:
    """A detector that returns given detections (for the choice rule)."""
    names = ("can",)

    def __init__(self, dets):
        self.dets = dets

    def detect(self, frame):
        return self.dets


def test_instances_most_confident_or_nearest_to_the_hint_oracle(rw):
    truth = _stage(rw, {"can": (0.45, -0.1, 0.0), "apple": (0.5, 0.12, 0.0)},
                   eye=[0.35, 0.0, 0.45], target=[0.5, 0.0, 0.0])
    f = rw.camera.capture()
    boxes = {d.name: d.box for d in OracleDetector(rw.name_of).detect(f)}
    # two "can" detections: the real can (less confident) and the apple mistaken for one
    dets = [Detection("can", 0.7, boxes["can"]), Detection("can", 0.9, boxes["apple"]),
            Detection("can", 0.3, boxes["can"])]
    a = an.EnvironmentAnalyzer(lambda: f, _Fixed(dets), conf=0.5)
    # (x, y only: the apple gets the can's height correction)
    assert np.linalg.norm(a.locate("can").position[:2] - truth["apple"][:2]) < 0.01
    near = a.locate("can", hint=truth["can"] + [0.03, 0, 0])
    assert near.confidence == 0.7 and np.linalg.norm(near.position - truth["can"]) < 0.01
    assert not an.EnvironmentAnalyzer(lambda: f, _Fixed(dets), conf=0.95).locate("can").found


@pytest.mark.parametrize("kind", DETECTORS)
def test_relocalise_follows_small_moves_and_ignores_jumps(rw, yolo, kind):
    truth = _stage(rw, {"can": (0.5, 0.0, 0.0)}, eye=[0.4, 0.0, 0.4], target=[0.5, 0.0, 0.0])["can"]
    a = an.EnvironmentAnalyzer(rw.camera.capture, _detector(kind, rw, yolo))
    first = a.locate("can")
    stale = an.Located("can", first.position + [0.03, 0, 0], first.surface, 1.0, first.box, first.depth,
                       first.T_base_cam)
    assert np.linalg.norm(a.relocalise("can", stale).position - truth) < 0.01
    far = an.Located("can", first.position + [0.2, 0, 0], first.surface, 1.0, first.box, first.depth,
                     first.T_base_cam)
    assert a.relocalise("can", far) is far


def test_centre_offsets_fit_recovers_a_known_shift():
    rng = np.random.default_rng(0)
    samples = []
    for _ in range(50):
        c = rng.uniform(-1, 1, 3)
        rh = rng.normal(size=2)
        rh /= np.linalg.norm(rh)
        e = c - np.array([*(0.02 * rh), -0.04]) + rng.normal(0, 1e-4, 3)
        samples.append(("mug", e, rh, c))
    (a, b), = an.fit_centre_offsets(samples).values()
    assert a == pytest.approx(0.02, abs=1e-3) and b == pytest.approx(-0.04, abs=1e-3)


def test_joint_move_is_smooth_and_ends_at_the_goal():
    q0, q1 = np.zeros(7), np.array([0.5, -0.3, 0.2, 0.4, -0.1, 0.3, 1.0])
    traj = np.array(list(an.joint_move(q0, q1, np.full(7, 1.4), 1 / 240)))
    np.testing.assert_allclose(traj[-1], q1, atol=1e-9)
    v = np.diff(traj, axis=0) * 240
    assert np.abs(v).max() <= 0.5 * 1.4 + 1e-6  # half the joint speed limit
    assert np.abs(np.diff(v, axis=0) * 240).max() <= 2.0 + 1e-3  # acceleration bound


@pytest.mark.parametrize("kind", DETECTORS)
def test_scan_in_the_world_finds_an_object_out_of_view_and_reports_a_missing_one(yolo, kind):
    from instruct2act.worlds.robot import HOME
    from instruct2act.worlds.world import World

    with World(scene="tabletop", seed=0) as w:
        w.robot.reset(HOME)  # home looks over the table at the horizon: nothing in view
        a = an.EnvironmentAnalyzer(w.camera.capture, _detector(kind, w, yolo))
        assert not a.locate("sponge").found
        hit = a.scan(w, "sponge")
        assert hit.found
        bottom, _ = w.pose("sponge")
        from instruct2act.worlds.objects import CATALOGUE
        truth = bottom + [0, 0, CATALOGUE["sponge"].height / 2]
        assert np.linalg.norm(hit.position - truth) < 0.02
        missing = a.scan(w, "plate" if "plate" not in w.objects else "nothing")
        assert not missing.found and "after scanning" in missing.reason
        assert missing.views == 1 + len(an.observation_poses(w.robot))


def test_for_world_backends(rw):
    from instruct2act.perception.detector import DetectorError, YoloDetector

    assert isinstance(an.EnvironmentAnalyzer.for_world(rw).detector, YoloDetector)
    assert isinstance(an.EnvironmentAnalyzer.for_world(rw, "oracle").detector, OracleDetector)
    with pytest.raises(DetectorError, match="unknown detector backend 'sam' \\(valid: yolo, oracle\\)"):
        an.EnvironmentAnalyzer.for_world(rw, "sam")


@pytest.mark.parametrize("opening", [1.0, 0.3])
def test_self_filter_covers_the_gripper_from_kinematics_alone(rw, opening):
    from instruct2act.perception.selfmask import SelfFilter

    sf = SelfFilter(rw.robot.kin)
    _stage(rw, {"can": (0.5, 0.0, 0.0)}, eye=[0.42, 0.0, 0.40], target=[0.5, 0.0, 0.0])
    rw.robot.reset(rw.robot.q, opening=opening * rw.robot.gripper.max_opening)
    f = rw.camera.capture()
    robot = f.seg == rw.robot.body
    f.seg = np.full_like(f.seg, -1)  # the filter must not need the segmentation
    m = sf.mask(f)
    assert robot.sum() > 500                       # the fingers and housing are in view
    assert (m & robot).sum() >= 0.995 * robot.sum()
    assert (m & ~robot).sum() < 0.6 * robot.sum()  # a margin, not the image
    f.joints = None
    assert not sf.mask(f).any()                    # no joint angles, nothing claimed


def test_object_under_the_gripper_is_flagged_partial_and_its_pixels_kept_apart_oracle(rw):
    from instruct2act.perception.selfmask import SelfFilter

    sf = SelfFilter(rw.robot.kin)
    for look, partial in ((0.0, False), (0.08, True)):
        _stage(rw, {"box": (0.5, 0.0, 0.3)}, eye=[0.42 - look, 0.0, 0.40], target=[0.5 + look, 0.0, 0.0])
        hit = an.EnvironmentAnalyzer(rw.camera.capture, OracleDetector(rw.name_of), self_filter=sf).locate("box")
        assert hit.found and hit.partial is partial
    # without the filter the same view is not known to be partial
    assert not an.EnvironmentAnalyzer(rw.camera.capture, OracleDetector(rw.name_of)).locate("box").partial


def test_scan_looks_again_at_a_partly_seen_object_in_the_world_oracle():
    from instruct2act.perception.selfmask import SelfFilter
    from instruct2act.worlds.objects import CATALOGUE
    from instruct2act.worlds.world import World

    with World(scene="tabletop", seed=0) as w:
        bottom, _ = w.pose("tray")
        truth = bottom + [0, 0, CATALOGUE["tray"].height / 2]
        rh = truth[:2] / np.linalg.norm(truth[:2])
        # look past the tray so that its near part is under the gripper's housing
        target, eye = np.r_[truth[:2] + 0.08 * rh, 0.0], np.r_[truth[:2] - 0.16 * rh, 0.40]
        w.robot.reset(w.robot.kin.ik(eye, g.look_at(target - eye), frame="camera"))
        a = an.EnvironmentAnalyzer(w.camera.capture, OracleDetector(w.name_of), self_filter=SelfFilter(w.robot.kin))
        first = a.locate("tray")
        assert first.found and first.partial and np.linalg.norm(first.position - truth) > 0.015
        hit = a.scan(w, "tray", poses=[])  # in view already: only the second look, aimed at it
        assert hit.found and not hit.partial
        assert np.linalg.norm(hit.position - truth) < 0.01


def test_the_scan_sees_every_spot_the_bench_draws_an_object_at():
    """Each object, anywhere in the region `bench tasks` draws it from, is at least half in view
    of one of the scan's views (a partly seen object is then looked at again, whole)."""
    from instruct2act.executive.bench_tasks import SPREAD
    from instruct2act.worlds.camera import Intrinsics
    from instruct2act.worlds.kinematics import Kinematics
    from instruct2act.worlds.objects import CATALOGUE, FOOTPRINT
    from instruct2act.worlds.scene import load_scene
    from instruct2act.worlds.urdf import URDF_PATH

    kin, K = Kinematics(str(URDF_PATH)), Intrinsics.gen3()
    views = []
    for t in an.OBSERVATION_TARGETS:
        views.append(np.linalg.inv(kin.fk(an.observation_pose(kin, t), "camera")))   # all reachable

    def half_in_view(T_cam, pts):
        c = (T_cam @ np.c_[pts, np.ones(len(pts))].T)[:3]
        z = np.where(c[2] > 0.05, c[2], np.nan)
        u, v = K.fx * c[0] / z + K.cx, K.fy * c[1] / z + K.cy
        m = an.BORDER_MARGIN
        return np.mean((u > m) & (v > m) & (u < K.width - m) & (v < K.height - m)) >= 0.5

    scene = load_scene("tabletop")
    (x0, x1), (y0, y1) = scene.table.x_range, scene.table.y_range
    unseen = []
    for name, o in scene.objects.items():
        r, h = FOOTPRINT[name], CATALOGUE[name].height
        cx, cy = (o.x.lo + o.x.hi) / 2, (o.y.lo + o.y.hi) / 2
        for x in np.linspace(max(cx - SPREAD, x0 + r), min(cx + SPREAD, x1 - r), 5):
            for y in np.linspace(max(cy - SPREAD, y0 + r), min(cy + SPREAD, y1 - r), 5):
                pts = np.array([[x + r * np.cos(a), y + r * np.sin(a), z]
                                for a in np.linspace(0, 2 * np.pi, 12, endpoint=False) for z in (0.0, h)])
                if not any(half_in_view(T, pts) for T in views):
                    unseen.append((name, round(float(x), 2), round(float(y), 2)))
    assert not unseen, unseen


def test_filtered_depth_is_always_the_given_frames_own():
    """The per-frame cache must never serve one frame's depth for another: a new frame can
    be allocated where a freed one lived (same id()), which once made runs of a seed differ."""
    import cv2

    from instruct2act.worlds.camera import Frame, Intrinsics

    analyzer = an.EnvironmentAnalyzer(lambda: None, OracleDetector(lambda body: None), centre_offsets={})
    rng = np.random.default_rng(0)
    depths = [rng.uniform(0.3, 1.0, (240, 320)).astype(np.float32) for _ in range(20)]
    rgb, seg, K = np.zeros((240, 320, 3), np.uint8), np.full((240, 320), -1, np.int32), Intrinsics.gen3(320, 240)
    ids = []
    for depth in depths:
        frame = Frame(rgb, depth, seg, K, np.eye(4))
        ids.append(id(frame))
        np.testing.assert_array_equal(analyzer.filtered_depth(frame), cv2.medianBlur(depth, 5))
        del frame
    assert len(set(ids)) < len(ids)   # addresses were reused, so the check above meant something
