# The paper's pick-and-give: the can handed to the person at the table's edge.
name: give-can
world: {scene: tabletop, seed: 0}
instruction: "hand me the can please"
