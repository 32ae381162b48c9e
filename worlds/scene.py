"""Scene files: YAML -> typed, validated specs, and the seeded layout they produce.

A scene file (``worlds/scenes/<name>.yaml``) says which objects stand on the
table, the range each pose is drawn from, the dirt patch and the hand-over zone.
A value written as a number is fixed; a value written as ``[lo, hi]`` is drawn
uniformly with the world's seed, so the file itself states what randomises.
Everything is checked here, at the edge; a :class:`SceneError` names the file,
the key and the valid choices. The rest of ``worlds`` receives only the
dataclasses below.

This module is pure Python (yaml + numpy): it never imports PyBullet.
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from .errors import SceneError
from .objects import FOOTPRINT

OBJECT_NAMES = ("bottle", "glass", "mug", "bowl", "spoon", "sponge", "tray", "plate", "box", "can", "apple", "marker")
SCENES_DIR = Path(__file__).with_name("scenes")

BASE_KEEP_OUT = 0.16          # nothing is placed within this radius of the robot base
MAX_TRIES = 50                # rejection-sampling attempts per object
MAX_LAYOUTS = 20              # whole-table redraws before giving up

_TOP_KEYS = ("name", "table", "hand_over", "dirt", "objects", "gap")
_REQUIRED_TOP = ("table", "hand_over", "dirt", "objects")
_TABLE_KEYS = ("size", "centre", "friction")
_HAND_KEYS = ("centre", "radius")
_DIRT_KEYS = ("x", "y", "size", "grid", "yaw", "shapes", "colours")
DIRT_SHAPES = ("patch", "streak", "spots")
# what was spilt: rgba of its marks (all far from the table's lacquered wood in colour)
DIRT_COLOURS = {"coffee": (0.35, 0.22, 0.08, 1.0), "wine": (0.45, 0.05, 0.15, 1.0), "ink": (0.10, 0.15, 0.45, 1.0),
                "grass": (0.25, 0.45, 0.10, 1.0), "soot": (0.18, 0.18, 0.18, 1.0)}
GAP = 0.005                   # m between two objects' footprints (a scene's ``gap`` may say more)
_OBJECT_KEYS = ("x", "y", "yaw")


@dataclass(frozen=True)
class Range:
    """A scalar that is either fixed (lo == hi) or drawn uniformly with the seed."""

    lo: float
    hi: float

    def sample(self, rng: np.random.Generator) -> float:
        # Always draw, so a fixed value does not shift the random stream of later keys.
        u = rng.random()
        return float(self.lo + (self.hi - self.lo) * u)

    @property
    def random(self) -> bool:
        return self.hi > self.lo


@dataclass(frozen=True)
class TableSpec:
    size: tuple[float, float, float]   # x, y extent of the top and its thickness
    centre: tuple[float, float]        # xy of the top's centre in the base frame; the top is at z = 0
    friction: float

    @property
    def x_range(self) -> tuple[float, float]:
        return self.centre[0] - self.size[0] / 2, self.centre[0] + self.size[0] / 2

    @property
    def y_range(self) -> tuple[float, float]:
        return self.centre[1] - self.size[1] / 2, self.centre[1] + self.size[1] / 2


@dataclass(frozen=True)
class HandOverSpec:
    centre: tuple[float, float, float]
    radius: float


@dataclass(frozen=True)
class DirtSpec:
    x: Range                      # centre of the patch
    y: Range
    size: tuple[float, float]     # extent along x, y
    grid: tuple[int, int]         # markers along x, y
    yaw: Range = Range(0.0, 0.0)  # turn of the patch about +z
    shapes: tuple[str, ...] = ("patch",)   # drawn per seed (DIRT_SHAPES)
    colours: tuple[str, ...] = ("coffee",)  # drawn per seed (DIRT_COLOURS)

    @property
    def footprint(self) -> float:
        # the patch plus room for the wiping tool to sweep past its edge
        return 0.5 * math.hypot(*self.size) + 0.05

    def marks(self, centre: tuple[float, float], rng: np.random.Generator
              ) -> tuple[tuple[tuple[float, float], ...], float, str, str]:
        """The marks of one spill at ``centre``: their centres, their radius, the colour's and the shape's name.

        ``patch`` is the grid over ``size``; ``streak`` a line of twice as many marks along the
        patch's diagonal; ``spots`` as many marks scattered over the ellipse in ``size``. All are
        turned by ``yaw`` and stay inside the footprint the layout keeps clear."""
        shape = self.shapes[int(rng.integers(len(self.shapes)))]
        colour = self.colours[int(rng.integers(len(self.colours)))]
        yaw = self.yaw.sample(rng)
        (sx, sy), (nx, ny) = self.size, self.grid
        rad = 0.45 * min(sx / nx, sy / ny)
        if shape == "patch":
            local = [(-sx / 2 + sx * (i + 0.5) / nx, -sy / 2 + sy * (j + 0.5) / ny) for i in range(nx) for j in range(ny)]
        elif shape == "streak":
            n, length = 2 * max(nx, ny), math.hypot(sx, sy)
            local = [(-length / 2 + length * (i + 0.5) / n, 0.0) for i in range(n)]
        else:
            local = []
            while len(local) < nx * ny:
                u, v = rng.uniform(-1.0, 1.0, 2)
                if u * u + v * v <= 1.0:
                    local.append((u * (sx / 2 - rad), v * (sy / 2 - rad)))
        c, s_ = math.cos(yaw), math.sin(yaw)
        pts = tuple((centre[0] + c * x - s_ * y, centre[1] + s_ * x + c * y) for x, y in local)
        return pts, rad, colour, shape


@dataclass(frozen=True)
class ObjectSpec:
    name: str
    x: Range
    y: Range
    yaw: Range


@dataclass(frozen=True)
class Layout:
    """One seeded draw of a scene: where everything starts."""

    poses: dict[str, tuple[float, float, float]]   # name -> (x, y, yaw) of the object's bottom centre
    dirt_centre: tuple[float, float]
    dirt_marks: tuple[tuple[float, float], ...] = ()   # centres of the dirt's marks
    dirt_radius: float = 0.0
    dirt_colour: str = "coffee"
    dirt_shape: str = "patch"


@dataclass(frozen=True)
class SceneSpec:
    name: str
    path: str
    table: TableSpec
    hand_over: HandOverSpec
    dirt: DirtSpec
    objects: dict[str, ObjectSpec] = field(default_factory=dict)
    gap: float = GAP              # m kept between two footprints (and the dirt's)

    def sample(self, seed: int) -> Layout:
        """Draw the initial layout for ``seed``: same seed, same layout, bit for bit.

        Objects are drawn in file order; one that would overlap an earlier one (or the
        dirt patch) is redrawn, so any seed gives a collision-free table.
        """
        rng = np.random.default_rng(seed)
        for _ in range(MAX_LAYOUTS):       # a dead end redraws the whole table from the same stream
            dirt = (self.dirt.x.sample(rng), self.dirt.y.sample(rng))
            placed: list[tuple[float, float, float]] = [(dirt[0], dirt[1], self.dirt.footprint)]
            poses: dict[str, tuple[float, float, float]] = {}
            for name, spec in self.objects.items():
                r = FOOTPRINT[name]
                for _ in range(MAX_TRIES):
                    x, y, yaw = spec.x.sample(rng), spec.y.sample(rng), spec.yaw.sample(rng)
                    if (all(math.hypot(x - px, y - py) >= r + pr + self.gap for px, py, pr in placed)
                            and math.hypot(x, y) >= BASE_KEEP_OUT + r):
                        break
                else:
                    stuck = name
                    break
                placed.append((x, y, r))
                poses[name] = (x, y, yaw)
            else:
                # the spill's shape and colour come from a stream of their own: adding them left
                # every earlier scene's layouts as they were
                marks, rad, colour, shape = self.dirt.marks(dirt, np.random.default_rng([seed, 1]))
                return Layout(poses=poses, dirt_centre=dirt, dirt_marks=marks, dirt_radius=rad, dirt_colour=colour,
                              dirt_shape=shape)
        raise SceneError(
            f"{self.path}: objects.{stuck}: no pose in its range clears the other objects "
            f"(seed {seed}, {MAX_LAYOUTS} layouts tried); widen or move its x/y range")


# ---------------------------------------------------------------------------- parsing

def _keys(where: str, key: str, value: Any, valid: tuple[str, ...], required: tuple[str, ...] = ()) -> dict:
    if not isinstance(value, dict):
        raise SceneError(f"{where}: {key}: expected a mapping with keys {', '.join(valid)}, got {value!r}")
    for k in value:
        if k not in valid:
            raise SceneError(f"{where}: {key}.{k}: unknown key (valid: {', '.join(valid)})")
    for k in required:
        if k not in value:
            raise SceneError(f"{where}: {key}.{k}: missing (required: {', '.join(required)})")
    return value


def _number(where: str, key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise SceneError(f"{where}: {key}: expected a number, got {value!r}")
    return float(value)


def _range(where: str, key: str, value: Any) -> Range:
    if isinstance(value, (list, tuple)):
        if len(value) != 2:
            raise SceneError(f"{where}: {key}: a range is [lo, hi], got {value!r}")
        lo, hi = (_number(where, key, v) for v in value)
        if hi < lo:
            raise SceneError(f"{where}: {key}: range [lo, hi] has hi < lo: {value!r}")
        return Range(lo, hi)
    v = _number(where, key, value)
    return Range(v, v)


def _vector(where: str, key: str, value: Any, n: int) -> tuple[float, ...]:
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise SceneError(f"{where}: {key}: expected a list of {n} numbers, got {value!r}")
    return tuple(_number(where, key, v) for v in value)


def _merge(base: dict, over: dict) -> dict:
    """Deep-merge a mission's overrides into the scene mapping; None removes a key."""
    out = copy.deepcopy(base)
    for k, v in over.items():
        if v is None:
            out.pop(k, None)
        elif isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = _merge(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def scene_path(name_or_path: str) -> Path:
    """A scene name from ``worlds/scenes/`` or a path to a YAML file."""
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml"):
        if not p.is_file():
            raise SceneError(f"{p}: scene file not found")
        return p
    candidate = SCENES_DIR / f"{name_or_path}.yaml"
    if not candidate.is_file():
        valid = ", ".join(sorted(q.stem for q in SCENES_DIR.glob("*.yaml")))
        raise SceneError(f"{SCENES_DIR}: scene: unknown scene '{name_or_path}' (valid: {valid})")
    return candidate


def load_scene(name_or_path: str = "tabletop", overrides: dict | None = None) -> SceneSpec:
    """Read and validate a scene; ``overrides`` (a mission's ``world`` section) is merged in first.

    ``overrides`` follows the file's own layout, e.g. ``{"objects": {"bottle": {"x": 0.5},
    "marker": None}}`` moves the bottle and removes the marker; ``{"only": ["can", "tray"]}``
    keeps just those objects.
    """
    path = scene_path(name_or_path)
    where = str(path)
    try:
        raw = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = f" line {mark.line + 1}" if mark is not None else ""
        raise SceneError(f"{where}:{line}: malformed YAML ({getattr(exc, 'problem', exc)})") from None
    raw = _keys(where, "scene", raw, _TOP_KEYS, required=_REQUIRED_TOP)
    if overrides:
        overrides = dict(overrides)
        only = overrides.pop("only", None)
        if overrides:
            _keys(f"{where} (overrides)", "world", overrides, ("objects", "dirt", "hand_over", "table"))
        if isinstance(overrides.get("objects"), dict):
            for name in overrides["objects"]:
                if name not in OBJECT_NAMES:
                    raise SceneError(f"{where} (overrides): objects.{name}: unknown object "
                                     f"(valid: {', '.join(OBJECT_NAMES)})")
                if name not in raw["objects"] and overrides["objects"][name] is not None:
                    raw["objects"][name] = {}
        raw = _merge(raw, overrides)
        if only is not None:
            if not isinstance(only, (list, tuple)) or any(n not in OBJECT_NAMES for n in only):
                raise SceneError(f"{where} (overrides): only: expected a list of object names "
                                 f"(valid: {', '.join(OBJECT_NAMES)}), got {only!r}")
            raw["objects"] = {n: v for n, v in raw["objects"].items() if n in only}

    t = _keys(where, "table", raw["table"], _TABLE_KEYS, required=_TABLE_KEYS)
    table = TableSpec(size=_vector(where, "table.size", t["size"], 3),
                      centre=_vector(where, "table.centre", t["centre"], 2),
                      friction=_number(where, "table.friction", t["friction"]))
    if min(table.size) <= 0:
        raise SceneError(f"{where}: table.size: every extent must be positive, got {list(table.size)}")
    if not (table.x_range[0] < 0 < table.x_range[1] and table.y_range[0] < 0 < table.y_range[1]):
        raise SceneError(f"{where}: table: the robot base (the origin) must stand on the table top")

    h = _keys(where, "hand_over", raw["hand_over"], _HAND_KEYS, required=_HAND_KEYS)
    hand = HandOverSpec(centre=_vector(where, "hand_over.centre", h["centre"], 3),
                        radius=_number(where, "hand_over.radius", h["radius"]))
    if hand.radius <= 0:
        raise SceneError(f"{where}: hand_over.radius: must be positive, got {hand.radius}")

    d = _keys(where, "dirt", raw["dirt"], _DIRT_KEYS, required=_DIRT_KEYS[:4])
    grid = d["grid"]
    if not (isinstance(grid, (list, tuple)) and len(grid) == 2 and all(isinstance(g, int) and g > 0 for g in grid)):
        raise SceneError(f"{where}: dirt.grid: expected two positive integers [nx, ny], got {grid!r}")
    shapes = _choices(where, "dirt.shapes", d.get("shapes", ["patch"]), DIRT_SHAPES)
    colours = _choices(where, "dirt.colours", d.get("colours", ["coffee"]), tuple(DIRT_COLOURS))
    dirt = DirtSpec(x=_range(where, "dirt.x", d["x"]), y=_range(where, "dirt.y", d["y"]),
                    size=_vector(where, "dirt.size", d["size"], 2), grid=(grid[0], grid[1]),
                    yaw=_range(where, "dirt.yaw", d.get("yaw", 0.0)), shapes=shapes, colours=colours)
    _on_table(where, "dirt", table, dirt.x, dirt.y, dirt.footprint)

    objs = raw["objects"]
    if not isinstance(objs, dict):
        raise SceneError(f"{where}: objects: expected a mapping of object names "
                         f"(valid: {', '.join(OBJECT_NAMES)}), got {objs!r}")
    objects: dict[str, ObjectSpec] = {}
    for name, o in objs.items():
        if name not in OBJECT_NAMES:
            raise SceneError(f"{where}: objects.{name}: unknown object (valid: {', '.join(OBJECT_NAMES)})")
        o = _keys(where, f"objects.{name}", o if o is not None else {}, _OBJECT_KEYS, required=("x", "y"))
        spec = ObjectSpec(name=name, x=_range(where, f"objects.{name}.x", o["x"]),
                          y=_range(where, f"objects.{name}.y", o["y"]),
                          yaw=_range(where, f"objects.{name}.yaw", o.get("yaw", 0.0)))
        _on_table(where, f"objects.{name}", table, spec.x, spec.y, FOOTPRINT[name])
        objects[name] = spec
    gap = _number(where, "gap", raw.get("gap", GAP))
    if not 0 <= gap <= 0.1:
        raise SceneError(f"{where}: gap: expected metres between footprints in 0 .. 0.1, got {gap}")
    return SceneSpec(name=str(raw.get("name", path.stem)), path=where, table=table, hand_over=hand,
                     dirt=dirt, objects=objects, gap=gap)


def _choices(where: str, key: str, value: Any, valid: tuple[str, ...]) -> tuple[str, ...]:
    if isinstance(value, str):
        value = [value]
    if not isinstance(value, (list, tuple)) or not value or any(v not in valid for v in value):
        raise SceneError(f"{where}: {key}: expected a list of names from {', '.join(valid)}, got {value!r}")
    return tuple(value)


def _on_table(where: str, key: str, table: TableSpec, x: Range, y: Range, radius: float) -> None:
    """Every pose in the ranges keeps the footprint on the table and off the robot base."""
    (x0, x1), (y0, y1) = table.x_range, table.y_range
    ok_x = (x0 + radius, x1 - radius)
    ok_y = (y0 + radius, y1 - radius)
    if x.lo < ok_x[0] or x.hi > ok_x[1]:
        raise SceneError(f"{where}: {key}.x: [{x.lo:g}, {x.hi:g}] puts it off the table "
                         f"(valid x: {ok_x[0]:.3f} .. {ok_x[1]:.3f})")
    if y.lo < ok_y[0] or y.hi > ok_y[1]:
        raise SceneError(f"{where}: {key}.y: [{y.lo:g}, {y.hi:g}] puts it off the table "
                         f"(valid y: {ok_y[0]:.3f} .. {ok_y[1]:.3f})")
    # nearest point of the xy rectangle to the base
    nx = min(max(0.0, x.lo), x.hi)
    ny = min(max(0.0, y.lo), y.hi)
    if math.hypot(nx, ny) < BASE_KEEP_OUT + radius:
        raise SceneError(f"{where}: {key}: its range reaches within {BASE_KEEP_OUT + radius:.3f} m of the "
                         f"robot base (valid: farther than that from the origin)")
