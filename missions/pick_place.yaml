# The paper's pick-and-place, from a typed instruction: parsed, compiled, run, checked.
name: can-to-tray
world: {scene: tabletop, seed: 0}
instruction: "Could you put the can on the tray?"
answers: {}
expect: ["on(can, tray)", "upright(can)"]
