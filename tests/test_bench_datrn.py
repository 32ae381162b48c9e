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


def test_smoke_bench_json_table_and_figures(tmp_path, capsys):
    out = tmp_path / "datrn.json"
    code = cli.main(["bench", "datrn", "--shapes", ",".join(SMOKE), "--ga-population", "4",
                     "--ga-generations", "2", "--json", str(out), "--plots", str(tmp_path / "fig")])
    assert code == 0
    report = json.loads(out.read_text())
    assert report["dataset"] == "lasa"
    assert set(report["methods"]) == {"datrn", "dmp", "dmp_ga", "movement_primitives_dmp"}
    for stats in report["methods"].values():
        for key in ("mse_median", "mse_mean", "fit_s_median", "shifted_goal_endpoint_err_median"):
            assert np.isfinite(stats[key]) and stats[key] >= 0
    assert [s["name"] for s in report["shapes"]] == SMOKE
    for s in report["shapes"]:
        assert {"datrn_mse", "dmp_mse", "dmp_ga_mse", "movement_primitives_dmp_mse"} <= set(s)
    datrn = report["methods"]["datrn"]
    assert datrn["shifted_goal_endpoint_err_median"] < 0.01            # under 1 % of the distance
    assert report["datrn_beats_movement_primitives_dmp"] == len(SMOKE)
    assert datrn["mse_median"] < 0.01                                  # mm^2 on 40 mm shapes
    robot = report["robot_demos"]
    assert [s["name"] for s in robot["shapes"]] == ["approach", "place", "pour", "transport"]
    assert robot["methods"]["datrn"]["shifted_goal_endpoint_err_median"] < 0.01
    text = capsys.readouterr().out
    assert "DATRN MSE below movement_primitives_dmp on 3 of 3 shapes" in text and "CShape" in text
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
