"""What a primitive may use: the robot's own senses and commands, never the world's truth.

:class:`RobotIO` is built by whoever runs the tree (the executive, a test's loop) from a
``worlds.World`` and handed to every leaf's ``setup(io=...)``. It offers joint state and
commands, the gripper (command, opening, whether something is squeezed between the pads),
the wrist camera through ``perception``'s analyzer, the kinematics, the demonstration
library, the simulated clock, and the hand-over point the task was set up with. The dirt a wipe
clears is found through the camera (``perception.dirt``), never given. It has no
method that returns an object's pose: a leaf knows where things are only from what the
camera showed it (``tests/test_primitives.py`` also checks that no module under
``primitives/`` calls the world's pose functions). It never steps the physics.
"""
from __future__ import annotations

import functools

import numpy as np

from .control import Limits


class RobotIO:
    """The narrow interface of the arm, gripper and wrist camera (see the module docstring)."""

    def __init__(self, world, analyzer=None, backend: str = "yolo", inference: str = "auto"):
        from instruct2act.perception.analyzer import EnvironmentAnalyzer

        self._robot = world.robot
        self._clock = world                          # read for ``t`` only
        self.kin = world.robot.kin
        self.dt = float(world.control_dt)      # one control period (a tick)
        self.analyzer = analyzer if analyzer is not None else EnvironmentAnalyzer.for_world(world, backend,
                                                                                              inference=inference)
        self.hand_over_point = np.array(world.hand_over_zone[0], float)
        self.limits = Limits.gen3(kin=self.kin)

    # -- clock and joints ----------------------------------------------------------
    @property
    def t(self) -> float:
        """Simulated time, s."""
        return float(self._clock.t)

    @property
    def q(self) -> np.ndarray:
        return self._robot.q

    @property
    def dq(self) -> np.ndarray:
        return self._robot.dq

    def tool_pose(self) -> np.ndarray:
        """The tool frame from the joint angles (forward kinematics, proprioception only)."""
        return self.kin.fk(self._robot.q, "tool")

    def command_velocities(self, dq: np.ndarray) -> None:
        self._robot.command_velocities(dq)

    def command_positions(self, q: np.ndarray) -> None:
        self._robot.command_positions(q)

    def hold(self) -> None:
        """Zero joint velocity: the safe state a leaf leaves the arm in."""
        self._robot.command_velocities(np.zeros(7))

    # -- gripper ---------------------------------------------------------------
    def open_gripper(self, speed: float = 0.1) -> None:
        self._robot.gripper.open(speed=speed)

    def close_gripper(self, force: float = 60.0, speed: float = 0.1, firm: bool = False) -> None:
        """Close; ``firm``: press with ``force`` itself once on the object (see ``Gripper.close``)."""
        self._robot.gripper.close(force=force, speed=speed, firm=firm)

    @property
    def opening(self) -> float:
        """Distance between the pads, m."""
        return float(self._robot.gripper.opening)

    def pad_forces(self) -> tuple[float, float]:
        """Normal force (N) on the left (tool +x) and the right pad, from whatever they touch
        (the pads' force sensing; it does not say what is touched)."""
        return self._robot.gripper.pad_forces()

    def something_between_pads(self) -> bool:
        """Both pads press on one body (force sensing): something is held, not which."""
        return self._robot.gripper.holding() is not None

    # -- learned motion --------------------------------------------------------
    @staticmethod
    @functools.lru_cache(maxsize=None)
    def demo_model(name: str):
        """DATRN (or PeriodicDATRN for periodic demonstrations) fitted on demonstration ``name``."""
        from . import demos
        from .datrn import DATRN, PeriodicDATRN

        d = demos.load(name)
        return PeriodicDATRN().fit(d.t, d.y) if d.periodic else DATRN().fit(d.t, d.y)
