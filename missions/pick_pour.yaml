# The paper's pick-and-pour: the bottle's water into the glass, the bottle put back.
name: pour-water
world: {scene: tabletop, seed: 1}
instruction: "could you pour some water into the glass?"
