# The example plugin's primitive (plugins/instruct2act-push): slide the apple towards the tray.
# The push comes down behind the apple on the side away from the tray, where the scene's bowl
# stands within a finger's width of it: this mission leaves the bowl out.
name: push-apple
world: {scene: tabletop, seed: 0, objects: {bowl: null}}
tree:
  sequence: ["push(apple, tray)", "retract()"]
expect: ["upright(apple)"]
