"""Perception: wrist RGB-D frames -> object positions in the robot's base frame."""
