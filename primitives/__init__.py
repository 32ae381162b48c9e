"""Primitives: the behaviour-tree leaves, and the motion layer they move the arm with.

- ``base``: the leaf contract (``Primitive``, a py_trees behaviour with declared arguments,
  pre/postconditions and help); ``interface``: ``RobotIO``, all a leaf may use (no poses).
- ``builtin``: locate, reach, grasp, lift, move, tilt, place, give, wipe, stir, release,
  retract; ``registry``: discovery of every primitive through the ``instruct2act.primitives``
  entry points; ``loop``: a plain tick loop; ``bench_leaves``: ``instruct2act bench leaves``.
- ``datrn``: DATRN, the paper's trajectory learner (its equation and ``u(t)`` are in that
  module's docstring), and ``PeriodicDATRN`` for wiping and stirring.
- ``dmp``, ``dmp_ga``: the DMP baseline and the paper's GA-tuned DMP.
- ``control``: per-tick trackers (``CartesianTracker``, ``JointMove``) with damped least
  squares on the pinocchio Jacobian and ruckig limiting every command.
- ``demos``: the demonstration library (``demos/``) and its record / import commands.
- ``lasa``, ``bench_datrn``: the LASA data and ``instruct2act bench datrn``.
"""
