"""The demonstration library: shipped files, recording on the simulated arm, importing a real arm's log."""
import numpy as np
import pytest

from instruct2act.executive import cli
from instruct2act.primitives import demos
from instruct2act.primitives.datrn import DATRN, PeriodicDATRN

LIBRARY = ["approach", "place", "pour", "stir", "transport", "wipe"]


def test_library_has_every_primitive_with_400_to_900_points_and_provenance():
    assert demos.names() == LIBRARY
    for name in LIBRARY:
        d = demos.load(name)
        assert 400 <= d.t.size <= 900, name
        assert d.y.shape == (d.t.size, 3)
        assert "recorded on the simulated Gen3" in d.provenance["source"]
        assert d.provenance["command"] == f"instruct2act demos record {name}"
        assert d.periodic == (name in ("wipe", "stir"))
        assert np.all(d.y[:, 2] > 0.03)                     # above the table
    assert demos.load("pour").tilt.max() > np.radians(80)


@pytest.mark.parametrize("name", ["approach", "transport", "place", "pour"])
def test_datrn_learns_each_discrete_demo_and_reaches_shifted_goals(name):
    d = demos.load(name)
    m = DATRN().fit(d.t, d.y)
    _, yr = m.rollout()
    assert np.sqrt(np.mean(np.sum((yr - d.y) ** 2, axis=1))) < 5e-4
    for axis in range(3):
        for shift in (-0.3, 0.3):
            goal = d.y[-1].copy()
            goal[axis] += shift
            _, ys = m.rollout(d.y[0], goal)
            assert np.linalg.norm(ys[-1] - goal) < 1e-3


@pytest.mark.parametrize("name,extent", [("stir", 0.05), ("wipe", np.array([0.10, 0.08, 0.0]))])
def test_periodic_demos_replay_scaled(name, extent):
    d = demos.load(name)
    m = PeriodicDATRN().fit(d.t, d.y)
    assert m.period_ == pytest.approx(float(d.provenance["period_s"]), rel=0.02)
    centre = np.array([0.5, 0.1, d.y[0, 2]])
    ts, ys = m.rollout(centre=centre, extent=extent, n_cycles=2)
    last = ys[ts > ts[-1] - m.period_]
    half = (last.max(0) - last.min(0)) / 2
    want = np.broadcast_to(extent, (3,)) if np.ndim(extent) else np.array([extent, extent])
    np.testing.assert_allclose(half[:2], want[:2], rtol=0.06)


def test_record_from_waypoints_on_the_simulated_arm(tmp_path, capsys):
    out = tmp_path / "reach.csv"
    code = cli.main(["demos", "record", "reach", "--waypoints", "0.45,0.0,0.30;0.5,0.05,0.2;0.55,0.1,0.12",
                     "--duration", "2.5", "--out", str(out)])
    assert code == 0
    d = demos.load(out)
    assert d.name == "reach" and 400 <= d.t.size <= 900
    np.testing.assert_allclose(d.y[0], [0.45, 0.0, 0.30], atol=1e-3)
    np.testing.assert_allclose(d.y[-1], [0.55, 0.1, 0.12], atol=2e-3)
    assert "--waypoints" in d.provenance["command"]
    assert "501 points" in capsys.readouterr().out


def test_import_a_real_arm_log(tmp_path):
    log = tmp_path / "kortex_log.csv"
    t = np.arange(1200) * 4.0                                   # ms
    x, y, z = 400 + 0.1 * t, np.zeros_like(t), 300 - 0.05 * t  # mm
    lines = ["stamp_ms,tool_x,tool_y,tool_z,gripper"] + [f"{a},{b},{c},{d},0" for a, b, c, d in zip(t, x, y, z)]
    log.write_text("\n".join(lines))
    out = tmp_path / "imported.csv"
    code = cli.main(["demos", "import", str(log), "--name", "imported", "--columns",
                     "t=stamp_ms,x=tool_x,y=tool_y,z=tool_z", "--time-unit", "ms", "--position-unit", "mm",
                     "--points", "600", "--out", str(out)])
    assert code == 0
    d = demos.load(out)
    assert d.t.size == 600 and d.t[-1] == pytest.approx(4.796)
    np.testing.assert_allclose(d.y[0], [0.4, 0.0, 0.3])
    np.testing.assert_allclose(d.y[-1], [0.4 + 0.1 * 4.796, 0.0, 0.3 - 0.05 * 4.796], atol=1e-9)
    assert len(d.provenance["sha256"]) == 64 and "kortex_log.csv" in d.provenance["source"]


def test_bad_imports_and_names_are_exit_2(tmp_path, capsys):
    log = tmp_path / "log.csv"
    log.write_text("time,a,b,c\n0,1,2,3\n1,1,2,3\n2,1,2,3\n3,1,2,3\n")
    assert cli.main(["demos", "import", str(log), "--name", "x", "--columns", "t=time,x=a,y=b,z=q"]) == 2
    assert "no column 'q' for z (columns: time, a, b, c)" in capsys.readouterr().err
    assert cli.main(["demos", "import", str(log), "--name", "x", "--columns", "t=time,x=a,y=b"]) == 2
    assert "missing 'z=COLUMN'" in capsys.readouterr().err
    assert cli.main(["demos", "record", "dance"]) == 2
    assert "no built-in script 'dance' (valid: approach" in capsys.readouterr().err
    with pytest.raises(demos.DemoError, match="unknown demonstration 'dance'"):
        demos.load("dance")
