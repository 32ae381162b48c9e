# The paper's pick-and-pour: the bottle's water into the glass, the bottle put back.
# Today this run fails the world's checks on most seeds (bench leaves: pour 1/5): the bottle
# turns in the pads while the water runs, and the leaves cannot see it (README, "leaves").
name: pour-water
world: {scene: tabletop, seed: 1}
instruction: "could you pour some water into the glass?"
