"""The executive: plans compiled into py_trees behaviour trees, missions, the CLI, the live view and run logs."""
