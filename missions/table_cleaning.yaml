# The paper's table cleaning: the sponge over the table's wipe area.
name: wipe-table
world: {scene: tabletop, seed: 1}
instruction: "please wipe the table with the sponge"
