# The tabletop scene: a Kinova Gen3 on a table, the twelve canonical objects, a dirt
# patch to wipe and a person's hand beside the table for hand-overs.
#
# Frame: the robot base is the origin on the table top (z = 0), +x forward, +z up; m, rad.
# A number is fixed; [lo, hi] is drawn uniformly with the world's seed (that is what
# randomises). x, y place an object's bottom centre, yaw turns it about +z. Objects that
# would overlap are redrawn, in the order written here. A mission's `world` section may
# override any of this (see load_scene in worlds/scene.py).
name: tabletop

table:
  size: [1.05, 1.25, 0.04]    # top extent along x, y and its thickness; legs to a floor 0.74 m below
  centre: [0.275, -0.025]     # the top spans x -0.25..0.80, y -0.65..0.60
  friction: 0.5               # lacquered wood

hand_over:                    # the person's hand waits here, at the table's +y edge
  centre: [0.15, 0.60, 0.20]
  radius: 0.10

dirt:                         # a patch of small flat marks that wiping with the sponge clears
  x: [0.28, 0.30]
  y: [-0.02, 0.01]
  size: [0.10, 0.08]
  grid: [5, 4]

# Everything a task moves stays within about 0.63 m of the base, where the arm can still
# hold its tool vertical above a carried object.
objects:
  tray:   {x: [0.49, 0.51], y: [-0.40, -0.38], yaw: [-0.05, 0.05]}
  plate:  {x: [0.59, 0.61], y: [-0.07, -0.05]}
  box:    {x: [0.54, 0.56], y: [0.30, 0.32], yaw: [-0.1, 0.1]}
  bowl:   {x: [0.49, 0.51], y: [0.12, 0.14]}
  bottle: {x: [0.41, 0.43], y: [-0.18, -0.16], yaw: [-3.14159, 3.14159]}
  glass:  {x: [0.26, 0.28], y: [-0.22, -0.20]}
  mug:    {x: [0.35, 0.37], y: [0.34, 0.36], yaw: [-0.3, 0.3]}
  can:    {x: [0.26, 0.28], y: [0.16, 0.18], yaw: [-3.14159, 3.14159]}
  apple:  {x: [0.46, 0.50], y: [-0.03, 0.03], yaw: [-3.14159, 3.14159]}
  spoon:  {x: [0.19, 0.21], y: [-0.42, -0.40], yaw: [-0.2, 0.2]}
  sponge: {x: [0.19, 0.21], y: [0.31, 0.33], yaw: [-0.3, 0.3]}
  marker: {x: [0.29, 0.31], y: [0.48, 0.50], yaw: [-0.2, 0.2]}
