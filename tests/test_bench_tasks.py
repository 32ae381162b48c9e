"""`instruct2act bench tasks`: randomised trials, their attribution, and a smoke run end to end."""
import json
import math
import re
from pathlib import Path

import pytest

from instruct2act.executive import cli
import numpy as np

from instruct2act.executive.bench_tasks import GRASPABLE, TASKS, attribute, load_tasks, sentences, trial, variants
from instruct2act.worlds.scene import load_scene

PARSER_DATA = Path(__file__).resolve().parents[1] / "parser" / "data"


def _norm(s):
    return re.sub(r"[^a-z ]", "", s.lower()).strip()


def test_the_phrasings_are_no_parser_training_material():
    seen = set()
    for split in ("train", "val", "select", "test"):
        for line in (PARSER_DATA / f"{split}.jsonl").read_text().splitlines():
            seen.add(_norm(json.loads(line)["instruction"]))
    spec = load_tasks()
    assert set(spec) == set(TASKS) | {"clauses"}
    full = [(sp, t, s) for sp, t, s in sentences(spec) if not t.startswith("clause:")]
    for _, _, s in full:
        assert _norm(s) not in seen, s
    # at least 200 distinct hand-written sentences over the eight tasks, 15 a task, half a split
    assert len({_norm(s) for _, _, s in full}) >= 200
    for task in TASKS:
        for split in ("dev", "test"):
            assert len(spec[task][split]) >= 8, (task, split)
    # each sentence belongs to one split
    for task in spec:
        groups = spec[task].values() if task == "clauses" else [spec[task]]
        for g in groups:
            assert not {_norm(s) for s in g["dev"]} & {_norm(s) for s in g["test"]}, task


NEAR_TWIN = 0.95    # cosine of the default embedder's sentence vectors: at or above it, a near-twin


def test_no_bench_sentence_is_a_near_twin_of_the_parsers_material():
    """Every full bench sentence (filled with its first variant) against every design-set row
    (train, val, select, test) and every rule-design probe sentence: refused at cosine >= 0.95.
    Chain clause forms are building blocks ("wipe the table"), judged inside their frames."""
    from instruct2act.parser.embedder import Embedder
    from instruct2act.parser.research.constructions import rows

    ref = []
    for split in ("train", "val", "select", "test"):
        ref += [json.loads(line)["instruction"] for line in (PARSER_DATA / f"{split}.jsonl").read_text().splitlines()]
    ref += [s for _, s, _ in rows()]
    bench = [s for _, t, s in sentences() if not t.startswith("clause:")]
    e = Embedder()
    R, B = e.encode(ref)[0], e.encode(bench)[0]
    R /= np.linalg.norm(R, axis=1, keepdims=True)
    B /= np.linalg.norm(B, axis=1, keepdims=True)
    C = B @ R.T
    twins = [(bench[i], ref[int(C[i].argmax())], round(float(C[i].max()), 3)) for i in np.flatnonzero(C.max(1) >= NEAR_TWIN)]
    assert not twins, twins


def test_variants_cover_every_sensible_argument():
    pp = {(v["o"], v["d"]) for v in variants("pick_place")}
    for d in ("tray", "plate", "box", "bowl", "table"):
        assert ("can", d) in pp
    assert ("spoon", "mug") in pp and ("marker", "glass") in pp and ("can", "mug") not in pp
    assert ("mug", "box") not in pp            # wider than the box's opening
    assert {v["c"] for v in variants("pick_pour")} == {"glass", "mug", "bowl"}
    assert {(v["t"], v["c"]) for v in variants("stir")} == {(t, c) for t in ("spoon", "marker")
                                                            for c in ("bowl", "mug", "glass")}
    assert {v["o"] for v in variants("pick_give")} == set(GRASPABLE) == {v["o"] for v in variants("pick_up")}


def test_splits_draw_disjoint_trials_and_say_what_they_must():
    spec = load_tasks()
    for task in TASKS:
        dev = [trial(task, k, 0, spec, "dev") for k in range(12)]
        test = [trial(task, k, 0, spec, "test") for k in range(12)]
        assert dev[0] == trial(task, 0, 0, spec, "dev")                         # seeded
        assert not {t["world_seed"] for t in dev} & {t["world_seed"] for t in test}
        for t in test:
            low = t["instruction"].lower()
            # the sentence names every object of the gold plan but the defaults it may leave unsaid
            named = {a.strip() for s in t["gold"] for a in s[s.index("(") + 1:-1].split(",")} - {"", "table", "person"}
            for o in named - {"bottle", "sponge", "spoon"}:
                assert o in low, (o, t["instruction"])
            scene = load_scene("tabletop_wide", t["overrides"])
            layout = scene.sample(t["world_seed"])                            # it can be laid
            assert named <= set(layout.poses)
            assert 3 <= len(layout.poses) - len(named) <= 6                    # 3-6 distractors
            hx, hy, _ = scene.hand_over.centre
            assert 0.0 <= hx <= 0.45 and hy == pytest.approx(0.60)


def test_wide_tables_lay_objects_anywhere_and_close():
    spec = load_tasks()
    xs, ys, gaps, yaws = [], [], [], []
    from instruct2act.worlds.objects import FOOTPRINT
    for k in range(40):
        t = trial("pick_place", k, 0, spec, "dev")
        scene = load_scene("tabletop_wide", t["overrides"])
        lay = scene.sample(t["world_seed"])
        for n, (x, y, yaw) in lay.poses.items():
            xs.append(x), ys.append(y), yaws.append(yaw)
            assert math.hypot(x, y) >= 0.16 + FOOTPRINT[n] - 1e-9
            for m, (x2, y2, _) in lay.poses.items():
                if m < n:
                    gaps.append(math.hypot(x - x2, y - y2) - FOOTPRINT[n] - FOOTPRINT[m])
    assert min(xs) < 0.31 and max(xs) > 0.55 and min(ys) < -0.36 and max(ys) > 0.36
    assert min(gaps) >= 0.01 - 1e-9 and min(gaps) < 0.03
    assert max(yaws) - min(yaws) > 5.0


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
    # every check met, but a distractor was knocked over: collateral
    reason, detail = attribute({"plan": gold, "halted": None, "checks": {"held(can)": True},
                                "collisions": [], "collateral": ["mug toppled"]}, gold)
    assert reason == "collateral" and "mug toppled" in detail


def test_bench_tasks_smoke_runs_the_pipeline_and_writes_the_interface_json(tmp_path, capsys):
    out = tmp_path / "tasks.json"
    assert cli.main(["bench", "tasks", "--trials", "1", "--task", "pick_up", "--task", "pick_give",
                     "--out", str(tmp_path / "runs"), "--json", str(out)]) == 0
    res = json.loads(out.read_text())
    assert res["mode"] == "instruction" and set(res["tasks"]) == {"pick_up", "pick_give"}
    assert res["split"] == "dev" and res["layout"] == "tabletop_wide"
    for name, row in res["tasks"].items():
        assert set(row) == {"trials", "successes", "parse_s_max", "sim_s_median", "wall_s_median", "failures"}
        assert set(row["failures"]) <= {"planning", "perception", "motion", "collateral", "system"}
        assert sum(row["failures"].values()) == row["trials"] - row["successes"]
        # the parser ran (its speed is the benchmark's figure, not this test's: on a starved
        # machine one parse took 27 s)
        assert row["parse_s_max"] > 0.0 and row["sim_s_median"] > 5.0
    for t in res["trials"]:
        assert t["instruction"] and t["split"] == "dev"
        if not t["success"]:
            assert Path(t["run_dir"], "summary.json").is_file()
            assert t["reason"] in res["tasks"][t["task"]]["failures"]
        else:
            assert not Path(tmp_path / "runs" / f"{t['task']}-{t['trial']:02d}").exists()
    text = capsys.readouterr().out
    assert "paper (real arm)" in text and "17/20" in text and "split: dev" in text


@pytest.mark.parametrize("argv, message", [
    (["--trials", "0"], "--trials must be at least 1"),
    (["--jobs", "99"], "--jobs must be between 1"),
])
def test_bad_arguments_are_one_line_exit_2(argv, message, capsys):
    assert cli.main(["bench", "tasks", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err

