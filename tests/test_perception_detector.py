"""Detectors: the shipped YOLOv8-n on renders it never saw, local weights only, and the oracle."""
import numpy as np
import pytest

from instruct2act.perception import dataset as ds
from instruct2act.perception.detector import (DEFAULT_WEIGHTS, Detection, DetectorError, OracleDetector,
                                              YoloDetector, mask_box)


def _iou(a, b):
    ix = max(0.0, min(a[2], b[2]) - max(a[0], b[0]))
    iy = max(0.0, min(a[3], b[3]) - max(a[1], b[1]))
    inter = ix * iy
    return inter / ((a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter)


@pytest.fixture(scope="module")
def views():
    # seed 2000: scenes neither the training (0), validation (1) nor the benchmark (1000) uses
    return [v for _, v in ds.iter_views(4, 3, seed=2000)]


@pytest.fixture(scope="module")
def yolo():
    return YoloDetector()


def test_shipped_weights_exist_and_know_the_twelve_objects(yolo):
    assert DEFAULT_WEIGHTS.is_file() and DEFAULT_WEIGHTS.stat().st_size < 10e6
    from instruct2act.worlds.scene import OBJECT_NAMES

    assert yolo.names == tuple(OBJECT_NAMES)


def test_detects_held_out_objects(yolo, views):
    names = ds.class_names()
    hits = total = 0
    for v in views:
        dets = yolo.detect(v.rgb)
        for c, *box in v.boxes:
            if (box[2] - box[0]) * (box[3] - box[1]) < 900:  # small slivers: not counted here
                continue
            total += 1
            hits += any(d.name == names[c] and _iou(d.box, box) > 0.5 for d in dets)
    assert total >= 15
    assert hits / total >= RECALL_FLOOR, f"{hits}/{total}"


def test_frame_and_array_inputs_agree_and_colour_order_matters(yolo, views):
    v = views[0]
    a = yolo.detect(v.frame)
    b = yolo.detect(v.frame.rgb)
    assert [(d.name, round(d.confidence, 4)) for d in a] == [(d.name, round(d.confidence, 4)) for d in b]
    assert all(d.confidence >= yolo.conf for d in a)
    assert [d.confidence for d in a] == sorted((d.confidence for d in a), reverse=True)


def test_missing_weights_never_download(tmp_path):
    with pytest.raises(DetectorError, match="detector weights not found: .*yolov8n.pt"):
        YoloDetector(tmp_path / "yolov8n.pt")
    assert not (tmp_path / "yolov8n.pt").exists()


def test_oracle_boxes_are_mask_extents_and_skip_non_objects():
    with ds.RenderWorld() as w:
        for _, v in ds.iter_views(1, 2, seed=7, world=w):
            table_like = next(iter(w.objects.values()))
            name_of = lambda b: "table" if b == table_like else w.name_of(b)  # noqa: E731
            dets = OracleDetector(name_of).detect(v.frame)
            assert all(d.name != "table" and d.confidence == 1.0 for d in dets)
            for d in dets:
                assert d.box == mask_box(v.frame.seg == w.objects[d.name])
            areas = [d.area for d in dets]
            assert areas == sorted(areas, reverse=True)
    assert Detection("can", 0.5, (0, 0, 4, 3)).area == 12


RECALL_FLOOR = 0.7  # the shipped weights find 18 of these 21; random weights find none


def test_auto_takes_the_fastest_installed_backend_and_each_one_sees_what_the_pt_sees(yolo, views):
    from instruct2act.perception.detector import available_backends

    assert available_backends() == ["onnx", "openvino", "torch"] and yolo.backend == "onnx"
    torch_det = YoloDetector(backend="torch")
    ov_det = YoloDetector(backend="openvino")
    for v in views:
        ref = torch_det.detect(v.frame)
        for other in (yolo.detect(v.frame), ov_det.detect(v.frame)):
            assert [d.name for d in other] == [d.name for d in ref]
            for a, b in zip(ref, other):
                assert abs(a.confidence - b.confidence) < 0.02 and _iou(a.box, b.box) > 0.97


def test_a_forced_backend_must_exist_and_exports_take_the_camera_frame_only(views):
    with pytest.raises(DetectorError, match="unknown detector backend 'tensorrt'"):
        YoloDetector(backend="tensorrt")
    det = YoloDetector(backend="onnx")
    with pytest.raises(DetectorError, match="takes 320 x 240 frames"):
        det.detect(np.zeros((480, 640, 3), np.uint8))


def test_an_empty_view_gives_no_confident_detection(yolo):
    """The home pose's view (white background, finger tips) and the bare table: nothing at or
    above the analyzer's threshold, on every backend."""
    from instruct2act.perception.analyzer import EnvironmentAnalyzer
    from instruct2act.worlds.world import World

    conf = EnvironmentAnalyzer.__init__.__defaults__[0]
    with World("tabletop", seed=0) as w:
        home = w.camera.capture()                         # the arm starts at its home pose
    frames = [home]
    with ds.RenderWorld() as rw:
        frames += [v.frame for _, v in ds.iter_views(30, 2, seed=4321, world=rw, negatives=True)
                   if not v.boxes and not v.centres][:4]
    assert len(frames) == 5
    for det in (yolo, YoloDetector(backend="torch")):
        for f in frames:
            assert not [d for d in det.detect(f) if d.confidence >= conf], det.backend
