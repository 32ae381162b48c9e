"""The Kinova Gen3 and its 2F-85-like gripper in PyBullet.

The robot sends motor commands and reads its state; it never steps the
simulation (whoever owns the world does). Commands are held until changed.
Joint limits, efforts and velocities come from the URDF; the same URDF feeds
``Kinematics``, so ``Gen3.frame_pose`` is what a real robot's TF tree would say.

Grasps are held by friction between the pads and the object only: nothing here
creates a constraint between the robot and another body (the one constraint is
the gripper's internal finger coupling).
"""
from __future__ import annotations

import numpy as np
import pybullet as p

from .errors import WorldError
from .kinematics import HOME, RETRACT, Kinematics
from .urdf import ARM_JOINTS, FINGER_JOINTS, FINGER_LINKS, URDF_PATH, load_numbers

__all__ = ["HOME", "RETRACT", "Gen3", "Gripper"]


class Gripper:
    """Two prismatic fingers driven with a force limit and a speed.

    A finger's joint value is its pad's distance from the tool axis, so the opening
    (the distance between the pads) is the sum of the two. Speeds are of the opening
    (m/s); each finger moves at half of it.
    """

    max_opening = 0.085
    OPEN_FORCE = 60.0          # N per finger while opening or moving to a width
    MIN_HOLD_FORCE = 0.5       # N of normal force per pad before a contact counts as a grip

    def __init__(self, client: int, body: int, joint_indices: list[int], link_indices: list[int]):
        self.client, self.body = client, body
        self.joint_indices = list(joint_indices)
        self.link_indices = list(link_indices)
        g = load_numbers()["gripper"]
        self.force_range = tuple(float(f) for f in g["grip_force"])
        self.speed_range = tuple(float(s) for s in g["closing_speed"])
        self.target_opening = self.max_opening
        self._squeeze_force: float | None = None    # set while closing (see close / squeeze)
        self._squeezing = False
        # The 2F-85's linkage keeps both fingers at the same distance from the tool axis. Two
        # independently force-driven fingers would leave the pair free to drift sideways while
        # squeezing, so a gear constraint between the two finger joints (robot-internal; it never
        # touches a grasped object) plays the linkage.
        self.coupling = p.createConstraint(body, self.link_indices[0], body, self.link_indices[1], p.JOINT_GEAR,
                                           [1, 0, 0], [0, 0, 0], [0, 0, 0], physicsClientId=client)
        p.changeConstraint(self.coupling, gearRatio=-1.0, maxForce=1000.0, erp=0.2, physicsClientId=client)

    def _check(self, key: str, value: float, valid: tuple[float, float], unit: str) -> float:
        value = float(value)
        if not valid[0] <= value <= valid[1]:
            raise WorldError(f"gripper {key} {value:g} {unit} is out of range; valid: {valid[0]:g} to {valid[1]:g} {unit}")
        return value

    def _drive(self, width: float, force: float, speed: float) -> None:
        self.target_opening = width
        for j in self.joint_indices:
            p.setJointMotorControl2(self.body, j, p.POSITION_CONTROL, targetPosition=width / 2, targetVelocity=0.0,
                                    force=force, maxVelocity=speed / 2, positionGain=0.2,
                                    physicsClientId=self.client)

    def open(self, speed: float = 0.1) -> None:
        """Open fully at ``speed`` m/s."""
        self._squeeze_force = None
        self._drive(self.max_opening, self.OPEN_FORCE, self._check("speed", speed, self.speed_range, "m/s"))

    def close(self, force: float = 60.0, speed: float = 0.05, firm: bool = False) -> None:
        """Close at ``speed`` m/s, squeezing with at most ``force`` N per finger (datasheet 20-235 N).

        A PyBullet position motor stalled on an object pushes only as hard as its velocity cap
        asks (about 390 N per m/s: 10 N at the default 0.05 m/s), not up to its force limit.
        That soft grip is what every task of the scripted oracle was tuned with, so it stays
        the default. ``firm``: once both pads touch one body, :meth:`squeeze` lifts the cap
        and the pads press with ``force`` itself (for loads that would turn in a soft grip).
        """
        force = self._check("force", force, self.force_range, "N")
        self._squeeze_force = force if firm else None
        self._squeezing = False
        self._drive(0.0, force, self._check("speed", speed, self.speed_range, "m/s"))

    SQUEEZE_VELOCITY = 2.0     # m/s cap once the pads are on the object: never the binding limit

    def squeeze(self) -> None:
        """Called by the world each bookkeeping tick: a closing gripper whose pads both touch one
        body presses with its commanded force from then on."""
        if self._squeeze_force is None or self._squeezing or self.target_opening > 0.0:
            return
        left, right = self._pad_forces()
        if left.keys() & right.keys():
            self._squeezing = True
            self._drive(0.0, self._squeeze_force, 2 * self.SQUEEZE_VELOCITY)

    def set_opening(self, width: float, speed: float = 0.1) -> None:
        """Move the pads to ``width`` m apart."""
        self._squeeze_force = None
        self._drive(self._check("width", width, (0.0, self.max_opening), "m"), self.OPEN_FORCE,
                    self._check("speed", speed, self.speed_range, "m/s"))

    @property
    def opening(self) -> float:
        """Current distance between the pads, m."""
        states = p.getJointStates(self.body, self.joint_indices, physicsClientId=self.client)
        return float(sum(s[0] for s in states))

    @property
    def finger_positions(self) -> tuple[float, float]:
        states = p.getJointStates(self.body, self.joint_indices, physicsClientId=self.client)
        return float(states[0][0]), float(states[1][0])

    def _pad_forces(self) -> list[dict[int, float]]:
        """Per finger: body id -> total normal force of its contacts with that finger."""
        out = []
        for link in self.link_indices:
            forces: dict[int, float] = {}
            for c in p.getContactPoints(bodyA=self.body, linkIndexA=link, physicsClientId=self.client):
                if c[2] != self.body:
                    forces[c[2]] = forces.get(c[2], 0.0) + c[9]
            out.append(forces)
        return out

    def pad_forces(self) -> tuple[float, float]:
        """Total normal force (N) on the left and the right finger, from whatever they touch."""
        left, right = self._pad_forces()
        return float(sum(left.values())), float(sum(right.values()))

    def contact_forces(self, body: int) -> tuple[float, float]:
        """Total normal force (N) of the left and the right finger on ``body``."""
        left, right = self._pad_forces()
        return left.get(body, 0.0), right.get(body, 0.0)

    def in_contact(self, body: int) -> bool:
        """Both fingers touch ``body``."""
        left, right = self._pad_forces()
        return body in left and body in right

    def holding(self) -> int | None:
        """The body squeezed between both fingers (from contacts and their forces), else None."""
        left, right = self._pad_forces()
        both = [(min(left[b], right[b]), b) for b in left.keys() & right.keys()
                if min(left[b], right[b]) >= self.MIN_HOLD_FORCE]
        return max(both)[1] if both else None


class Gen3:
    """The Gen3 7-DOF arm with its gripper, loaded with a fixed base at the origin."""

    def __init__(self, client: int, urdf_path: str | None = None):
        self.client = client
        self.urdf_path = str(urdf_path or URDF_PATH)
        self.kin = Kinematics(self.urdf_path)
        self.body = p.loadURDF(self.urdf_path, basePosition=(0, 0, 0), useFixedBase=True,
                               flags=p.URDF_USE_INERTIA_FROM_FILE, physicsClientId=client)
        self.joint_by_name: dict[str, int] = {}
        self.link_by_name: dict[str, int] = {p.getBodyInfo(self.body, physicsClientId=client)[0].decode(): -1}
        for j in range(p.getNumJoints(self.body, physicsClientId=client)):
            info = p.getJointInfo(self.body, j, physicsClientId=client)
            self.joint_by_name[info[1].decode()] = j
            self.link_by_name[info[12].decode()] = j
        self.joint_indices = [self.joint_by_name[n] for n in ARM_JOINTS]
        infos = [p.getJointInfo(self.body, j, physicsClientId=client) for j in self.joint_indices]
        self.effort_limit = np.array([i[10] for i in infos])
        self.velocity_limit = np.array([i[11] for i in infos])
        for link in self.link_by_name.values():
            # No artificial drag: the motors alone decide how the arm moves.
            p.changeDynamics(self.body, link, linearDamping=0.0, angularDamping=0.0, physicsClientId=client)
        for j, vmax in zip(self.joint_indices, self.velocity_limit):
            p.changeDynamics(self.body, j, maxJointVelocity=float(vmax), physicsClientId=client)
        fingers = [self.joint_by_name[n] for n in FINGER_JOINTS]
        self.gripper = Gripper(client, self.body, fingers, [self.link_by_name[n] for n in FINGER_LINKS])
        self.reset(HOME)

    # -- state --------------------------------------------------------------------------------
    @property
    def q(self) -> np.ndarray:
        """Joint angles (7,), rad; continuous joints are not wrapped."""
        return np.array([s[0] for s in p.getJointStates(self.body, self.joint_indices, physicsClientId=self.client)])

    @property
    def dq(self) -> np.ndarray:
        """Joint velocities (7,), rad/s."""
        return np.array([s[1] for s in p.getJointStates(self.body, self.joint_indices, physicsClientId=self.client)])

    def frame_pose(self, frame: str = "tool") -> np.ndarray:
        """(4, 4) pose of a frame in the base frame, from the kinematics of the measured joints."""
        return self.kin.fk(self.q, frame, fingers=self.gripper.finger_positions)

    def links(self) -> set[int]:
        """Every link index of the robot body, the base (-1) included."""
        return set(self.link_by_name.values())

    # -- commands -----------------------------------------------------------------------------
    def _q7(self, q, what: str) -> np.ndarray:
        q = np.asarray(q, dtype=float)
        if q.shape != (7,) or not np.all(np.isfinite(q)):
            raise WorldError(f"{what} must be 7 finite joint values, got {np.asarray(q).tolist()}")
        return q

    def reset(self, q, opening: float | None = None) -> None:
        """Set the joint state directly (initial state only) and hold it."""
        q = self._q7(q, "reset configuration")
        for j, a in zip(self.joint_indices, q):
            p.resetJointState(self.body, j, float(a), 0.0, physicsClientId=self.client)
        width = self.gripper.max_opening if opening is None else float(opening)
        for j in self.gripper.joint_indices:
            p.resetJointState(self.body, j, width / 2, 0.0, physicsClientId=self.client)
        self.gripper.set_opening(width)
        self.command_positions(q)

    def command_positions(self, q, max_velocity=None) -> None:
        """Drive the joints to ``q`` (held until changed), each at most ``max_velocity`` rad/s.

        ``max_velocity`` (a scalar or 7 values) is capped at the URDF limits. Continuous
        joints move the short or long way exactly as the numbers say; no wrapping.
        """
        q = self._q7(q, "joint target")
        vmax = self.velocity_limit if max_velocity is None else np.minimum(
            np.broadcast_to(np.asarray(max_velocity, dtype=float), (7,)), self.velocity_limit)
        self.q_target = q.copy()
        for j, a, f, v in zip(self.joint_indices, q, self.effort_limit, vmax):
            p.setJointMotorControl2(self.body, j, p.POSITION_CONTROL, targetPosition=float(a), targetVelocity=0.0,
                                    force=float(f), maxVelocity=float(v), positionGain=0.3, velocityGain=1.0,
                                    physicsClientId=self.client)

    def command_velocities(self, dq) -> None:
        """Joint velocities (7,), clipped to the URDF limits, held until changed.

        PyBullet solves a velocity motor as a constraint with the joint's effort as its
        bound, so gravity cannot drag a joint off its commanded velocity; a joint
        commanded to 0 is held at its current angle by a position motor (no drift).
        """
        dq = np.clip(self._q7(dq, "joint velocities"), -self.velocity_limit, self.velocity_limit)
        q = self.q
        self.q_target = None
        for j, a, v, f in zip(self.joint_indices, q, dq, self.effort_limit):
            if v == 0.0:
                p.setJointMotorControl2(self.body, j, p.POSITION_CONTROL, targetPosition=float(a), targetVelocity=0.0,
                                        force=float(f), positionGain=0.3, velocityGain=1.0,
                                        physicsClientId=self.client)
            else:
                p.setJointMotorControl2(self.body, j, p.VELOCITY_CONTROL, targetVelocity=float(v), force=float(f),
                                        physicsClientId=self.client)
