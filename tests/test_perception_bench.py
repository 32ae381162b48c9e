"""`instruct2act bench perception`: the figures' keys and ranges on a smoke-sized held-out set."""
import json

import numpy as np

from instruct2act.executive import cli


def test_bench_smoke_writes_the_interface_keys_and_a_grid(tmp_path, capsys):
    out = tmp_path / "perception.json"
    assert cli.main(["bench", "perception", "--scenes", "3", "--views", "3", "--empty-views", "6",
                     "--json", str(out)]) == 0
    res = json.loads(out.read_text())
    for key in ("map50", "map50_95", "loc_err_cm_median", "loc_err_cm_p95", "detect_ms_median"):
        assert isinstance(res[key], float) and np.isfinite(res[key]), key
    assert 0.0 <= res["map50_95"] <= res["map50"] <= 1.0
    assert 0.0 < res["detect_ms_median"] < 1000.0
    assert res["loc_err_cm_median"] <= res["loc_err_cm_p95"]
    assert res["views"] == 9 and res["objects_in_view"] >= res["located"] > 0
    # floors on the shipped detector itself, set from what it reaches on this smoke set, on the
    # sensor's noisy depth (2026-12-17, stage 6: mAP50 0.945, all 8 objects in view located,
    # 0.37 / 0.89 cm) with a margin
    assert res["depth_noise"] is True
    assert res["map50"] >= 0.80
    assert res["locate_recall"] >= 0.9 and res["located"] >= 6
    assert res["loc_err_cm_median"] < 0.7 and res["loc_err_cm_p95"] < 1.5
    # geometry alone (oracle boxes) is about as good: the detector's boxes cost little
    assert res["oracle_loc_err_cm_median"] < 0.7
    # every installed backend ran on the same views; the exports see what the .pt sees
    rows = res["backends"]
    assert set(rows) == {"torch", "onnx", "openvino"} and res["backend"] == "onnx"
    for name, row in rows.items():
        assert 0.0 < row["detect_ms_median"] <= row["detect_ms_p95"], name
        assert abs(row["map50_at_conf"] - rows["torch"]["map50_at_conf"]) < 0.02, name
        assert abs(row["located"] - rows["torch"]["located"]) <= 1, name
        assert abs(row["loc_err_cm_median"] - rows["torch"]["loc_err_cm_median"]) < 0.1, name
    # nothing confident where nothing is: the home pose's white background, the bare table
    assert res["empty_views"] == 6 and res["empty_false_positives"] == 0
    assert all(row["empty_false_positives"] == 0 for row in rows.values())
    assert res["distractor_views"] <= 6 and res["distractor_false_positives"] >= 0
    assert res["cpu"] and res["torch_threads"] >= 1
    png = tmp_path / "perception.png"
    assert png.is_file() and png.stat().st_size > 10_000
    assert "map50" in capsys.readouterr().out
