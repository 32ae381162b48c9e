"""Primitives: one behaviour-tree leaf each, moving the arm with DATRN tracked by a PD loop.

The motion layer the leaves build on:

- ``datrn``: DATRN, the paper's trajectory learner (its equation and ``u(t)`` are in that
  module's docstring), and ``PeriodicDATRN`` for wiping and stirring.
- ``dmp``, ``dmp_ga``: the DMP baseline and the paper's GA-tuned DMP.
- ``control``: per-tick trackers (``CartesianTracker``, ``JointMove``) with damped least
  squares on the pinocchio Jacobian and ruckig limiting every command.
- ``demos``: the demonstration library (``demos/``) and its record / import commands.
- ``lasa``, ``bench_datrn``: the LASA data and ``instruct2act bench datrn``.
"""
