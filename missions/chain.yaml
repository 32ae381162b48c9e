# Two templates in one instruction, in the order the person means them.
name: chain-clean-then-place
world: {scene: tabletop, seed: 1}
instruction: "wipe the table and then put the can on the tray"
answers: {confirm: yes}      # should the parser flag the chain uncertain: headless, the run needs the go-ahead
# what the person meant, judged whatever the parser made of it
expect: ["wiped(table) >= 0.9", "on(can, tray)", "upright(can)"]
