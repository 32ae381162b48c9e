# Stirring the bowl with the spoon.
name: stir-bowl
world: {scene: tabletop, seed: 0}
instruction: "stir the bowl with the spoon"
