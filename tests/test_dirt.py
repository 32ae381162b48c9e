"""The dirt is found by the wrist camera (perception.dirt), not given, and wiped only when pressed."""
from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from instruct2act.perception.analyzer import EnvironmentAnalyzer, observation_pose
from instruct2act.worlds.splits import split_seed
from instruct2act.worlds.world import World


@pytest.mark.parametrize("k", range(3))
def test_the_finder_sees_every_spill_and_nothing_else(k):
    seed = split_seed("ci", 50, k)
    with World("tabletop_wide", seed=seed, overrides={"only": ["sponge", "can", "mug", "plate"]}) as w:
        an = EnvironmentAnalyzer.for_world(w, "oracle")
        marks = np.array(w.layout.dirt_marks)
        w.robot.reset(observation_pose(w.robot.kin, tuple(marks.mean(axis=0)), distance=0.55, tilt=0.3))
        an.remember_dirt()
        cells = an.dirt_seen()
        assert len(cells), (w.layout.dirt_shape, w.layout.dirt_colour)
        d = np.linalg.norm(marks[:, None] - cells[None], axis=-1)
        assert d.min(axis=0).max() <= 0.02                          # every cell is on a mark
        assert (d.min(axis=1) <= 0.015).mean() >= 0.8, w.layout.dirt_shape   # most marks are seen
        # the marks gone (wiped), the same view drops every cell it shows clean again
        for b in w.dirt:
            p.resetBasePositionAndOrientation(b, [0, 0, -0.01], [0, 0, 0, 1], physicsClientId=w.client)
        an.remember_dirt()
        assert len(an.dirt_seen()) == 0


def test_a_bare_table_and_the_objects_on_it_are_no_dirt():
    with World("tabletop_wide", seed=split_seed("ci", 51, 0), overrides={"only": ["sponge", "bowl", "tray", "apple"]}) as w:
        for b in w.dirt:
            p.resetBasePositionAndOrientation(b, [0, 0, -0.01], [0, 0, 0, 1], physicsClientId=w.client)
        an = EnvironmentAnalyzer.for_world(w, "oracle")
        for name in ("bowl", "tray", "apple"):
            w.robot.reset(observation_pose(w.robot.kin, tuple(w.pose(name)[0][:2]), distance=0.55, tilt=0.3))
            an.remember_dirt()
        assert len(an.dirt_seen()) == 0


def test_the_wipe_leaf_finds_the_spill_and_presses_it_off(tmp_path):
    from instruct2act.executive.mission import Mission
    from instruct2act.executive.run import run_mission
    from instruct2act.primitives.registry import discover

    plan = ["reach(sponge)", "grasp(sponge)", "wipe(table)", "release(sponge)", "retract()"]
    m = Mission(path=tmp_path / "wipe.yaml", name="wipe", scene="tabletop_wide", seed=split_seed("ci", 52, 0),
                overrides={"only": ["sponge", "can", "glass", "apple"]}, instruction=None, plan=plan, expect=None)
    code, summary = run_mission(m, {}, discover(), tmp_path / "log", view="quiet", interactive=False)
    assert summary["checks"]["wiped(table)"] >= 0.9, summary
    assert code == 0 and summary["success"], summary
