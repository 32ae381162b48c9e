# A plan given directly (no parser): the plan grammar of plans.md.
name: plan-can-to-tray
world: {scene: tabletop, seed: 2}
plan: ["reach(can)", "grasp(can)", "lift(can)", "move(can, tray)", "place(can, tray)", "release(can)", "retract()"]
