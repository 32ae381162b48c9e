"""The bench's trial streams: ``dev`` (tune and debug on it), ``test`` (publish it, never tune on
it) and ``ci`` (the suite's smoke trials). The split's name is part of every seed's derivation,
so no split's trials are another's (``../shared/spec/evaluation.md``)."""
from __future__ import annotations

import zlib

import numpy as np

SPLITS = ("dev", "test", "ci")


def split_rng(split: str, *keys: int) -> np.random.Generator:
    """The random stream of one trial: ``split`` and the integer ``keys`` (bench seed, task, trial)."""
    if split not in SPLITS:
        raise ValueError(f"unknown split '{split}' (valid: {', '.join(SPLITS)})")
    return np.random.default_rng([zlib.crc32(split.encode()), *map(int, keys)])


def split_seed(split: str, *keys: int) -> int:
    """A world seed of ``split``'s stream."""
    return int(split_rng(split, *keys).integers(1 << 30))
