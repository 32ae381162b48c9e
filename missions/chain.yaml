# Two templates in one instruction, in the order the person means them.
name: chain-clean-then-place
world: {scene: tabletop, seed: 1}
instruction: "wipe the table and then put the can on the tray"
