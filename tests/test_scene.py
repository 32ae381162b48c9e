"""The tabletop scene: the file, its validation, the twelve objects, seeded layouts and determinism."""
from __future__ import annotations

import math

import numpy as np
import pytest

from instruct2act.worlds.errors import SceneError, WorldError
from instruct2act.worlds.objects import CATALOGUE, FOOTPRINT
from instruct2act.worlds.scene import OBJECT_NAMES, load_scene
from instruct2act.worlds.world import World


def _write(tmp_path, text: str):
    path = tmp_path / "scene.yaml"
    path.write_text(text)
    return str(path)


GOOD = """
name: t
table: {size: [1.0, 1.2, 0.04], centre: [0.3, 0.0], friction: 0.5}
hand_over: {centre: [0.15, 0.6, 0.2], radius: 0.1}
dirt: {x: 0.3, y: 0.0, size: [0.1, 0.08], grid: [5, 4]}
objects:
  can: {x: [0.4, 0.45], y: 0.2}
"""


def test_tabletop_has_all_twelve_objects_on_the_table():
    spec = load_scene("tabletop")
    assert set(spec.objects) == set(OBJECT_NAMES)
    (x0, x1), (y0, y1) = spec.table.x_range, spec.table.y_range
    assert x0 < 0 < x1 and y0 < 0 < y1          # the robot base stands on the table
    for seed in range(40):
        layout = spec.sample(seed)
        for name, (x, y, _) in layout.poses.items():
            r = FOOTPRINT[name]
            assert x0 + r <= x <= x1 - r and y0 + r <= y <= y1 - r
        names = list(layout.poses)
        for i, a in enumerate(names):         # no two footprints overlap
            for b in names[i + 1:]:
                (xa, ya, _), (xb, yb, _) = layout.poses[a], layout.poses[b]
                assert math.hypot(xa - xb, ya - yb) >= FOOTPRINT[a] + FOOTPRINT[b]


def test_seed_decides_the_layout():
    spec = load_scene()
    assert spec.sample(3) == spec.sample(3)
    assert spec.sample(3) != spec.sample(4)


def test_objects_are_realistic_and_graspable():
    for name, m in CATALOGUE.items():
        assert 0.01 <= m.mass <= 0.5, name
        assert 0.3 <= m.friction <= 1.0, name
    for name in ("bottle", "glass", "mug", "can", "apple"):      # taken across their body
        assert 2 * CATALOGUE[name].extra["radius"] <= 0.075, name
    for name in ("glass", "mug", "bowl", "box", "bottle"):      # hollow: something can go in
        assert CATALOGUE[name].inner is not None and len(CATALOGUE[name].parts) >= 5, name
    for name in ("spoon", "marker"):                              # long, thin, handle tall enough for the pads
        m = CATALOGUE[name]
        assert FOOTPRINT[name] >= 0.065 and 0.012 <= m.height <= 0.02
    colours = [m.colour for m in CATALOGUE.values()]
    assert len(set(colours)) == len(colours)                      # every object its own colour


def test_overrides_move_and_remove_objects():
    spec = load_scene("tabletop", {"objects": {"can": {"x": 0.5, "y": 0.1}, "marker": None}})
    assert "marker" not in spec.objects
    assert spec.objects["can"].x.lo == spec.objects["can"].x.hi == 0.5
    assert set(load_scene("tabletop", {"only": ["can", "tray"]}).objects) == {"can", "tray"}


@pytest.mark.parametrize("text, match", [
    (GOOD.replace("can:", "kettle:"), r"scene\.yaml: objects\.kettle: unknown object \(valid: bottle, glass"),
    (GOOD.replace("x: [0.4, 0.45]", "x: [1.4, 1.45]"), r"scene\.yaml: objects\.can\.x: .* off the table \(valid x:"),
    (GOOD.replace("x: [0.4, 0.45]", "x: [0.05, 0.1]").replace("y: 0.2", "y: 0.0"),
     r"objects\.can: its range reaches within .* of the robot base"),
    (GOOD.replace("friction: 0.5", "friction: 0.5, colour: red"), r"table\.colour: unknown key \(valid: size, centre, friction\)"),
    (GOOD.replace("{x: [0.4, 0.45], y: 0.2}", "{x: [0.4, 0.45]}"), r"objects\.can\.y: missing"),
    (GOOD.replace("grid: [5, 4]", "grid: [5]"), r"dirt\.grid: expected two positive integers"),
    (GOOD.replace("radius: 0.1}", "radius: 0.1"), r"scene\.yaml:.*malformed YAML"),
    (GOOD.replace("x: [0.4, 0.45]", "x: [0.45, 0.4]"), r"objects\.can\.x: range \[lo, hi\] has hi < lo"),
    (GOOD.replace("grid: [5, 4]}", "grid: [5, 4], shapes: [patch, puddle]}"),
     r"dirt\.shapes: expected a list of names from patch, streak, spots"),
    (GOOD.replace("grid: [5, 4]}", "grid: [5, 4], colours: [mud]}"),
     r"dirt\.colours: expected a list of names from coffee, wine"),
    (GOOD.replace("name: t", "name: t\ngap: 0.5"), r"gap: expected metres between footprints in 0 \.\. 0\.1"),
])
def test_bad_scene_files_name_file_key_and_choices(tmp_path, text, match):
    with pytest.raises(SceneError, match=match):
        load_scene(_write(tmp_path, text))


def test_a_wide_table_that_cannot_be_laid_says_which_object():
    crowded = {"only": list(OBJECT_NAMES), "objects": {n: {"x": [0.36, 0.40], "y": [0.0, 0.04]} for n in OBJECT_NAMES}}
    with pytest.raises(SceneError, match=r"objects\.\w+: no pose in its range clears the other objects"):
        load_scene("tabletop_wide", crowded).sample(0)


def test_spills_come_in_shapes_and_colours_and_tabletop_keeps_its_patch():
    wide = load_scene("tabletop_wide", {"only": ["sponge"]})
    seen = {(lay.dirt_shape, lay.dirt_colour) for lay in (wide.sample(s) for s in range(60))}
    assert {s for s, _ in seen} == {"patch", "streak", "spots"} and len({c for _, c in seen}) == 5
    lay = load_scene("tabletop").sample(3)
    assert lay.dirt_shape == "patch" and lay.dirt_colour == "coffee" and len(lay.dirt_marks) == 20
    xs = sorted({round(x, 6) for x, _ in lay.dirt_marks})
    assert len(xs) == 5 and xs[-1] - xs[0] == pytest.approx(0.08)      # the 5 x 4 grid over 10 x 8 cm


def test_unknown_scene_and_override_names():
    with pytest.raises(SceneError, match=r"scene: unknown scene 'kitchen' \(valid: tabletop, tabletop_wide\)"):
        load_scene("kitchen")
    with pytest.raises(SceneError, match=r"objects\.teapot: unknown object \(valid: bottle"):
        load_scene("tabletop", {"objects": {"teapot": {"x": 0.4, "y": 0.0}}})
    with pytest.raises(SceneError, match=r"objects\.can\.y: .* off the table"):
        load_scene("tabletop", {"objects": {"can": {"y": 2.0}}})
    assert issubclass(SceneError, WorldError) and SceneError.exit_code == 2


def test_world_builds_the_scene_at_rest():
    with World("tabletop", seed=1) as w:
        assert set(w.objects) == set(OBJECT_NAMES)
        assert len(w.particles) == 30
        w.step(120)
        for name in w.objects:
            pos, _ = w.pose(name)
            x, y, _ = w.layout.poses[name]
            assert np.allclose(pos[:2], [x, y], atol=2e-3), name
            assert abs(pos[2]) < 2e-3, name
            assert w.upright(name), name
            assert w.on(name, "table"), name
        assert w.inside(w.particle_positions(), "bottle").all()      # all the water is in the bottle
        assert w.wiped("table") == 0.0
        assert w.name_of(w.objects["can"]) == "can" and w.name_of(w.table) == "table"


def test_same_seed_same_physics_bit_for_bit():
    def run(seed: int) -> np.ndarray:
        with World("tabletop", seed=seed) as w:
            q = w.robot.q.copy()
            q[0] += 0.4
            w.robot.command_positions(q)
            w.step(180)
            return w.state()

    a, b = run(2), run(2)
    assert a.shape == b.shape and np.array_equal(a, b)
    assert not np.array_equal(a, run(3))


def test_world_with_a_mission_override():
    with World("tabletop", seed=0, overrides={"only": ["can", "tray"], "objects": {"can": {"x": 0.5, "y": 0.2}}},
               camera=None) as w:
        assert set(w.objects) == {"can", "tray"} and w.particles == []
        pos, _ = w.pose("can")
        assert np.allclose(pos[:2], [0.5, 0.2], atol=2e-3)
        with pytest.raises(WorldError, match=r"object 'bottle' is not in this world \(present: "):
            w.check("upright(bottle)")
