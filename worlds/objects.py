"""The twelve canonical objects: geometry, mass, friction, colour, and how to build them.

Every object is one rigid PyBullet body made of convex primitives (boxes, cylinders,
spheres). Hollow things (glass, mug, bowl, box, bottle, tray rim) are rings of wall
staves on a bottom, so other bodies can go *in* them. The object frame used here and
by :meth:`World.pose` has its origin at the bottom centre, +z up when the object
stands (or lies, for the spoon and marker) the way it rests on the table.

Sizes and masses are those of everyday items; everything that a parallel gripper
takes is at most 72 mm across where it is taken (the gripper opens 85 mm).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

# (kind, dims, position, yaw[, pitch]): kind "box" dims = half extents; "cyl" dims = (radius, length);
# "sphere" dims = (radius,); the part is turned by yaw about z, then pitch about its own y
Part = tuple


@dataclass(frozen=True)
class Inner:
    """The inside of a container in the object frame: a cylinder or a box between z0 and z1."""

    shape: str                       # "cylinder" or "box"
    half: tuple[float, float]        # (radius, radius) or (half x, half y)
    z0: float
    z1: float

    def contains(self, p_local: np.ndarray) -> np.ndarray:
        """Boolean per row of (N, 3) points in the object frame."""
        p = np.atleast_2d(p_local)
        inz = (p[:, 2] >= self.z0) & (p[:, 2] <= self.z1)
        if self.shape == "cylinder":
            return inz & (p[:, 0] ** 2 + p[:, 1] ** 2 <= self.half[0] ** 2)
        return inz & (np.abs(p[:, 0]) <= self.half[0]) & (np.abs(p[:, 1]) <= self.half[1])


@dataclass(frozen=True)
class Grasp:
    """How the parallel gripper takes an object (read by :mod:`.grasping`).

    ``style``: ``"top"`` (tool straight down) or ``"side"`` (tool horizontal, or ``pitch``
    degrees below it, at ``height`` on the body, the pads on two of its ``faces`` flat wall
    faces). ``height``: of the pads' centre above the object's bottom (``None``: 0.6 of its height). ``closing``: the direction
    the pads close along: ``"tangent"`` (across the robot's line of sight to the object:
    needs no yaw, for round things) or ``"object_x"`` / ``"object_y"`` (an axis of the object's
    own frame: needs its yaw). ``point``: for long things, the grasp point in the object
    frame instead of its centre line. ``absolute``: ``height`` is above the table, not the
    object (a low sponge is taken just above the table whatever its estimate). ``force``: the
    grip, and ``firm`` whether the pads really press with it (``Gripper.close``): a pouring
    bottle turns in the soft default grip.
    """

    style: str = "top"
    height: float | None = None
    closing: str = "tangent"
    faces: int = 0
    point: tuple[float, float, float] | None = None
    absolute: bool = False
    force: float = 60.0       # N per finger (the 2F-85 gives 20-235)
    firm: bool = False        # press with ``force`` itself, not the finger drive's soft default
    pitch: float = 0.0        # deg a side grasp's tool points below the horizontal

    @property
    def needs_yaw(self) -> bool:
        # a side grasp snaps to a face when the yaw is known and still holds a 12-faced bottle
        # on its edges when it is not (the oracle with a random yaw: 3/3 pick-and-place)
        return self.closing != "tangent"


@dataclass(frozen=True)
class ObjectModel:
    name: str
    parts: tuple[Part, ...]
    mass: float                      # kg
    friction: float                  # lateral friction coefficient (PyBullet multiplies the pair's)
    colour: tuple[float, float, float, float]
    height: float                    # top of the object above its bottom, m
    com: tuple[float, float, float]  # centre of mass in the object frame
    inner: Inner | None = None       # containers: the volume that counts as "in"
    tip: tuple[float, float, float] | None = None     # tools: the end that stirs
    support: tuple[float, float] | None = None        # destinations: half extents of the surface things rest on
    extra: dict = field(default_factory=dict)
    grasp: Grasp = field(default_factory=Grasp)
    rolling: float = 0.0001          # rolling friction (a round object's resistance to rolling)
    # a compliant body's contact (stiffness N/m, damping N s/m); None: rigid. A rigid box squeezed
    # between rigid pads touches them at edges, and unequal edges tip it over in the grip
    compliance: tuple[float, float] | None = None
    # (radius, z0, z1): a round sleeve, drawn and solid, that the water does not touch, where the pads grip a hollow
    # wall. Pads closed on a many-sided wall of thin boxes sit on its corners: under the shifting
    # water it rolls towards its faces and the pads push through the 4 mm boxes
    grip_band: tuple[float, float, float] | None = None

    @property
    def has_up(self) -> bool:
        """False for a body that looks the same turned any way (one sphere): it cannot stand upright."""
        return not (len(self.parts) == 1 and self.parts[0][0] == "sphere")


def _ring(r_in: float, t: float, h: float, z0: float, n: int) -> list[Part]:
    """A hollow cylinder wall: n boxes tangent to the circle, overlapping at the outer corners."""
    w = 2 * (r_in + t) * math.tan(math.pi / n)
    rc = r_in + t / 2
    return [("box", (t / 2, w / 2, h / 2), (rc * math.cos(a), rc * math.sin(a), z0 + h / 2), a)
            for a in (2 * math.pi * k / n for k in range(n))]


def _disc(r_out: float, t: float) -> list[Part]:
    """A flat bottom under a ring wall from two squares (0 and 45 degrees) whose corners reach
    the wall's outside; box contacts are far cheaper than cylinder ones, only the bottom
    touches the table, and the small gaps left under the wall are narrower than a water
    particle."""
    a = r_out / math.sqrt(2)
    return [("box", (a, a, t / 2), (0, 0, t / 2), yaw) for yaw in (0.0, math.pi / 4)]


def _cone(r_in: float, r_out: float, rise: float, t: float, z0: float, n: int) -> list[Part]:
    """A sloped ring (a bottle's shoulder) from r_out at z0 up to r_in at z0 + rise: n radial
    boxes pitched down towards the outside, so water slides from the wall to the neck."""
    w = 2 * r_out * math.tan(math.pi / n) * 1.05
    pitch = math.atan2(rise, r_out - r_in)
    length = math.hypot(rise, r_out - r_in) + t
    rc = (r_in + r_out) / 2
    zc = z0 + rise / 2 + t / 2 * math.cos(pitch)
    return [("box", (length / 2, w / 2, t / 2), (rc * math.cos(a), rc * math.sin(a), zc), a, pitch)
            for a in (2 * math.pi * k / n for k in range(n))]


def _box_walls(hx: float, hy: float, h: float, t: float, z0: float) -> list[Part]:
    return [("box", (t / 2, hy, h / 2), (hx - t / 2, 0, z0 + h / 2), 0.0),
            ("box", (t / 2, hy, h / 2), (-hx + t / 2, 0, z0 + h / 2), 0.0),
            ("box", (hx - t, t / 2, h / 2), (0, hy - t / 2, z0 + h / 2), 0.0),
            ("box", (hx - t, t / 2, h / 2), (0, -hy + t / 2, z0 + h / 2), 0.0)]


# ------------------------------------------------------------------------ the catalogue
PARTICLE_RADIUS = 0.005       # m; ~30 of these stand in for the water in the bottle
PARTICLE_MASS = 0.0005        # kg, water density
PARTICLE_FRICTION = 0.2       # slides once the bottle is steep, without shooting out
# water is not rigid: a particle wedged against the bottle's wall boxes as it rushes into the neck
# pushes back softly, where a rigid contact's correction kicks the bottle out of the grip
PARTICLE_STIFFNESS = 2000.0   # N/m (a particle's weight presses it in 2.5 um)
PARTICLE_DAMPING = 2.0        # N s/m, about critical for its mass

_BOTTLE = dict(r_in=0.028, t=0.004, body_h=0.15, bottom=0.004, neck_r_in=0.019, neck_t=0.003, neck_h=0.03,
               shoulder_rise=0.022)


def _bottle() -> ObjectModel:
    b = _BOTTLE
    r_out = b["r_in"] + b["t"]
    z_sh = b["bottom"] + b["body_h"]
    parts = _disc(r_out, b["bottom"]) + _ring(b["r_in"], b["t"], b["body_h"], b["bottom"], 12)
    parts += _cone(b["neck_r_in"] + b["neck_t"] / 2, r_out, b["shoulder_rise"], 0.004, z_sh, 12)
    parts += _ring(b["neck_r_in"], b["neck_t"], b["neck_h"], z_sh + b["shoulder_rise"], 12)
    top = z_sh + b["shoulder_rise"] + b["neck_h"]
    return ObjectModel("bottle", tuple(parts), mass=0.06, friction=1.0, colour=(0.15, 0.45, 0.95, 1),
                       height=top, com=(0, 0, 0.07),
                       inner=Inner("cylinder", (b["r_in"], b["r_in"]), b["bottom"], top),
                       extra={"mouth": (0.0, 0.0, top), "neck_radius": b["neck_r_in"], "radius": r_out},
                       grasp=Grasp("side", height=0.10, faces=12, force=80.0, firm=True, pitch=25.0),
                       # round just outside the wall's corners (r_out / cos 15 deg), above the water at rest
                       grip_band=(0.0335, 0.05, z_sh))


def _glass() -> ObjectModel:
    parts = _disc(0.035, 0.006) + _ring(0.031, 0.004, 0.094, 0.006, 14)
    return ObjectModel("glass", tuple(parts), mass=0.22, friction=0.4, colour=(0.65, 0.92, 0.95, 1),
                       height=0.10, com=(0, 0, 0.035), inner=Inner("cylinder", (0.031, 0.031), 0.006, 0.10),
                       extra={"radius": 0.035}, grasp=Grasp(height=0.07))


def _mug() -> ObjectModel:
    parts = _disc(0.036, 0.007) + _ring(0.032, 0.004, 0.088, 0.007, 14)
    # the handle sticks out along +x: two arms and a grip bar
    parts += [("box", (0.012, 0.006, 0.005), (0.046, 0, 0.025), 0.0),
              ("box", (0.012, 0.006, 0.005), (0.046, 0, 0.075), 0.0),
              ("box", (0.005, 0.006, 0.030), (0.058, 0, 0.050), 0.0)]
    return ObjectModel("mug", tuple(parts), mass=0.30, friction=0.5, colour=(0.55, 0.25, 0.75, 1),
                       height=0.095, com=(0.005, 0, 0.04), inner=Inner("cylinder", (0.032, 0.032), 0.007, 0.095),
                       extra={"radius": 0.036}, grasp=Grasp(height=0.06, closing="object_x"))   # pads off the handle


def _bowl() -> ObjectModel:
    parts = [("cyl", (0.074, 0.008), (0, 0, 0.004), 0.0)] + _ring(0.068, 0.006, 0.052, 0.008, 20)
    return ObjectModel("bowl", tuple(parts), mass=0.30, friction=0.5, colour=(1.0, 0.55, 0.10, 1),
                       height=0.06, com=(0, 0, 0.02), inner=Inner("cylinder", (0.068, 0.068), 0.008, 0.06),
                       support=(0.06, 0.06), extra={"radius": 0.074})


def _box() -> ObjectModel:
    hx, hy, h, t = 0.08, 0.06, 0.08, 0.006
    parts = [("box", (hx, hy, t / 2), (0, 0, t / 2), 0.0)] + _box_walls(hx, hy, h - t, t, t)
    return ObjectModel("box", tuple(parts), mass=0.15, friction=0.5, colour=(0.0, 0.55, 0.55, 1),
                       height=h, com=(0, 0, 0.03), inner=Inner("box", (hx - t, hy - t), t, h),
                       support=(hx - t, hy - t))


def _tray() -> ObjectModel:
    hx, hy, t, rim = 0.13, 0.10, 0.008, 0.02
    parts = [("box", (hx, hy, t / 2), (0, 0, t / 2), 0.0)] + _box_walls(hx, hy, rim, 0.006, t)
    return ObjectModel("tray", tuple(parts), mass=0.30, friction=0.5, colour=(0.2, 0.2, 0.22, 1),
                       height=t + rim, com=(0, 0, 0.008), inner=Inner("box", (hx - 0.006, hy - 0.006), t, t + rim),
                       support=(hx - 0.006, hy - 0.006))


def _plate() -> ObjectModel:
    return ObjectModel("plate", (("cyl", (0.10, 0.015), (0, 0, 0.0075), 0.0),), mass=0.35, friction=0.4,
                       colour=(0.96, 0.96, 0.96, 1), height=0.015, com=(0, 0, 0.0075),
                       inner=Inner("cylinder", (0.10, 0.10), 0.0, 0.06), support=(0.085, 0.085))


def _spoon() -> ObjectModel:
    # lies on the table along +x: a handle tall enough for the pads, a flat head at +x
    parts = (("box", (0.070, 0.006, 0.007), (-0.035, 0, 0.007), 0.0),
             ("cyl", (0.021, 0.008), (0.058, 0, 0.004), 0.0))
    return ObjectModel("spoon", parts, mass=0.045, friction=0.5, colour=(0.72, 0.74, 0.78, 1),
                       height=0.014, com=(0, 0, 0.006), tip=(0.058, 0, 0.004),
                       extra={"grasp": (-0.025, 0.0, 0.007)},
                       # across the handle, near the centre of mass, pressed: hung from a soft grip
                       # 3.5 cm from it, the spoon turned about the pads and stirred beside the bowl
                       grasp=Grasp(closing="object_y", point=(-0.025, 0.0, 0.007), force=40.0, firm=True))


def _marker() -> ObjectModel:
    return ObjectModel("marker", (("box", (0.0675, 0.009, 0.009), (0, 0, 0.009), 0.0),), mass=0.015,
                       friction=0.5, colour=(0.95, 0.25, 0.6, 1), height=0.018, com=(0, 0, 0.009),
                       tip=(-0.0675, 0, 0.009), extra={"grasp": (0.035, 0.0, 0.009)},
                       grasp=Grasp(closing="object_y", point=(0.035, 0.0, 0.009)))


def _sponge() -> ObjectModel:
    # a damp kitchen sponge (a dry one weighs 20 g)
    return ObjectModel("sponge", (("box", (0.045, 0.03, 0.0175), (0, 0, 0.0175), 0.0),), mass=0.05,
                       friction=1.0, colour=(1.0, 0.88, 0.2, 1), height=0.035, com=(0, 0, 0.0175),
                       extra={"half": (0.045, 0.03)},
                       grasp=Grasp(height=0.02475, closing="object_y", absolute=True, force=20.0, firm=True),   # across the 60 mm width
                       # foam: the default grip presses each side in about 2 mm, its weight 0.1 mm
                       compliance=(4000.0, 30.0))


def _can() -> ObjectModel:
    return ObjectModel("can", (("cyl", (0.033, 0.122), (0, 0, 0.061), 0.0),), mass=0.37, friction=0.4,
                       colour=(0.85, 0.08, 0.1, 1), height=0.122, com=(0, 0, 0.061), extra={"radius": 0.033},
                       grasp=Grasp(height=0.085))


def _apple() -> ObjectModel:
    # one sphere whose rolling friction stands for the flattened bottom, so it rests instead of
    # rolling away (a flat patch as a second, fixed-joint link made it sink through the thin plate)
    parts = (("sphere", (0.036,), (0, 0, 0.036), 0.0),)
    return ObjectModel("apple", parts, mass=0.18, friction=0.6, colour=(0.55, 0.85, 0.15, 1),
                       height=0.072, com=(0, 0, 0.036), extra={"radius": 0.036}, grasp=Grasp(height=0.036),
                       rolling=0.02)


CATALOGUE: dict[str, ObjectModel] = {m.name: m for m in (
    _bottle(), _glass(), _mug(), _bowl(), _spoon(), _sponge(), _tray(), _plate(), _box(), _can(), _apple(), _marker())}


def _footprint(m: ObjectModel) -> float:
    """Radius of the smallest circle about the object's origin that covers it seen from above."""
    r = 0.0
    for kind, dims, pos, yaw, *_ in m.parts:
        if kind == "box":
            c, s = math.cos(yaw), math.sin(yaw)
            for sx in (-1, 1):
                for sy in (-1, 1):
                    dx, dy = sx * dims[0], sy * dims[1]
                    r = max(r, math.hypot(pos[0] + c * dx - s * dy, pos[1] + s * dx + c * dy))
        else:
            r = max(r, math.hypot(pos[0], pos[1]) + dims[0])
    return max(r, m.grip_band[0]) if m.grip_band else r


FOOTPRINT: dict[str, float] = {name: _footprint(m) for name, m in CATALOGUE.items()}

TABLE_COLOUR = (0.82, 0.72, 0.56, 1)
SKIN_COLOUR = (0.92, 0.72, 0.58, 1)


# ------------------------------------------------------------------------ building
def _yaw_quat(yaw: float) -> tuple[float, float, float, float]:
    return (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


def _shape_arrays(p, parts: tuple[Part, ...], com: tuple[float, float, float], client: int):
    kinds = {"box": p.GEOM_BOX, "cyl": p.GEOM_CYLINDER, "sphere": p.GEOM_SPHERE}
    types, radii, halves, lengths, poss, orns = [], [], [], [], [], []
    for kind, dims, pos, yaw, *pitch in parts:
        types.append(kinds[kind])
        radii.append(dims[0] if kind in ("cyl", "sphere") else 0.0)
        halves.append(list(dims) if kind == "box" else [0.0, 0.0, 0.0])
        lengths.append(dims[1] if kind == "cyl" else 0.0)
        poss.append([pos[0], pos[1], pos[2]])
        orns.append(list(p.getQuaternionFromEuler([0.0, pitch[0] if pitch else 0.0, yaw])))
    col = p.createCollisionShapeArray(types, radii=radii, halfExtents=halves, lengths=lengths,
                                      collisionFramePositions=poss, collisionFrameOrientations=orns,
                                      physicsClientId=client)
    vis = p.createVisualShapeArray(types, radii=radii, halfExtents=halves, lengths=lengths,
                                   visualFramePositions=poss, visualFrameOrientations=orns,
                                   physicsClientId=client)
    return col, vis


MAX_SHAPES_PER_LINK = 16      # PyBullet keeps at most 16 children in one link's compound shape
# collision groups: a grip band (ObjectModel.grip_band) and the water pass through each other
GROUP_BAND, GROUP_WATER = 1 << 3, 1 << 4


def grip_band_link(name: str) -> int | None:
    """The link of ``name``'s body that holds its grip band (the last one), or None."""
    m = CATALOGUE[name]
    return -(-len(m.parts) // MAX_SHAPES_PER_LINK) - 1 if m.grip_band else None


def build_object(client: int, name: str, x: float, y: float, yaw: float) -> int:
    """Create object ``name`` resting with its bottom centre at (x, y, 0); returns the body id.

    One rigid body. PyBullet holds at most 16 primitives per link, so a bigger object
    (bottle, mug, bowl) gets further links welded to the first by fixed joints.
    """
    import pybullet as p

    m = CATALOGUE[name]
    chunks = [m.parts[i:i + MAX_SHAPES_PER_LINK] for i in range(0, len(m.parts), MAX_SHAPES_PER_LINK)]
    shapes = [_shape_arrays(p, chunk, m.com, client) for chunk in chunks]
    n = len(m.parts) + (1 if m.grip_band else 0)
    masses = [m.mass * len(chunk) / n for chunk in chunks]
    if m.grip_band:
        r, z0, z1 = m.grip_band
        band = p.createCollisionShape(p.GEOM_CYLINDER, radius=r, height=z1 - z0,
                                      collisionFramePosition=[0, 0, (z0 + z1) / 2], physicsClientId=client)
        # drawn as it collides: a round sleeve just outside the wall's corners (a label's), so the
        # camera sees what the pads and the neighbours touch
        sleeve = p.createVisualShape(p.GEOM_CYLINDER, radius=r, length=z1 - z0, visualFramePosition=[0, 0, (z0 + z1) / 2],
                                     rgbaColor=list(m.colour), physicsClientId=client)
        shapes.append((band, sleeve))
        masses.append(m.mass / n)
    extra = len(shapes) - 1
    body = p.createMultiBody(masses[0], shapes[0][0], shapes[0][1], basePosition=[x, y, 0.0],
                             baseOrientation=_yaw_quat(yaw), baseInertialFramePosition=list(m.com),
                             linkMasses=masses[1:], linkCollisionShapeIndices=[s[0] for s in shapes[1:]],
                             linkVisualShapeIndices=[s[1] for s in shapes[1:]],
                             linkPositions=[[0, 0, 0]] * extra, linkOrientations=[[0, 0, 0, 1]] * extra,
                             linkInertialFramePositions=[list(m.com)] * extra,
                             linkInertialFrameOrientations=[[0, 0, 0, 1]] * extra,
                             linkParentIndices=[0] * extra, linkJointTypes=[p.JOINT_FIXED] * extra,
                             linkJointAxis=[[0, 0, 1]] * extra, physicsClientId=client)
    for link in range(-1, extra):
        p.changeVisualShape(body, link, rgbaColor=list(m.colour), physicsClientId=client)
        # resting bodies may sleep (a touch wakes them): a still table costs almost nothing to simulate
        soft = {} if m.compliance is None else {"contactStiffness": m.compliance[0],
                                                 "contactDamping": m.compliance[1]}
        p.changeDynamics(body, link, lateralFriction=m.friction, spinningFriction=0.001, rollingFriction=m.rolling,
                         restitution=0.0, activationState=p.ACTIVATION_STATE_ENABLE_SLEEPING,
                         physicsClientId=client, **soft)
    if m.grip_band:
        p.setCollisionFilterGroupMask(body, grip_band_link(name), GROUP_BAND, ~GROUP_WATER, physicsClientId=client)
    return body


def build_particles(client: int, bottle_xy: tuple[float, float], yaw: float, n: int) -> list[int]:
    """``n`` small spheres stacked inside the bottle standing at ``bottle_xy``: its water."""
    import pybullet as p

    r = PARTICLE_RADIUS
    z0 = _BOTTLE["bottom"] + r + 0.0005
    slots = []
    layer = 0
    while len(slots) < n:
        ring = [(0.008, 3, 0.0), (0.0185, 7, 0.3)]
        for radius, count, phase in ring:
            for k in range(count):
                a = phase + 2 * math.pi * k / count + 0.4 * layer
                slots.append((radius * math.cos(a), radius * math.sin(a), z0 + layer * (2 * r + 0.0008)))
        layer += 1
    c, s = math.cos(yaw), math.sin(yaw)
    pos = [[bottle_xy[0] + c * px - s * py, bottle_xy[1] + s * px + c * py, pz] for px, py, pz in slots[:n]]
    shapes = particle_shapes(client)
    return [particle(client, q, shapes) for q in pos]


def particle_shapes(client: int) -> tuple[int, int]:
    """The (collision, visual) sphere every water particle of ``client`` shares."""
    import pybullet as p

    r = PARTICLE_RADIUS
    return (p.createCollisionShape(p.GEOM_SPHERE, radius=r, physicsClientId=client),
            p.createVisualShape(p.GEOM_SPHERE, radius=r, rgbaColor=[0.3, 0.7, 1.0, 1], physicsClientId=client))


def particle(client: int, position, shapes: tuple[int, int], frozen: bool = False) -> int:
    """One water particle at ``position`` (``shapes`` from :func:`particle_shapes`); ``frozen``:
    its look alone (no mass, no collision), standing in for water at rest (``World._water``)."""
    import pybullet as p

    r = PARTICLE_RADIUS
    col, vis = shapes
    if frozen:
        return p.createMultiBody(0.0, -1, vis, basePosition=list(position), physicsClientId=client)
    # a plain rigid body, not a one-link multibody: Bullet solves rigid contacts far faster
    b = p.createMultiBody(PARTICLE_MASS, col, vis, basePosition=list(position), useMaximalCoordinates=True,
                          physicsClientId=client)
    # a falling particle moves more than a wall's thickness per step: sweep it (CCD) so it cannot tunnel
    p.changeDynamics(b, -1, lateralFriction=PARTICLE_FRICTION, rollingFriction=0.002, spinningFriction=0.001,
                     restitution=0.0, activationState=p.ACTIVATION_STATE_ENABLE_SLEEPING,
                     ccdSweptSphereRadius=0.8 * r, contactStiffness=PARTICLE_STIFFNESS,
                     contactDamping=PARTICLE_DAMPING, physicsClientId=client)
    p.setCollisionFilterGroupMask(b, -1, GROUP_WATER, ~GROUP_BAND, physicsClientId=client)
    return b


def build_table(client: int, size: tuple[float, float, float], centre: tuple[float, float], friction: float,
                floor_z: float = -0.74) -> tuple[int, int]:
    """The table (top at z = 0, four legs) and the floor; returns (table, floor) body ids."""
    import pybullet as p

    sx, sy, t = size
    leg = 0.05
    legs_h = -floor_z - t
    parts: list[Part] = [("box", (sx / 2, sy / 2, t / 2), (0, 0, -t / 2), 0.0)]
    for ix in (-1, 1):
        for iy in (-1, 1):
            parts.append(("box", (leg / 2, leg / 2, legs_h / 2),
                          (ix * (sx / 2 - leg), iy * (sy / 2 - leg), -t - legs_h / 2), 0.0))
    col, vis = _shape_arrays(p, tuple(parts), (0, 0, 0), client)
    table = p.createMultiBody(0.0, col, vis, basePosition=[centre[0], centre[1], 0.0], physicsClientId=client)
    p.changeVisualShape(table, -1, rgbaColor=list(TABLE_COLOUR), physicsClientId=client)
    p.changeDynamics(table, -1, lateralFriction=friction, physicsClientId=client)
    plane = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=client)
    # a plane has no visual of its own in PyBullet: a large flat box shows the floor
    pvis = p.createVisualShape(p.GEOM_BOX, halfExtents=[3, 3, 0.001], rgbaColor=[0.5, 0.5, 0.52, 1],
                               physicsClientId=client)
    floor = p.createMultiBody(0.0, plane, pvis, basePosition=[0, 0, floor_z], physicsClientId=client)
    return table, floor


def build_marks(client: int, marks, radius: float, colour) -> list[int]:
    """Flat round marks 1 mm thick on the table (visual only, no collision); their body ids."""
    import pybullet as p

    vis = p.createVisualShape(p.GEOM_CYLINDER, radius=radius, length=0.001, rgbaColor=list(colour),
                              physicsClientId=client)
    return [p.createMultiBody(0.0, -1, vis, basePosition=[x, y, 0.0006], physicsClientId=client) for x, y in marks]


def build_hand(client: int, centre: tuple[float, float, float]) -> int:
    """The person's hand (palm and forearm reaching in from +y), visual only: it never pushes anything."""
    import pybullet as p

    parts: list[Part] = [("box", (0.045, 0.05, 0.012), (0, 0.05, 0), 0.0),
                         ("cyl", (0.03, 0.25), (0, 0.22, -0.02), 0.0)]
    types = [p.GEOM_BOX, p.GEOM_CYLINDER]
    # the forearm runs along +y: turn the cylinder's axis from z to y
    orn_arm = p.getQuaternionFromEuler([math.pi / 2, 0, 0])
    vis = p.createVisualShapeArray(types, radii=[0, 0.03], halfExtents=[list(parts[0][1]), [0, 0, 0]],
                                   lengths=[0, 0.25], visualFramePositions=[list(parts[0][2]), list(parts[1][2])],
                                   visualFrameOrientations=[[0, 0, 0, 1], list(orn_arm)], physicsClientId=client)
    hand = p.createMultiBody(0.0, -1, vis, basePosition=list(centre), physicsClientId=client)
    p.changeVisualShape(hand, -1, rgbaColor=list(SKIN_COLOUR), physicsClientId=client)
    return hand
