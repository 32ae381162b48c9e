# An explicit tree: py_trees' composites and decorators, step strings as leaves.
name: tree-can-tray-or-box
world: {scene: tabletop, seed: 3}
tree:
  sequence:
    - "reach(can)"
    - retry: {times: 2, child: "grasp(can)"}
    - "lift(can)"
    - selector:
        - timeout: {seconds: 40, child: {sequence: ["move(can, tray)", "place(can, tray)"]}}
        - sequence: ["move(can, box)", "place(can, box)"]
    - "release(can)"
    - "retract()"
expect: ["on(can, tray)"]
