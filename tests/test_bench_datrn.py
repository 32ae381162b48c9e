"""`instruct2act bench datrn` (smoke version) and the LASA data it runs on."""
import json

import numpy as np
import pytest

from instruct2act.executive import cli
from instruct2act.primitives import bench_datrn
from instruct2act.primitives.lasa import LasaError, load_demo, shape_names

SMOKE = ["Angle", "CShape", "Sine"]


def test_lasa_has_30_shapes_of_1000_points_ending_at_the_origin():
    names = shape_names()
    assert len(names) == 30 and "Leaf_1" in names and "heee" in names
    d = load_demo("GShape", 2)
    assert d.t.shape == (1000,) and d.y.shape == (1000, 2)
    assert d.t[0] == 0.0 and np.all(np.diff(d.t) > 0)
    np.testing.assert_array_equal(d.y[-1], [0.0, 0.0])
    with pytest.raises(LasaError, match="unknown LASA shape 'Blob'.*Angle"):
        load_demo("Blob")
    with pytest.raises(LasaError, match="demonstrations 0..6"):
        load_demo("Angle", 7)


def test_shifted_goal_is_perpendicular_and_20_percent():
    y = np.array([[3.0, 4.0], [1.0, 1.0], [0.0, 0.0]])
    g = bench_datrn.shifted_goal(y)
    assert np.linalg.norm(g) == pytest.approx(1.0)
    assert g @ y[0] == pytest.approx(0.0)


def test_alignment_and_path_metrics_ignore_time_labelling():
    t = np.linspace(0, 1, 200)
    y = np.column_stack([np.sin(3 * t), t ** 2])
    ahead = np.vstack([y[1:], y[-1:]])            # one sample ahead of its time labels
    mse, axis, shift = bench_datrn.aligned_mse(ahead, y)
    assert shift == -1 and mse < 1e-20 and axis.shape == (2,)
    assert ((ahead - y) ** 2).mean() > 1e-6       # what an unaligned score would charge it
    slow = np.column_stack([np.interp(t ** 1.5, t, y[:, j]) for j in range(2)])   # same path, other timing
    assert bench_datrn.path_error(slow, y) < 1e-4 < bench_datrn.aligned_mse(slow, y)[0]
    line = np.column_stack([t, np.zeros_like(t)])
    assert bench_datrn.path_error(line + [0.0, 0.01], line) == pytest.approx(0.01)


def test_smoke_bench_json_table_and_figures(tmp_path, capsys):
    out = tmp_path / "datrn.json"
    code = cli.main(["bench", "datrn", "--shapes", ",".join(SMOKE), "--ga-population", "4",
                     "--ga-generations", "2", "--json", str(out), "--plots", str(tmp_path / "fig")])
    assert code == 0
    report = json.loads(out.read_text())
    assert report["dataset"] == "lasa"
    methods = {"datrn", "datrn_paper", "dmp", "dmp_ga", "movement_primitives_dmp"}
    assert set(report["methods"]) == methods
    for stats in report["methods"].values():
        for key in ("mse_median", "mse_mean", "fit_s_median", "shifted_goal_endpoint_err_median",
                    "path_err_median", "endpoint_err_median"):
            assert np.isfinite(stats[key]) and stats[key] >= 0
    assert [s["name"] for s in report["shapes"]] == SMOKE
    for s in report["shapes"]:
        for m in methods:
            assert {f"{m}_mse", f"{m}_path_err", f"{m}_endpoint_err", f"{m}_mse_unaligned"} <= set(s)
            assert abs(s[f"{m}_shift"]) <= bench_datrn.ALIGN
    # the peer returns its positions a sample ahead of its time vector: the alignment finds it
    assert all(s["movement_primitives_dmp_shift"] < 0 for s in report["shapes"])
    datrn, paper = report["methods"]["datrn"], report["methods"]["datrn_paper"]
    assert datrn["shifted_goal_endpoint_err_median"] < 0.01            # under 1 % of the distance
    assert paper["shifted_goal_endpoint_err_median"] > 0.05            # the paper's form stays near the old goal
    peer = report["methods"]["movement_primitives_dmp"]
    assert datrn["mse_median"] < peer["mse_median"] and datrn["mse_median"] < 1e-4   # mm^2 on 40 mm shapes
    robot = report["robot_demos"]
    assert [s["name"] for s in robot["shapes"]] == ["approach", "place", "pour", "transport"]
    assert robot["methods"]["datrn"]["shifted_goal_endpoint_err_median"] < 0.01
    text = capsys.readouterr().out
    assert "DATRN aligned MSE below movement_primitives_dmp on" in text and "CShape" in text
    assert "best time shift of at most 3 samples" in text
    assert (tmp_path / "fig" / "datrn_overlays.png").stat().st_size > 10_000
    assert (tmp_path / "fig" / "datrn_axis_mse.png").stat().st_size > 5_000
    assert (tmp_path / "fig" / "datrn_overlays_robot.png").stat().st_size > 10_000
    assert (tmp_path / "fig" / "datrn_axis_mse_robot.png").stat().st_size > 5_000


def test_unknown_shape_is_exit_2(capsys):
    assert cli.main(["bench", "datrn", "--shapes", "Angle,Blob", "--no-plots"]) == 2
    err = capsys.readouterr().err
    assert "unknown LASA shape(s) Blob" in err and "Angle" in err


def test_unknown_method_is_exit_2(capsys):
    assert cli.main(["bench", "datrn", "--shapes", "Angle", "--methods", "datrn,gmm", "--no-plots"]) == 2
    assert "unknown method(s) gmm" in capsys.readouterr().err
