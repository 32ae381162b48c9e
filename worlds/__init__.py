"""Worlds: the PyBullet Kinova Gen3 with its gripper and wrist camera, tabletop scenes and success checks."""
