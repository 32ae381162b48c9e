# "Put it on the tray" with nothing named: the object is asked for. Headless and without an
# answer the mission halts naming the slot; `--answer object=can` completes it.
name: missing-object
world: {scene: tabletop, seed: 0}
plan: ["reach(?)", "grasp(?)", "lift(?)", "move(?, tray)", "place(?, tray)", "release(?)", "retract()"]
