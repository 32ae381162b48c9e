# The example plugin's primitive (plugins/instruct2act-push): slide the apple towards the tray.
name: push-apple
world: {scene: tabletop, seed: 0}
tree:
  sequence: ["push(apple, tray)", "retract()"]
expect: ["upright(apple)"]
