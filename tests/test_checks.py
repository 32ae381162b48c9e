"""The success checks of World: each one made true and false by placing objects (no robot motion).

Placing objects by hand is test set-up only; the tasks themselves are in test_feasibility.py.
"""
from __future__ import annotations

import math

import numpy as np
import pybullet as p
import pytest

from instruct2act.worlds.errors import WorldError
from instruct2act.worlds.world import World


@pytest.fixture(scope="module")
def world():
    with World("tabletop", seed=0) as w:
        yield w


def _put(w: World, name: str, pos, quat=(0, 0, 0, 1)) -> None:
    """Set an object's frame (bottom centre) at ``pos``; the body's COM sits above it."""
    from instruct2act.worlds.objects import CATALOGUE

    R = np.array(p.getMatrixFromQuaternion(quat)).reshape(3, 3)
    com = np.asarray(pos) + R @ np.array(CATALOGUE[name].com)
    p.resetBasePositionAndOrientation(w.objects[name], com.tolist(), list(quat), physicsClientId=w.client)
    p.resetBaseVelocity(w.objects[name], [0, 0, 0], [0, 0, 0], physicsClientId=w.client)


def test_on_and_upright(world):
    w = world
    tray, _ = w.pose("tray")
    assert w.on("can", "table") and not w.on("can", "tray")
    _put(w, "can", tray + [0.03, 0.0, 0.012])
    w.step(120)
    assert w.on("can", "tray") and w.upright("can")
    assert not w.on("can", "table") and not w.on("can", "plate")
    assert w.check("on(can, tray)") is True and w.check(" upright( can ) ") is True
    # knocked over on the table: on the table, not upright
    x, y, _ = w.layout.poses["can"]
    _put(w, "can", [x - 0.06, y, 0.034], p.getQuaternionFromEuler([0, math.pi / 2, 0]))
    w.step(120)
    assert w.on("can", "table") and not w.upright("can")
    # in the box (a container counts as a destination)
    box, _ = w.pose("box")
    _put(w, "apple", box + [0.0, 0.0, 0.01])
    w.step(120)
    assert w.on("apple", "box") and not w.on("apple", "table")


def test_held_is_false_without_a_grasp(world):
    assert not any(world.held(n) for n in world.objects)


def test_poured_counts_the_particles_inside():
    # a world of its own: its water has not come to rest yet, so its particles are bodies to move
    with World("tabletop", seed=0) as w:
        glass, _ = w.pose("glass")
        assert w.poured("bottle", "glass") == 0.0
        for k, b in enumerate(w.particles[:12]):       # drop 12 of 30 into the glass
            a = 2 * math.pi * k / 6
            pos = glass + [0.012 * math.cos(a), 0.012 * math.sin(a), 0.03 + 0.012 * (k // 6)]
            p.resetBasePositionAndOrientation(b, pos.tolist(), [0, 0, 0, 1], physicsClientId=w.client)
        w.step(120)
        assert w.poured("bottle", "glass") == pytest.approx(12 / 30)
        assert w.check("poured(bottle, glass)") == pytest.approx(0.4)
        assert w.check("poured(bottle, glass) >= 0.4") is True and w.check("poured(bottle, glass) > 0.5") is False
        assert w.poured("bottle", "mug") == 0.0


def test_still_water_freezes_and_follows_its_bottle_once_the_bottle_moves():
    with World("tabletop", seed=0) as w:
        w.step(240)
        assert w.water_frozen                         # it came to rest in the untouched bottle
        rest = w.particle_positions().copy()
        inside = w._local("bottle", rest)
        w.step(240)
        assert np.array_equal(w.particle_positions(), rest)
        # the bottle, upright, lifted 3 mm, moved 4 cm and let go: the water stays frozen in it
        pos, quat = w.pose("bottle")
        _put(w, "bottle", pos + [0.04, 0.0, 0.003], quat)
        w.step(240)
        assert w.water_frozen and w.upright("bottle")
        # (it follows every move beyond WATER_THAW_MOVE, 0.3 mm)
        assert np.allclose(w._local("bottle", w.particle_positions()), inside, atol=5e-4)
        assert np.allclose(w.particle_positions()[:, 0] - rest[:, 0], 0.04, atol=2e-3)
        # tipped 30 degrees, past where water moves in it: it thaws, moving with the bottle, in it
        tipped = p.getQuaternionFromEuler([math.radians(30), 0, 0])
        _put(w, "bottle", w.pose("bottle")[0] + [0.0, 0.0, 0.02], tipped)
        w.step(8)
        assert not w.water_frozen
        assert not np.array_equal(w.particle_positions(), rest)
        assert w.inside(w.particle_positions(), "bottle").all()


def _press(w, name, newtons, steps):
    """Push ``name`` down with ``newtons`` for ``steps`` physics steps (a hand on it)."""
    for _ in range(steps):
        p.applyExternalForce(w.objects[name], -1, [0, 0, -newtons], w.pose(name)[0].tolist(), p.WORLD_FRAME,
                             physicsClientId=w.client)
        w.step(1)


def test_wiped_is_the_fraction_under_a_pressing_sponge(world):
    w = world
    marks = np.array(w.layout.dirt_marks)
    cx, cy = marks.mean(axis=0)
    assert w.wiped("table") == 0.0
    sx = np.ptp(marks[:, 0]) + 2 * w.layout.dirt_radius
    # the sponge (90 x 60 mm) resting on the patch's -x half under its own 0.5 N wipes nothing
    _put(w, "sponge", [cx - sx / 2 + 0.02, cy, 0.0])
    w.step(8)
    assert w.wiped("table") == 0.0
    # pressed with 3 N it clears that half only
    _press(w, "sponge", 3.0, 8)
    half = w.wiped("table")
    assert 0.35 <= half <= 0.65
    for dx, dy in ((-1, -1), (-1, 1), (1, -1), (1, 1)):     # four pressed dabs cover the whole patch
        _put(w, "sponge", [cx + dx * (sx / 2 - 0.02), cy + dy * 0.012, 0.0])
        _press(w, "sponge", 3.0, 8)
    assert w.wiped("table") >= 0.9
    # a lifted sponge wipes nothing: the fraction stays where it was
    _put(w, "sponge", [0.2, 0.32, 0.0])
    w.step(30)
    assert w.check("wiped(table)") == pytest.approx(w.wiped("table"))


def test_lifted_and_collateral_compare_with_where_things_stood():
    with World("tabletop", seed=0) as w:
        _lifted_and_collateral(w)


def _lifted_and_collateral(w):
    assert w.check("lifted(can) >= 0.05") is False and w.disturbed() == []
    x, y, z = w.pose("can")[0]
    _put(w, "can", [x, y, z + 0.08])
    assert w.lifted("can") == pytest.approx(0.08, abs=1e-3) and w.check("lifted(can) >= 0.05") is True
    # the can is what the plan names; moved 8 cm up it is disturbed for any other plan
    assert w.disturbed(named={"can"}) == [] and w.disturbed() == ["can moved 8.0 cm"]
    gx, gy, _ = w.pose("glass")[0]
    _put(w, "glass", [gx, gy, 0.05], p.getQuaternionFromEuler([math.pi / 2, 0, 0]))
    assert "glass toppled" in w.disturbed(named={"can"})


def test_stirred_counts_turns_inside_the_container(world):
    w = world
    bowl, _ = w.pose("bowl")
    assert w.stirred("bowl") == 0.0
    from instruct2act.worlds.objects import CATALOGUE

    tip = np.array(CATALOGUE["spoon"].tip)
    pitch = p.getQuaternionFromEuler([0, math.radians(50), 0])
    R = np.array(p.getMatrixFromQuaternion(pitch)).reshape(3, 3)
    n = 96
    for k in range(2 * n + 4):        # two turns (and a step) of the tip around the bowl's axis, 3 cm out
        a = 2 * math.pi * k / n
        target = bowl + [0.03 * math.cos(a), 0.03 * math.sin(a), 0.03]
        _put(w, "spoon", target - R @ tip, pitch)
        w.step(1)
    assert w.stirred("bowl") == pytest.approx(2.0, abs=0.05)
    assert w.stirred("mug") == 0.0


def test_a_tip_sliding_straight_across_the_bowls_axis_is_not_a_stir(world):
    """A line through the axis sweeps half a turn of the tip's angle, of either sign: a
    released spoon falling over in the bowl (bench stir seed 7) took half a turn off."""
    w = world
    bowl, _ = w.pose("bowl")
    from instruct2act.worlds.objects import CATALOGUE

    tip = np.array(CATALOGUE["spoon"].tip)
    pitch = p.getQuaternionFromEuler([0, math.radians(50), 0])
    R = np.array(p.getMatrixFromQuaternion(pitch)).reshape(3, 3)
    before = w.stirred("bowl")        # the shared world may have been stirred already
    for k in range(61):               # from 3 cm on one side to 3 cm on the other, past the axis 1 mm off
        target = bowl + [0.03 - 0.001 * k, 0.001, 0.03]
        _put(w, "spoon", target - R @ tip, pitch)
        w.step(1)
    assert w.stirred("bowl") == pytest.approx(before, abs=0.05)


def test_an_object_dropped_in_the_zone_without_being_presented_is_not_taken(world):
    """The person takes only what the gripper held out still for half a second (the give
    tasks in test_feasibility.py and the give leaf show the taking); a drop falls."""
    w = world
    centre, radius = w.hand_over_zone
    assert not w.given("marker")
    _put(w, "marker", centre)                       # appears in the zone, never held: a drop
    w.step(240)
    assert not w.given("marker") and "marker" not in w._given     # no grip of the hand on it
    assert not w.check("given(marker)")
    assert w.name_of(w.hand) == "person"


@pytest.mark.parametrize("expr, match", [
    ("levitate(can)", r"unknown check 'levitate' \(valid: on, upright, held, lifted, poured, wiped, stirred, given\)"),
    ("on(can)", r"on takes 2 argument\(s\), got 1"),
    ("on can tray", r"expected name\(arg, \.\.\.\)"),
    ("wiped(table) >= lots", r"expected name\(arg, \.\.\.\)"),
    ("wiped(table) >= 1.2.3", r"'1\.2\.3' is not a number"),
    ("upright(kettle)", r"object 'kettle' is not in this world .*canonical names: bottle"),
    ("poured(bottle, spoon)", r"'spoon' is not a container \(valid: .*glass"),
    ("wiped(floor)", r"wiped\(floor\): unknown surface \(valid: table\)"),
])
def test_bad_checks_are_world_errors(world, expr, match):
    with pytest.raises(WorldError, match=match):
        world.check(expr)


def test_the_arm_pressing_on_the_table_is_recorded_as_a_collision():
    # the arm as it held the bottle over the glass in a pour (bench tasks pick_pour #4)
    elbow_down = np.array([-1.29, -2.12, 4.35, -1.55, 0.69, -1.47, 3.91])
    with World("tabletop", seed=0) as w:
        w.step(240)
        assert w.arm_collisions() == []                       # at home nothing touches the arm
        w.robot.reset(elbow_down)
        w.robot.command_positions(elbow_down)             # held there, pressing on the table
        w.step(60)
        hits = w.arm_collisions()
        assert hits and hits[0].startswith("half_arm_2_link on the table ("), hits
        assert w.arm_collisions(min_force=1e4) == []          # the most force seen, not a count


def test_the_bottles_grip_sleeve_is_drawn_as_it_collides_and_not_in_the_waters_way():
    """The round sleeve the pads hold (ObjectModel.grip_band) is solid for everything but the water,
    which falls through it to the bottom, and the camera sees it where it collides: no invisible band."""
    from instruct2act.worlds.objects import CATALOGUE, grip_band_link

    r, z0, z1 = CATALOGUE["bottle"].grip_band
    with World("tabletop", seed=0, overrides={"objects": {"bowl": None, "box": None}}) as w:
        b = w.objects["bottle"]
        band = grip_band_link("bottle")
        T = w.transform("bottle")
        drop = w.particles[0]
        inside = T[:3, 3] + [0.0, 0.0, (z0 + z1) / 2]          # in the middle of the solid band
        p.resetBasePositionAndOrientation(drop, inside.tolist(), [0, 0, 0, 1], physicsClientId=w.client)
        w.step(240)
        assert p.getBasePositionAndOrientation(drop, physicsClientId=w.client)[0][2] < z0, "the water rests on the band"
        # a sphere just outside the band's radius, and inside the wall's corners, is pushed out by it
        ball = p.createMultiBody(0.01, p.createCollisionShape(p.GEOM_SPHERE, radius=0.004, physicsClientId=w.client),
                                 basePosition=(T[:3, 3] + [r - 0.002, 0.0, 0.08]).tolist(), physicsClientId=w.client)
        p.stepSimulation(physicsClientId=w.client)
        touch = {c[4] for c in p.getContactPoints(bodyA=ball, bodyB=b, physicsClientId=w.client)}
        assert band in touch, touch
        p.removeBody(ball, physicsClientId=w.client)
        eye, at = T[:3, 3] + [-0.3, 0.0, 0.15], T[:3, 3] + [0.0, 0.0, 0.1]
        img = p.getCameraImage(160, 160, p.computeViewMatrix(eye.tolist(), at.tolist(), [0, 0, 1]),
                               p.computeProjectionMatrixFOV(50, 1, 0.01, 2), renderer=p.ER_TINY_RENDERER,
                               flags=p.ER_SEGMENTATION_MASK_OBJECT_AND_LINKINDEX, physicsClientId=w.client)
        seg = np.asarray(img[4]).reshape(160, 160)
        mine = (seg & ((1 << 24) - 1)) == b
        assert mine.sum() > 500
        sleeve = ((seg[mine] >> 24) - 1) == band
        assert sleeve.sum() > 0.3 * mine.sum(), "the sleeve is not drawn"
