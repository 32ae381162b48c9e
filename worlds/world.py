"""The running world: PyBullet, the Gen3, a scene's objects, the person, and the success checks.

Composition (``scene.py``), building (``objects.py``) and the running world with its
task checks (here) are kept apart, as in robosuite. Whoever owns the world steps it;
:meth:`World.step` also does the bookkeeping that happens *in the world* rather than
in the robot: the dirt the sponge wipes off, the turns a stirring tool makes in a
container, and the person taking what is held out to them.

Usage::

    with World("tabletop", seed=3) as w:
        w.robot.command_positions(q)
        w.step(240)
        w.check("on(bottle, tray)")
"""
from __future__ import annotations

import math
import re

import numpy as np

from .errors import WorldError
from .objects import (CATALOGUE, PARTICLE_MASS, build_hand, build_marks, build_object, build_particles, build_table, particle,
                      particle_shapes)
from .scene import DIRT_COLOURS, OBJECT_NAMES, SceneSpec, load_scene

# 15 sweeps left a firmly held spoon or bottle turning about the line between the pads under
# torques far below their friction limit (the solver had not converged); 30 held them with the
# arm commanded every physics step, but at 60 Hz control three pours in twenty still turned
# the bottle in the grip; 50 hold them (the bench's pick_pour 1, 5 and 11)
SOLVER_ITERATIONS = 50
# physics steps per control period: the tree is ticked and the arm commanded at 60 Hz (a
# velocity command is held over the period, as a real arm's high-level interface holds it),
# while contact and friction are integrated at 240 Hz; ticking at 240 Hz cost more wall time
# than the physics itself
CONTROL_STEPS = 4
UPRIGHT_TOL = math.radians(15.0)     # tilt of an object's +z from vertical that still counts as upright
WIPE_FORCE = 1.0                     # N the sponge must press on the table for the marks under it to come off
COLLATERAL_MOVE = 0.03               # m an object the plan does not name may move before it counts as disturbed
GIVEN_SLIP = 0.03                    # m a taken object may have shifted in the person's hand and still be held
# m: nearer a container's axis the tip's angle about it is not counted; a tip sliding straight
# across the axis (a released spoon falling over) sweeps half a turn of either sign
STIR_AXIS_R = 0.01
BOOKKEEPING_EVERY = 4                # the dirt, stirring and person bookkeeping runs at 60 Hz
# the arm's own links (shoulder to bracelet, not the gripper, whose work is touching things)
# pressing on anything with more than this is a collision: a real Gen3 would stop on it
ARM_LINKS = ("shoulder_link", "half_arm_1_link", "half_arm_2_link", "forearm_link", "spherical_wrist_1_link",
             "spherical_wrist_2_link", "bracelet_link")
COLLISION_N = 20.0
TAKE_AFTER = 2                       # bookkeeping ticks (33 ms) an object must stay free in the zone before it is taken
HAND_GRIP_FORCE = 60.0               # N the person's hold can exert
PRESENT_S = 0.5                      # s an object must be held out still in the hand zone before the person takes it
PRESENT_SPEED = 0.005                # m/s: slower than this counts as still
WATER_STILL_S = 0.5                  # s the water and what holds it must be still before it is frozen
WATER_STILL_SPEED = 0.003            # m/s: a particle slower than this counts as still
WATER_THAW_MOVE, WATER_THAW_TURN = 0.0003, 0.005   # m, rad: what holds frozen water moved this far: it thaws
# water at rest in the bottle freezes in it when the bottle stands within WATER_FREEZE_TILT of
# upright, and thaws past WATER_THAW_TILT, well before any water could reach the neck
WATER_FREEZE_TILT, WATER_THAW_TILT = math.radians(10.0), math.radians(20.0)
CHECKS = ("on", "upright", "held", "lifted", "poured", "wiped", "stirred", "given")
_ARITY = {"on": 2, "upright": 1, "held": 1, "lifted": 1, "poured": 2, "wiped": 1, "stirred": 1, "given": 1}
_EXPR = re.compile(r"^\s*([a-z_]+)\s*\(\s*([^()]*?)\s*\)\s*(?:(>=|<=|>|<|==)\s*([-+0-9.eE]+)\s*)?$")
_COMPARE = {">=": float.__ge__, "<=": float.__le__, ">": float.__gt__, "<": float.__lt__, "==": float.__eq__}


def _rot(quat) -> np.ndarray:
    x, y, z, w = quat
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


class World:
    """A headless (or GUI) PyBullet world built from a scene file and a seed."""

    dt = 1.0 / 240.0                    # physics step
    control_steps = CONTROL_STEPS
    control_dt = CONTROL_STEPS * dt     # control period: one tick of the tree, one command

    def __init__(self, scene: str | SceneSpec = "tabletop", seed: int = 0, gui: bool = False,
                 overrides: dict | None = None, camera: tuple[int, int] | None = (320, 240),
                 settle_s: float = 0.25, solver_iterations: int = SOLVER_ITERATIONS, depth_noise: bool = True,
                 freeze_water: bool = True):
        import pybullet as p

        from .camera import DepthNoise, Intrinsics, WristCamera
        from .robot import Gen3

        self.spec = scene if isinstance(scene, SceneSpec) else load_scene(scene, overrides)
        if camera is not None:
            Intrinsics.gen3(*camera)          # bad resolution: fail before connecting
        self.seed = int(seed)
        self.layout = self.spec.sample(self.seed)
        self._p = p
        self.client = p.connect(p.GUI if gui else p.DIRECT)
        c = self.client
        p.resetSimulation(physicsClientId=c)
        # contactERP 0.5: contacts push out penetration quickly, so a light object squeezed between
        # the pads (marker, spoon, sponge) keeps its width instead of sinking into them
        p.setPhysicsEngineParameter(fixedTimeStep=self.dt, numSolverIterations=int(solver_iterations), numSubSteps=0,
                                    contactERP=0.5, deterministicOverlappingPairs=1, physicsClientId=c)
        p.setGravity(0, 0, -9.81, physicsClientId=c)
        if gui:
            p.configureDebugVisualizer(p.COV_ENABLE_GUI, 0, physicsClientId=c)
            p.resetDebugVisualizerCamera(1.3, 50, -35, [0.45, 0.0, 0.05], physicsClientId=c)
        t = self.spec.table
        self.table, self.floor = build_table(c, t.size, t.centre, t.friction)
        self.robot = Gen3(c)
        self._arm_links = {self.robot.link_by_name[n]: n for n in ARM_LINKS}
        self._arm_hits: dict[tuple[int, int], float] = {}    # (link, body) -> most newtons seen
        self.objects: dict[str, int] = {}
        for name, (x, y, yaw) in self.layout.poses.items():
            self.objects[name] = build_object(c, name, x, y, yaw)
        self._names = {b: n for n, b in self.objects.items()}
        self.particles: list[int] = []
        if "bottle" in self.objects:
            x, y, yaw = self.layout.poses["bottle"]
            self.particles = build_particles(c, (x, y), yaw, CATALOGUE["bottle"].extra.get("particles", 30))
        lay = self.layout
        self.dirt = build_marks(c, lay.dirt_marks, lay.dirt_radius, DIRT_COLOURS[lay.dirt_colour])
        self._dirt_xy = np.array([p.getBasePositionAndOrientation(b, physicsClientId=c)[0][:2]
                                  for b in self.dirt]).reshape(-1, 2)
        self._dirt_left = np.ones(len(self.dirt), dtype=bool)
        h = self.spec.hand_over
        self.hand_over_zone: tuple[np.ndarray, float] = (np.array(h.centre, dtype=float), float(h.radius))
        self.hand = build_hand(c, h.centre)
        self._given: dict[str, tuple[int, np.ndarray]] = {}   # name -> (grip constraint, object in the hand's frame)
        self._free_in_zone: dict[str, int] = {}
        self._still_in_zone: dict[str, float] = {}    # s an object has been held out still in the zone
        self._last_pos: dict[str, tuple] = {}
        self._containers = [n for n in self.objects if CATALOGUE[n].inner is not None and n != "bottle"]
        self._tools = [n for n in self.objects if CATALOGUE[n].tip is not None]
        self._turns = {n: 0.0 for n in self._containers}
        self._last_angle: dict[tuple[str, str], float] = {}
        self._last_raw: dict[str, tuple] = {}
        # still water is frozen until what holds it moves or is touched (``_water``)
        self._particle_shapes = particle_shapes(c)
        self._water_frozen = False
        self._water_still = 0.0
        self._water_holders: dict[int, tuple] = {}     # body -> its pose when the water froze
        self._water_vessel = None                       # (bottle, particles in its frame, its last pose)
        self._water_mass: dict[int, float] = {}         # body -> kg of frozen water added to it
        self.freeze_water = bool(freeze_water)
        # the wrist depth is a sensor's: noise growing with distance, holes at edges (camera.DepthNoise)
        noise = DepthNoise(seed=self.seed) if depth_noise else None
        self.camera = WristCamera(c, self.robot, Intrinsics.gen3(*camera), noise=noise) if camera is not None else None
        self.t = 0.0
        self._steps = 0
        # let the water settle in the bottle before time starts (the robot holds HOME)
        for _ in range(int(round(settle_s / self.dt))):
            p.stepSimulation(physicsClientId=c)
        # where everything stood when time started: what ``lifted`` and ``disturbed`` compare with
        self._start = {n: self.transform(n) for n in self.objects}

    # -------------------------------------------------------------------- running
    def __enter__(self) -> "World":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        if self.client is not None and self._p.isConnected(self.client):
            self._p.disconnect(self.client)
        self.client = None

    def step(self, n: int = 1) -> None:
        """Advance ``n`` physics steps of ``dt``, with the dirt, stirring and person bookkeeping."""
        p, c = self._p, self.client
        for _ in range(int(n)):
            p.stepSimulation(physicsClientId=c)
            self.t += self.dt
            self._steps += 1
            if self._steps % BOOKKEEPING_EVERY == 0:
                self.robot.gripper.squeeze()
                self._bookkeeping()

    # -------------------------------------------------------------------- ground truth
    def _obj(self, name: str) -> int:
        if name not in self.objects:
            valid = ", ".join(self.objects) or "none"
            hint = "" if name in OBJECT_NAMES else f" (canonical names: {', '.join(OBJECT_NAMES)})"
            raise WorldError(f"scene {self.spec.path}: object '{name}' is not in this world "
                             f"(present: {valid}){hint}")
        return self.objects[name]

    def pose(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """True (position, quaternion xyzw) of the object's frame: its bottom centre, +z up."""
        pos, quat = self._p.getBasePositionAndOrientation(self._obj(name), physicsClientId=self.client)
        com = np.array(CATALOGUE[name].com)
        return np.asarray(pos) - _rot(quat) @ com, np.asarray(quat)

    def transform(self, name: str) -> np.ndarray:
        """(4, 4) true pose of the object frame in the base frame."""
        pos, quat = self.pose(name)
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = _rot(quat), pos
        return T

    def name_of(self, body: int) -> str | None:
        """The object name of a body id (``table``/``person`` for those), else None."""
        if body == self.table:
            return "table"
        if body == self.hand:
            return "person"
        return self._names.get(body)

    def _local(self, name: str, points: np.ndarray) -> np.ndarray:
        T = self.transform(name)
        return (np.atleast_2d(points) - T[:3, 3]) @ T[:3, :3]

    def tip(self, name: str) -> np.ndarray:
        """World position of a tool's working end (spoon head, marker tip)."""
        m = CATALOGUE[name]
        if m.tip is None:
            raise WorldError(f"'{name}' has no tool tip (tools: {', '.join(n for n, o in CATALOGUE.items() if o.tip)})")
        T = self.transform(name)
        return T[:3, :3] @ np.array(m.tip) + T[:3, 3]

    def _touching(self, a: int, b: int) -> bool:
        return len(self._p.getContactPoints(bodyA=a, bodyB=b, physicsClientId=self.client)) > 0

    # -------------------------------------------------------------------- bookkeeping
    def _bookkeeping(self) -> None:
        """One pass over the objects' raw poses; only what moved since the last tick is looked at."""
        get = self._p.getBasePositionAndOrientation
        now = {n: get(b, physicsClientId=self.client) for n, b in self.objects.items()}
        moved = {n for n, pq in now.items() if self._last_raw.get(n) != pq}
        self._last_raw = now
        if "sponge" in moved:
            self._wipe()
        if moved.intersection(self._tools) or self._last_angle:
            self._stir()
        self._person(now)
        robot_contacts = self._p.getContactPoints(bodyA=self.robot.body, physicsClientId=self.client)
        self._arm_contacts(robot_contacts)
        if self.particles and self.freeze_water:
            self._water(robot_contacts)

    def _arm_contacts(self, contacts) -> None:
        force: dict[tuple[int, int], float] = {}
        for cp in contacts:
            if cp[3] in self._arm_links and cp[2] != self.robot.body:
                force[(cp[3], cp[2])] = force.get((cp[3], cp[2]), 0.0) + cp[9]
        for k, f in force.items():
            if f > self._arm_hits.get(k, 0.0):
                self._arm_hits[k] = f

    def arm_collisions(self, min_force: float = COLLISION_N) -> list[str]:
        """Where the arm's own links pressed on something since the start, with more than
        ``min_force`` N (the most seen, summed over a pair's contact points), strongest first:
        ``"half_arm_2_link on the table (175 N)"``. A trial that succeeds by leaning the arm on
        the table has not succeeded: the runner and ``bench tasks`` count these as failures."""
        hits = sorted(((f, link, body) for (link, body), f in self._arm_hits.items() if f > min_force), reverse=True)
        return [f"{self._arm_links[link]} on the {self.name_of(body) or f'body {body}'} ({f:.0f} N)"
                for f, link, body in hits]

    @property
    def water_frozen(self) -> bool:
        """The water has come to rest and is frozen until what holds it moves (see ``_water``)."""
        return self._water_frozen

    def _water(self, robot_contacts) -> None:
        """Freeze still water; thaw it when what it rests in is disturbed (below).

        Frozen, each particle is replaced by its look alone (no mass, no collision) where it came
        to rest; thawed, by a particle again, moving as it was. Bullet merges the islands of bodies
        whose bounding boxes overlap, so without this the arm passing near an untouched bottle kept
        its thirty particles awake, at more cost than the rest of the physics together.

        Water at rest inside the bottle is frozen in the bottle's frame: it rides with the bottle,
        carried or standing, until the bottle tilts past ``WATER_THAW_TILT``, where water starts to
        move in it. Frozen, it keeps its weight: its mass is added to what holds it
        (``_weigh_water``), and ``World(freeze_water=False)`` pours the same. Water
        resting elsewhere (poured into a glass, spilled) thaws as soon as anything it rests on
        moves or is touched."""
        p, c = self._p, self.client
        touched = {cp[2] for cp in robot_contacts}
        if self._water_frozen:
            if self._water_vessel is not None:
                self._carry_water()
                return
            holders = self._water_holders
            # a woken island jiggles its bodies by micrometres: only a real move thaws the water
            if touched & set(holders) or any(self._shifted(b, pq) for b, pq in holders.items()):
                self._thaw()
            return
        pos = self.particle_positions()
        vel = np.array([p.getBaseVelocity(b, physicsClientId=c)[0] for b in self.particles])
        vessel = self.objects.get("bottle")
        in_vessel = vessel is not None and bool(self.inside(pos, "bottle").all())
        if in_vessel:      # still means still in the bottle, which may be carried
            (x, _), (v, w) = p.getBasePositionAndOrientation(vessel, physicsClientId=c), \
                p.getBaseVelocity(vessel, physicsClientId=c)
            vel = vel - (np.asarray(v) + np.cross(w, pos - np.asarray(x)))
        fast = np.einsum("ij,ij->i", vel, vel) > WATER_STILL_SPEED ** 2
        busy = bool(touched & set(self.particles)) or bool(fast.any())
        self._water_still = 0.0 if busy else self._water_still + BOOKKEEPING_EVERY * self.dt
        if self._water_still < WATER_STILL_S:
            return
        if in_vessel and self._tilt(vessel) < WATER_FREEZE_TILT:
            self._freeze_in(vessel, pos)
            return
        holders = {cp[2] for b in self.particles for cp in p.getContactPoints(bodyA=b, physicsClientId=c)}
        holders -= set(self.particles) | {self.table, self.floor}
        if self.robot.body in holders or touched & holders:
            self._water_still = 0.0
            return
        self._swap_particles(frozen=True)
        self._weigh_water(holders)
        self._water_frozen = True
        self._water_holders = {b: p.getBasePositionAndOrientation(b, physicsClientId=c) for b in holders}

    def _tilt(self, body: int) -> float:
        """Angle (rad) between ``body``'s +z and the vertical."""
        quat = self._p.getBasePositionAndOrientation(body, physicsClientId=self.client)[1]
        return math.acos(max(-1.0, min(1.0, _rot(quat)[2, 2])))

    def _freeze_in(self, vessel: int, pos: np.ndarray) -> None:
        p, c = self._p, self.client
        x, quat = p.getBasePositionAndOrientation(vessel, physicsClientId=c)
        self._swap_particles(frozen=True)
        self._weigh_water([vessel])
        self._water_frozen = True
        self._water_vessel = (vessel, (pos - np.asarray(x)) @ _rot(quat), (x, quat))

    def _weigh_water(self, holders) -> None:
        """Frozen water keeps its weight: its mass goes onto what holds it (shared), and comes off
        again when it thaws (``holders`` empty). The freeze is a speed measure, not a change of physics."""
        p, c = self._p, self.client
        for b, m in self._water_mass.items():
            p.changeDynamics(b, -1, mass=p.getDynamicsInfo(b, -1, physicsClientId=c)[0] - m, physicsClientId=c)
        self._water_mass = {}
        holders = list(holders)
        if not holders:
            return
        share = PARTICLE_MASS * len(self.particles) / len(holders)
        for b in holders:
            p.changeDynamics(b, -1, mass=p.getDynamicsInfo(b, -1, physicsClientId=c)[0] + share, physicsClientId=c)
            self._water_mass[b] = share

    def _carry_water(self) -> None:
        """Frozen water in a vessel follows it; it thaws once the vessel tilts past ``WATER_THAW_TILT``."""
        p, c = self._p, self.client
        vessel, local, last = self._water_vessel
        if not self._shifted(vessel, last):     # a woken island's micrometre jiggle is not a move
            return
        x, quat = p.getBasePositionAndOrientation(vessel, physicsClientId=c)
        R = _rot(quat)
        for b, q in zip(self.particles, local @ R.T + np.asarray(x)):
            p.resetBasePositionAndOrientation(b, q.tolist(), [0, 0, 0, 1], physicsClientId=c)
        self._water_vessel = (vessel, local, (x, quat))
        if R[2, 2] < math.cos(WATER_THAW_TILT):
            self._thaw()

    def _thaw(self) -> None:
        p, c = self._p, self.client
        self._weigh_water([])
        self._swap_particles(frozen=False)
        if self._water_vessel is not None:     # the water moves on as the vessel moved it
            vessel = self._water_vessel[0]
            x = np.asarray(p.getBasePositionAndOrientation(vessel, physicsClientId=c)[0])
            v, w = p.getBaseVelocity(vessel, physicsClientId=c)
            for b, q in zip(self.particles, self.particle_positions()):
                p.resetBaseVelocity(b, (np.asarray(v) + np.cross(w, q - x)).tolist(), physicsClientId=c)
        self._water_frozen, self._water_still, self._water_vessel = False, 0.0, None

    def _swap_particles(self, frozen: bool) -> None:
        pos = self.particle_positions()
        for b in self.particles:
            self._p.removeBody(b, physicsClientId=self.client)
        self.particles = [particle(self.client, q, self._particle_shapes, frozen=frozen) for q in pos]

    def _shifted(self, body: int, pq) -> bool:
        pos, quat = self._p.getBasePositionAndOrientation(body, physicsClientId=self.client)
        dq = abs(float(np.dot(quat, pq[1])))
        return float(np.linalg.norm(np.subtract(pos, pq[0]))) > WATER_THAW_MOVE or dq < math.cos(WATER_THAW_TURN / 2)

    def _wipe(self) -> None:
        """Marks under the sponge come off only while it presses on the table with ``WIPE_FORCE``
        (its contacts' normal forces summed): a sponge hovering a millimetre above wipes nothing."""
        if not self._dirt_left.any():
            return
        T = self.transform("sponge")
        if T[2, 2] < math.cos(UPRIGHT_TOL):
            return
        contacts = self._p.getContactPoints(bodyA=self.objects["sponge"], bodyB=self.table, physicsClientId=self.client)
        if sum(cp[9] for cp in contacts) < WIPE_FORCE:
            return
        hx, hy = CATALOGUE["sponge"].extra["half"]
        idx = np.flatnonzero(self._dirt_left)
        local = (self._dirt_xy[idx] - T[:2, 3]) @ T[:2, :2]
        under = (np.abs(local[:, 0]) <= hx) & (np.abs(local[:, 1]) <= hy)
        for i in idx[under]:
            self._dirt_left[i] = False
            # a wiped mark is gone from view: it sinks into the table top (it has no collision)
            self._p.resetBasePositionAndOrientation(self.dirt[i], [*self._dirt_xy[i], -0.01], [0, 0, 0, 1],
                                                    physicsClientId=self.client)

    def _stir(self) -> None:
        if not self._containers:
            return
        tips = {t: self.tip(t) for t in self._tools}
        for cname in self._containers:
            inner = CATALOGUE[cname].inner
            T = self.transform(cname)
            for tname, tp in tips.items():
                local = (tp - T[:3, 3]) @ T[:3, :3]
                key = (tname, cname)
                r2 = local[0] ** 2 + local[1] ** 2
                if not (inner.z0 <= local[2] <= inner.z1 and STIR_AXIS_R ** 2 <= r2 <= inner.half[0] ** 2):
                    self._last_angle.pop(key, None)
                    continue
                a = math.atan2(local[1], local[0])
                last = self._last_angle.get(key)
                if last is not None:
                    self._turns[cname] += (a - last + math.pi) % (2 * math.pi) - math.pi
                self._last_angle[key] = a

    def _person(self, raw: dict) -> None:
        """The person takes an object only once it was presented: inside the hand zone and
        still (under ``PRESENT_SPEED``) for ``PRESENT_S`` while the gripper held it, then let go
        there. An object dropped anywhere else, or let go before it was presented, is not taken."""
        (cx, cy, cz), radius = self.hand_over_zone[0].tolist(), self.hand_over_zone[1]
        held = None
        for name, ((x, y, z), _) in raw.items():
            last = self._last_pos.get(name)
            self._last_pos[name] = (x, y, z)
            if name in self._given or (x - cx) ** 2 + (y - cy) ** 2 + (z - cz) ** 2 > radius ** 2:
                self._free_in_zone.pop(name, None)
                self._still_in_zone.pop(name, None)
                continue
            if held is None:
                held = self.robot.gripper.holding() or -2
            speed = math.dist(last, (x, y, z)) / (self.dt * BOOKKEEPING_EVERY) if last is not None else 0.0
            if held == self.objects[name]:
                self._free_in_zone.pop(name, None)
                if speed < PRESENT_SPEED:
                    self._still_in_zone[name] = self._still_in_zone.get(name, 0.0) + self.dt * BOOKKEEPING_EVERY
                else:
                    self._still_in_zone.pop(name, None)
                continue
            if self._still_in_zone.get(name, 0.0) < PRESENT_S:
                continue                                     # never presented: the hand does not grab
            self._free_in_zone[name] = self._free_in_zone.get(name, 0) + 1
            if self._free_in_zone[name] >= TAKE_AFTER:
                self._take(name, self.objects[name])

    def _take(self, name: str, body: int) -> None:
        p, c = self._p, self.client
        pos, quat = p.getBasePositionAndOrientation(body, physicsClientId=c)
        # the hand closes around the object from below: palm just under it, then a grip (constraint)
        hand_pos = [pos[0], pos[1], pos[2] - 0.05]
        p.resetBasePositionAndOrientation(self.hand, hand_pos, [0, 0, 0, 1], physicsClientId=c)
        inv_pos, inv_quat = p.invertTransform(hand_pos, [0, 0, 0, 1])
        rel_pos, rel_quat = p.multiplyTransforms(inv_pos, inv_quat, pos, quat)
        cid = p.createConstraint(self.hand, -1, body, -1, p.JOINT_FIXED, [0, 0, 0], rel_pos, [0, 0, 0],
                                 parentFrameOrientation=rel_quat, physicsClientId=c)
        p.changeConstraint(cid, maxForce=HAND_GRIP_FORCE, physicsClientId=c)
        self._given[name] = (cid, np.asarray(rel_pos))

    # -------------------------------------------------------------------- success checks
    def on(self, o: str, d: str) -> bool:
        """``o`` rests on (or in) ``d``: touches it, is inside its outline, and is not held."""
        body = self._obj(o)
        if self.held(o) or o in self._given:
            return False
        if d == "table":
            return self._touching(body, self.table)
        if d == o:
            raise WorldError(f"on({o}, {d}): an object cannot be on itself")
        dest = self._obj(d)
        if not self._touching(body, dest):
            return False
        m = CATALOGUE[d]
        pos, quat = self._p.getBasePositionAndOrientation(body, physicsClientId=self.client)
        local = self._local(d, np.asarray(pos))[0]
        if local[2] < 0:
            return False
        if m.support is not None:
            hx, hy = m.support
            if m.inner is not None and m.inner.shape == "cylinder":
                return bool(math.hypot(local[0], local[1]) <= hx)
            return bool(abs(local[0]) <= hx and abs(local[1]) <= hy)
        if m.inner is not None:
            return bool(m.inner.contains(np.array([local[0], local[1], max(local[2], m.inner.z0)]))[0])
        from .objects import FOOTPRINT
        return bool(math.hypot(local[0], local[1]) <= FOOTPRINT[d])

    def upright(self, o: str) -> bool:
        """``o``'s +z is within 15 degrees of vertical."""
        return bool(self.transform(o)[2, 2] >= math.cos(UPRIGHT_TOL))

    def held(self, o: str) -> bool:
        """Both gripper pads squeeze ``o``."""
        return self.robot.gripper.holding() == self._obj(o)

    def poured(self, o: str, c: str) -> float:
        """Fraction of ``o``'s particles (its water) now inside container ``c``."""
        self._obj(o)
        if c == o:
            raise WorldError(f"poured({o}, {c}): pouring into itself")
        inner = self._inner(c, "poured")
        if o != "bottle" or not self.particles:
            return 0.0
        inside = inner.contains(self._local(c, self.particle_positions()))
        return float(inside.mean())

    def particle_positions(self) -> np.ndarray:
        """(N, 3) world positions of the bottle's water particles."""
        return np.array([self._p.getBasePositionAndOrientation(b, physicsClientId=self.client)[0]
                         for b in self.particles]).reshape(-1, 3)

    def inside(self, points: np.ndarray, c: str) -> np.ndarray:
        """Which of the (N, 3) world ``points`` lie inside container ``c``."""
        return self._inner(c, "inside").contains(self._local(c, points))

    def _inner(self, c: str, check: str):
        self._obj(c)
        inner = CATALOGUE[c].inner
        if inner is None:
            valid = ", ".join(n for n in self.objects if CATALOGUE[n].inner is not None)
            raise WorldError(f"{check}(…, {c}): '{c}' is not a container (valid: {valid})")
        return inner

    def wiped(self, surface: str = "table") -> float:
        """Fraction of the dirt patch on ``surface`` (only ``table``) cleared so far."""
        if surface != "table":
            raise WorldError(f"wiped({surface}): unknown surface (valid: table)")
        return float(1.0 - self._dirt_left.mean()) if len(self.dirt) else 1.0

    def stirred(self, c: str) -> float:
        """Net turns a tool's tip has made about ``c``'s axis while inside ``c`` (and more than
        ``STIR_AXIS_R`` from the axis, where its angle means something)."""
        self._inner(c, "stirred")
        return abs(self._turns.get(c, 0.0)) / (2 * math.pi)

    def given(self, o: str) -> bool:
        """The person took ``o`` and holds it still: it is where the hand's grip put it (within
        ``GIVEN_SLIP``), not pulled away again by a gripper that kept hold of it."""
        body = self._obj(o)
        if o not in self._given:
            return False
        p, c = self._p, self.client
        hand_pos, hand_quat = p.getBasePositionAndOrientation(self.hand, physicsClientId=c)
        pos = p.getBasePositionAndOrientation(body, physicsClientId=c)[0]
        inv_pos, inv_quat = p.invertTransform(hand_pos, hand_quat)
        rel = p.multiplyTransforms(inv_pos, inv_quat, pos, [0, 0, 0, 1])[0]
        return bool(np.linalg.norm(np.subtract(rel, self._given[o][1])) <= GIVEN_SLIP)

    def lifted(self, o: str) -> float:
        """How far (m) ``o``'s bottom stands above where it stood when time started."""
        self._obj(o)
        return float(self.transform(o)[2, 3] - self._start[o][2, 3])

    def disturbed(self, named=()) -> list[str]:
        """The objects not in ``named`` that moved more than ``COLLATERAL_MOVE`` from where they
        stood when time started, or toppled (stood upright and no longer do), with how:
        ``["mug moved 4.2 cm", "glass toppled"]``. A run that disturbed any has not succeeded."""
        out = []
        for n in self.objects:
            if n in named:
                continue
            T0, T = self._start[n], self.transform(n)
            d = float(np.linalg.norm(T[:3, 3] - T0[:3, 3]))
            if CATALOGUE[n].has_up and T0[2, 2] >= math.cos(UPRIGHT_TOL) and T[2, 2] < math.cos(UPRIGHT_TOL):
                out.append(f"{n} toppled")
            elif d > COLLATERAL_MOVE:
                out.append(f"{n} moved {100 * d:.1f} cm")
        return out

    def check(self, expr: str):
        """Evaluate a check written as a string: ``"on(bottle, tray)"`` gives its value,
        ``"poured(bottle, glass) >= 0.8"`` compares it (``>=, <=, >, <, ==``) and gives a bool."""
        m = _EXPR.match(expr)
        if not m:
            raise WorldError(f"check '{expr}': expected name(arg, ...) (valid names: {', '.join(CHECKS)})")
        name, args = m.group(1), [a.strip() for a in m.group(2).split(",") if a.strip()]
        if name not in CHECKS:
            raise WorldError(f"check '{expr}': unknown check '{name}' (valid: {', '.join(CHECKS)})")
        if len(args) != _ARITY[name]:
            raise WorldError(f"check '{expr}': {name} takes {_ARITY[name]} argument(s), got {len(args)}")
        value = getattr(self, name)(*args)
        if m.group(3) is None:
            return value
        try:
            bound = float(m.group(4))
        except ValueError:
            raise WorldError(f"check '{expr}': '{m.group(4)}' is not a number") from None
        return bool(_COMPARE[m.group(3)](float(value), bound))

    # -------------------------------------------------------------------- views
    def state(self) -> np.ndarray:
        """Every dynamic body's position, orientation and velocities, flattened (for determinism tests)."""
        p, c = self._p, self.client
        out = []
        for b in list(self.objects.values()) + self.particles:
            pos, quat = p.getBasePositionAndOrientation(b, physicsClientId=c)
            lin, ang = p.getBaseVelocity(b, physicsClientId=c)
            out += [*pos, *quat, *lin, *ang]
        out += list(self.robot.q) + list(self.robot.dq) + list(self.robot.gripper.finger_positions)
        return np.array(out)
