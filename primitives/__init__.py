"""Primitives: one behaviour-tree leaf each, moving the arm with DATRN tracked by a PD loop."""
