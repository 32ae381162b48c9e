"""The paper's baselines, trained on the same split as Instruct2Act (its comparison table).

All read the same input (the sentence embedding tiled to L), have the same argument heads
(the pointer-generator over the instruction's word pieces) and the same constrained
decoder, so the table compares the action-sequence networks alone:

    lstm          LSTM (256)                         -> time-distributed dense
    bilstm        BiLSTM (256 per direction)         -> time-distributed dense
    bilstm_mha    BiLSTM (256/dir) -> 8-head self-attention (d_k 256, W_O 2048 -> 512) -> dense

With the paper's d = 1024 (BERT-large) their action networks have the paper's 1.32 M,
2.63 M and 6.83 M parameters; here d = 384 (MiniLM) and the argument heads add theirs.
The networks themselves are branches of :class:`instruct2act.parser.model.Instruct2Act`
(one file that reads like the paper); this module names and builds them.
"""
from __future__ import annotations

BASELINES: tuple[str, ...] = ("lstm", "bilstm", "bilstm_mha")


def build(name: str, d: int = 384):
    """A fresh baseline network for embeddings of size ``d``."""
    from instruct2act.parser.model import Instruct2Act, ParserConfig

    if name not in BASELINES:
        raise ValueError(f"unknown baseline {name!r} (valid: {', '.join(BASELINES)})")
    return Instruct2Act(ParserConfig(arch=name, d=d))
