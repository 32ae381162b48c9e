# Two templates in one instruction, in the order the person means them.
name: chain-clean-then-place
world: {scene: tabletop, seed: 1}
instruction: "wipe the table and then put the can on the tray"
answers: {confirm: yes}      # the parser flags this chain uncertain: headless, the run needs the go-ahead
