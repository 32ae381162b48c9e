"""Errors of the worlds package.

Each carries ``exit_code`` so the command line prints it as one line instead of a
traceback; messages name the file, the key and the valid choices (bad input) or
the pose and how far off it is (no inverse-kinematics solution).
"""
from __future__ import annotations


class WorldError(ValueError):
    """Bad input to a world: unknown name, malformed file, value out of range."""

    exit_code = 2


class SceneError(WorldError):
    """A scene file or a scene override is malformed or names something unknown."""


class UnreachableError(ValueError):
    """No joint configuration within the limits reaches the requested pose."""

    exit_code = 1
