# The tabletop laid anywhere: the same table, arm and objects as `tabletop`, but every object
# may stand anywhere in the region the arm works in (x 0.28-0.58, y -0.40..0.40 from the base,
# the large ones kept off the base by their footprint), at any yaw, as close as 1 cm to its
# neighbours, and the spill lies anywhere on the free table in one of several shapes and
# colours. `bench tasks` keeps a trial's objects and a few distractors (`only`) and draws the
# person's hand along the +y edge (`hand_over`). Frame and units as in tabletop.yaml.
name: tabletop_wide

table:
  size: [1.05, 1.25, 0.04]
  centre: [0.275, -0.025]
  friction: 0.5

hand_over:
  centre: [0.15, 0.60, 0.20]
  radius: 0.10

gap: 0.01                     # m kept between two footprints

dirt:
  x: [0.30, 0.56]
  y: [-0.35, 0.35]
  size: [0.10, 0.08]
  grid: [5, 4]
  yaw: [-3.14159, 3.14159]
  shapes: [patch, streak, spots]
  colours: [coffee, wine, ink, grass, soot]

objects:
  tray:   {x: [0.33, 0.58], y: [-0.40, 0.40], yaw: [-3.14159, 3.14159]}
  box:    {x: [0.28, 0.58], y: [-0.40, 0.40], yaw: [-3.14159, 3.14159]}
  plate:  {x: [0.28, 0.58], y: [-0.40, 0.40]}
  bowl:   {x: [0.28, 0.58], y: [-0.40, 0.40]}
  bottle: {x: [0.28, 0.58], y: [-0.40, 0.40], yaw: [-3.14159, 3.14159]}
  glass:  {x: [0.28, 0.58], y: [-0.40, 0.40]}
  mug:    {x: [0.28, 0.58], y: [-0.40, 0.40], yaw: [-3.14159, 3.14159]}
  can:    {x: [0.28, 0.58], y: [-0.40, 0.40], yaw: [-3.14159, 3.14159]}
  apple:  {x: [0.28, 0.58], y: [-0.40, 0.40], yaw: [-3.14159, 3.14159]}
  spoon:  {x: [0.28, 0.58], y: [-0.40, 0.40], yaw: [-3.14159, 3.14159]}
  sponge: {x: [0.28, 0.58], y: [-0.40, 0.40], yaw: [-3.14159, 3.14159]}
  marker: {x: [0.28, 0.58], y: [-0.40, 0.40], yaw: [-3.14159, 3.14159]}
