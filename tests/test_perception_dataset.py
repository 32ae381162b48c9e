"""Rendered detector data: YOLO layout, boxes from the mask, scenes kept apart, seeded."""
import json

import numpy as np
import pytest

from instruct2act.perception import dataset as ds
from instruct2act.perception.detector import mask_box


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    root = tmp_path_factory.mktemp("det")
    info = ds.render_dataset(root, n_scenes=3, n_val_scenes=2, views=2, seed=5, progress=False)
    return root, info


def test_yolo_layout_and_labels_are_normalised(tiny):
    root, info = tiny
    assert info["train_images"] == 6 and info["val_images"] == 4
    assert json.loads((root / "info.json").read_text())["names"] == list(ds.class_names())
    data = (root / "data.yaml").read_text()
    assert "train: images/train" in data and "11: marker" in data
    n_boxes = 0
    for split in ("train", "val"):
        imgs = sorted(p.stem for p in (root / "images" / split).glob("*.png"))
        labels = sorted(p.stem for p in (root / "labels" / split).glob("*.txt"))
        assert imgs == labels and len(imgs) == info[f"{split}_images"]
        for lab in (root / "labels" / split).glob("*.txt"):
            for line in lab.read_text().splitlines():
                c, *xywh = line.split()
                assert 0 <= int(c) < 12
                assert all(0.0 <= float(v) <= 1.0 for v in xywh)
                n_boxes += 1
    assert n_boxes >= 10


def test_scenes_never_cross_the_split(tiny):
    _, info = tiny
    # train scenes come from the seed, val scenes from seed + 1: no arrangement is in both
    def arrangements(seed, n):
        out = set()
        for _, v in ds.iter_views(n, 1, seed):
            out.add(tuple(sorted((k, tuple(np.round(c, 4))) for k, c in v.centres.items())))
        return out
    train = arrangements(info["seed"], info["train_scenes"])
    val = arrangements(info["seed"] + 1, info["val_scenes"])
    assert len(train) == info["train_scenes"] and len(val) == info["val_scenes"]
    assert not train & val


def test_boxes_are_the_segmentation_masks_extent():
    with ds.RenderWorld() as w:
        for _, view in ds.iter_views(1, 3, seed=11, world=w):
            for c, x1, y1, x2, y2 in view.boxes:
                name = ds.class_names()[c]
                m = view.frame.seg == w.objects[name]
                assert mask_box(m) == (x1, y1, x2, y2)
                assert m.sum() >= ds.MIN_PIXELS


def test_rendering_is_seeded():
    a = [v.rgb for _, v in ds.iter_views(1, 2, seed=3)]
    b = [v.rgb for _, v in ds.iter_views(1, 2, seed=3)]
    c = [v.rgb for _, v in ds.iter_views(1, 2, seed=4)]
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    assert not np.array_equal(a[0], c[0])


def test_rendering_does_not_depend_on_the_hash_seed():
    # a fresh process per hash seed: set and dict-of-set orders change with PYTHONHASHSEED
    import hashlib
    import os
    import subprocess
    import sys

    code = ("from instruct2act.perception import dataset as ds\n"
            "for _, v in ds.iter_views(3, 2, seed=2000):\n"
            "    print(v.kind, v.boxes, sorted(v.centres), v.rgb.tobytes().hex()[:64])\n")
    outs = []
    for h in ("1", "2"):
        r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300,
                           env={**os.environ, "PYTHONHASHSEED": h})
        assert r.returncode == 0, r.stderr[-500:]
        outs.append(r.stdout)
    assert outs[0].count("\n") == 6
    assert hashlib.sha1(outs[0].encode()).hexdigest() == hashlib.sha1(outs[1].encode()).hexdigest(), outs


def test_object_centres_are_half_height_above_the_bottom():
    from instruct2act.worlds.objects import CATALOGUE

    with ds.RenderWorld() as w:
        rnd = ds.SceneRandomiser(w, np.random.default_rng(0))
        centres = rnd.arrange()
        for name, c in centres.items():
            bottom, _ = w.pose(name)
            assert bottom[2] == pytest.approx(0.0, abs=1e-6)
            np.testing.assert_allclose(c, bottom + [0, 0, CATALOGUE[name].height / 2], atol=1e-6)
