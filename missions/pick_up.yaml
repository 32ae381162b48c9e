# Pick up: the template that ends with the object held.
name: pick-up-can
world: {scene: tabletop, seed: 2}
instruction: "pick up the can"
