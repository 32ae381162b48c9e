"""The instruction parser: English instruction -> plan (see the sub-action grammar). Knows nothing of robots."""
