# The paper's pick-and-pour: the bottle's water into the glass, the bottle put back.
# On this seed the leaves pour all the water but the bottle falls over when put back, so the
# world's upright check fails (exit 1); bench leaves: pour 4/5 seeds.
name: pour-water
world: {scene: tabletop, seed: 1}
instruction: "could you pour some water into the glass?"
