"""The sub-action grammar: templates, plan strings, chain rules, sensible arguments."""
import json

import pytest

from instruct2act.parser.bench import dev_set_path
from instruct2act.parser.grammar import (Frame, PlanError, canonical, chain_steps, parse_step, skeletons,
                                         validate_plan)

DEV = dev_set_path()


def test_pick_and_place_template_matches_the_spec():
    assert Frame("pick_place", {"o": "bottle", "d": "tray"}).steps() == [
        "reach(bottle)", "grasp(bottle)", "lift(bottle)", "move(bottle, tray)", "place(bottle, tray)",
        "release(bottle)", "retract()"]


def test_defaults_and_missing_arguments():
    assert Frame("stir", {"c": "?"}).steps()[0] == "reach(spoon)"
    assert Frame("stir", {"c": "?"}).steps()[4] == "stir(?)"
    assert Frame("clean").steps() == ["reach(sponge)", "grasp(sponge)", "wipe(table)",
                                      "release(sponge)", "retract()"]
    plan = ["reach(?)", "grasp(?)", "lift(?)", "move(?, tray)", "place(?, tray)", "release(?)", "retract()"]
    assert validate_plan(plan) == [Frame("pick_place", {"o": "?", "d": "tray"})]


def test_pour_then_put_is_one_template_and_pour_puts_back_on_the_table():
    pour = Frame("pour", {"o": "bottle", "c": "mug"}).steps()
    assert pour[5] == "place(bottle, table)" and len(pour) == 8
    put = Frame("pour_put", {"o": "bottle", "c": "mug", "d": "tray"}).steps()
    assert put[5:7] == ["move(bottle, tray)", "place(bottle, tray)"] and len(put) == 9
    assert [f.task for f in validate_plan(put)] == ["pour_put"]


def test_a_pour_and_a_put_of_the_poured_vessel_are_one_template():
    pour = Frame("pour", {"o": "bottle", "c": "mug"})
    wipe = Frame("clean", {"t": "sponge"})
    put = lambda o, d: Frame("pick_place", {"o": o, "d": d})  # noqa: E731
    pour_put = Frame("pour_put", {"o": "bottle", "c": "mug", "d": "tray"})
    assert canonical([pour, put("bottle", "tray")]) == ([pour_put], [[0, 1]])
    assert canonical([wipe, pour, put("bottle", "table")]) == ([wipe, pour], [[0], [1, 2]])   # puts back
    # a put of another object, or after a pour into a container not named, is a task of its own
    assert canonical([pour, put("can", "tray")]) == ([pour, put("can", "tray")], [[0], [1]])
    unnamed = Frame("pour", {"o": "bottle", "c": "?"})
    assert canonical([unnamed, put("bottle", "tray")])[0] == [unnamed, put("bottle", "tray")]
    # the decoder gives the canonical form
    import numpy as np

    from instruct2act.parser.decode import decode_frames
    from instruct2act.parser.grammar import TASKS, VALUES
    from instruct2act.parser.model import SLOTS
    t = np.full((3, len(TASKS) + 1), -9.0)
    t[0, TASKS.index("pour")] = t[1, TASKS.index("pick_place")] = t[2, len(TASKS)] = 0.0
    s = np.full((3, len(SLOTS), len(VALUES)), -9.0)
    for f, slot, v in [(0, "o", "bottle"), (0, "c", "mug"), (1, "o", "bottle"), (1, "d", "tray")]:
        s[f, SLOTS.index(slot), VALUES.index(v)] = 0.0
    d = decode_frames(t, s)
    assert d.frames == [pour_put] and d.plan == pour_put.steps() and len(d.step_confidence) == 9


def test_chain_round_trip_and_rules():
    frames = [Frame("pick_place", {"o": "can", "d": "box"}), Frame("clean", {"t": "sponge"}),
              Frame("pick_up", {"o": "apple"})]
    assert validate_plan(chain_steps(frames)) == frames
    with pytest.raises(PlanError, match="pick-up only last"):
        validate_plan(chain_steps([Frame("pick_up", {"o": "can"}), Frame("clean", {"t": "sponge"})]))
    with pytest.raises(PlanError, match="at most 3"):
        validate_plan(chain_steps([Frame("clean", {"t": "sponge"})] * 4))


@pytest.mark.parametrize("bad, match", [
    ("move(can tray)", "unknown argument"), ("fly(can)", "malformed step"), ("reach(door)", "unknown argument"),
])
def test_malformed_steps(bad, match):
    with pytest.raises(PlanError, match=match):
        parse_step(bad)


def test_insensible_arguments_are_not_plans():
    with pytest.raises(PlanError, match="not a chain"):
        validate_plan(Frame("pour", {"o": "bottle", "c": "tray"}).steps())   # pour into a tray
    with pytest.raises(PlanError, match="not a chain"):
        validate_plan(Frame("pick_place", {"o": "apple", "d": "mug"}).steps())  # only a spoon or marker in a mug
    assert validate_plan(Frame("pick_place", {"o": "spoon", "d": "mug"}).steps())
    with pytest.raises(PlanError, match="empty plan"):
        validate_plan(["retract()"], unsupported=True)


def test_skeletons_are_every_allowed_chain():
    sk = skeletons()
    assert sk[0] == () and len(sk) == 1 + 7 + 6 * 7 + 6 * 6 * 7
    assert all("pick_up" not in s[:-1] for s in sk)


def test_every_dev_set_plan_is_in_the_grammar():
    rows = [json.loads(line) for line in DEV.read_text().splitlines() if line.strip()]
    assert len(rows) == 120
    for r in rows:
        validate_plan(r["plan"], r["unsupported"])
