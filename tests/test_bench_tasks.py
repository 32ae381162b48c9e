"""`instruct2act bench tasks`: randomised trials, their attribution, and a smoke run end to end."""
import json
import math
import re
from pathlib import Path

import pytest

from instruct2act.executive import cli
from instruct2act.executive.bench_tasks import SPREAD, TASKS, attribute, load_tasks, trial
from instruct2act.worlds.scene import load_scene

PARSER_DATA = Path(__file__).resolve().parents[1] / "parser" / "data"


def _norm(s):
    return re.sub(r"[^a-z ]", "", s.lower()).strip()


def test_the_phrasings_are_no_parser_training_material():
    seen = set()
    for split in ("train", "val", "select"):
        for line in (PARSER_DATA / f"{split}.jsonl").read_text().splitlines():
            seen.add(_norm(json.loads(line)["instruction"]))
    spec = load_tasks()
    assert set(spec) == set(TASKS)
    n = 0
    for t in spec.values():
        for v in t["variants"]:
            for ph in t["phrasings"]:
                n += 1
                assert _norm(ph.format(**v)) not in seen, ph
    assert n >= 40


def test_trials_spread_the_objects_and_vary_the_distractors():
    spec = load_tasks()
    base = load_scene("tabletop")
    poses, present = {}, []
    for k in range(20):
        t = trial("pick_place", k, 0, spec["pick_place"])
        assert t == trial("pick_place", k, 0, spec["pick_place"])          # seeded
        scene = load_scene("tabletop", t["overrides"])
        layout = scene.sample(t["world_seed"])                              # never overlapping (the sampler's rule)
        present.append(frozenset(layout.poses))
        for name in ("can", "apple", "tray", "plate"):
            if name in layout.poses:
                poses.setdefault(name, []).append(layout.poses[name])
        assert any(name in layout.poses for name in ("can", "apple"))
    assert len(set(present)) >= 15                                       # distractor subsets differ
    for name, ps in poses.items():
        o = base.objects[name]
        cx, cy = (o.x.lo + o.x.hi) / 2, (o.y.lo + o.y.hi) / 2
        dx = max(abs(x - cx) for x, _, _ in ps)
        dy = max(abs(y - cy) for _, y, _ in ps)
        assert dx <= SPREAD + 1e-9 and dy <= SPREAD + 1e-9
        if len(ps) >= 8:
            assert max(dx, dy) > 0.035, name                               # much more than today's +-1 cm
    cans = [yaw for _, _, yaw in poses.get("can", [])]
    assert cans and max(cans) - min(cans) > math.pi / 2                    # a round object: any yaw


def test_failures_are_attributed_like_the_paper():
    gold = ["reach(can)", "grasp(can)", "lift(can)"]
    assert attribute({"plan": ["reach(apple)"], "halted": None}, gold)[0] == "planning"
    assert attribute({"plan": gold, "halted": "locate(can): can not found in the wrist camera view"}, gold)[0] \
        == "perception"
    assert attribute({"plan": gold, "halted": "grasp(can): missed: nothing between the pads"}, gold)[0] == "motion"
    assert attribute({"plan": gold, "halted": "the mission did not finish within 400 simulated seconds"},
                     gold)[0] == "system"
    reason, detail = attribute({"plan": gold, "halted": None, "checks": {"held(can)": False}}, gold)
    assert reason == "motion" and "held(can)" in detail
    # every check met, but the arm leant on the table on the way: a collision, not a success
    reason, detail = attribute({"plan": gold, "halted": None, "checks": {"held(can)": True},
                                "collisions": ["half_arm_2_link on the table (175 N)"]}, gold)
    assert reason == "motion" and detail.startswith("collision") and "half_arm_2_link on the table" in detail


def test_bench_tasks_smoke_runs_the_pipeline_and_writes_the_interface_json(tmp_path, capsys):
    out = tmp_path / "tasks.json"
    assert cli.main(["bench", "tasks", "--trials", "1", "--task", "pick_up", "--task", "pick_give",
                     "--out", str(tmp_path / "runs"), "--json", str(out)]) == 0
    res = json.loads(out.read_text())
    assert res["mode"] == "instruction" and set(res["tasks"]) == {"pick_up", "pick_give"}
    for name, row in res["tasks"].items():
        assert set(row) == {"trials", "successes", "parse_s_max", "sim_s_median", "wall_s_median", "failures"}
        assert row["trials"] == 1 and 0 <= row["successes"] <= 1
        assert set(row["failures"]) <= {"planning", "perception", "motion", "system"}
        assert sum(row["failures"].values()) == row["trials"] - row["successes"]
        # the parser ran (its speed is the benchmark's figure, not this test's: on a starved
        # machine one parse took 27 s)
        assert row["parse_s_max"] > 0.0 and row["sim_s_median"] > 5.0
    for t in res["trials"]:
        assert t["instruction"] and (t["success"] or Path(t["run_dir"]).is_dir())
    text = capsys.readouterr().out
    assert "paper (real arm)" in text and "17/20" in text


@pytest.mark.parametrize("argv, message", [
    (["--trials", "0"], "--trials must be at least 1"),
    (["--jobs", "99"], "--jobs must be between 1"),
])
def test_bad_arguments_are_one_line_exit_2(argv, message, capsys):
    assert cli.main(["bench", "tasks", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err

