"""Instruct2Act: instruction embedding -> sub-action sequence, as in the paper.

Notation follows the paper's implementation section:

    E_i in R^d          sentence embedding of instruction T (here all-MiniLM-L6-v2, d = 384;
                        the paper's BERT-large has d = 1024)
    R_i,t = E_i         tiled to the plan length L (t = 1..L)
    h_bi  = BiLSTM_256(R)                         (B, L, 512)
    H~    = concat_j softmax(Q_j K_j^T / sqrt(d_k)) V_j  W_O,   h = 8, d_k = 256
                                                  (B, L, 2048) -> (B, L, 512)
    H_ff  = LayerNorm(BiLSTM_128(H~))  = B        (B, L, 256)
    Z     = BiLSTM_64(B)                          (B, L, 128)   latent (bottleneck)
    B^    = BiLSTM_128(Z)                         (B, L, 256)   reconstruction
    P_t   = softmax(W b^_t + b)                   (B, L, C)     C = 11 actions + END
    loss  = sum_t CE(P_t, y_t) + lambda * MSE(B, B^)

Objects. The paper's network predicts only the action of each step, and a mean-pooled
sentence vector does not keep which object goes where ("the can in the box" and "the
box ... the can" pool to nearly the same vector). So each step also has two argument
heads, one per argument position, built as a pointer-generator: a query from the
step's state b^_t attends over the instruction's own word pieces (their contextual and
input embeddings, read by a small token BiLSTM), and the object is read off the word it
points at (a per-token classifier over the object vocabulary, shared by all steps);
a gate mixes this with a plain classifier over the argument vocabulary, which carries
the values that no word names: ``?`` (the instruction left it out), the defaults
``spoon``/``sponge``, ``table`` after a pour, ``person``, or no argument. Pointing
separates *which* mention fills a slot (order, roles) from *what* the mention is
(synonyms, typos), so both generalise from few examples.

The output is always a valid plan: :mod:`instruct2act.parser.decode` scores every chain
of grammar templates under these per-step distributions and fills each template slot
once (the same object in reach, grasp, lift, ...), restricted to sensible values.

Architectures (``ParserConfig.arch``), all with the same argument heads and decoder:
``lstm``, ``bilstm``, ``bilstm_mha`` (the paper's baselines), ``instruct2act`` (the
paper's model) and ``i2a_grounded``: the paper's network whose attention block attends
from the steps to the instruction's tokens instead of to the tiled copies of one vector,
with a step-position embedding added to R (our design, for word order and chains), and
``i2a_frames`` (below), and ``i2a_frames_ft``: ``i2a_frames`` that also fine-tunes the
embedder's last two layers. A :class:`FramesEnsemble` (``NAME.ens.json`` beside the member
checkpoints) averages several frame networks trained from different seeds.
"""
from __future__ import annotations

import json
import math
import os
from dataclasses import asdict, dataclass
from pathlib import Path

import torch
import torch.nn as nn
import torch.nn.functional as F
from torch.nn.utils.rnn import pack_padded_sequence, pad_packed_sequence

from instruct2act.parser.errors import InputError
from instruct2act.parser.grammar import ACTIONS, MAX_STEPS, TASKS, VALUES

END = len(ACTIONS)          # action class after the last step
NONE = len(VALUES)          # argument class "no argument at this position"
N_OBJ = len(VALUES) - 1     # values a word can name (all but "?")
ARCHS = ("lstm", "bilstm", "bilstm_mha", "instruct2act", "i2a_grounded", "i2a_frames", "i2a_frames_ft")
STEP_ARCHS = ARCHS[:-2]


@dataclass
class ParserConfig:
    arch: str = "instruct2act"
    d: int = 384                # sentence embedding size (embedder hidden size)
    L: int = MAX_STEPS          # plan length after padding
    C: int = len(ACTIONS) + 1   # sub-action classes + END
    V: int = len(VALUES) + 1    # argument values + NONE
    n_lstm: int = 256           # first (Bi)LSTM units per direction
    n_head: int = 8
    d_k: int = 256
    d_out: int = 512            # W_O output
    n_ff: int = 128             # feed-forward BiLSTM units per direction
    n_z: int = 64               # autoencoder encoder units per direction (latent 128)
    n_dec: int = 128            # autoencoder decoder units per direction (back to 256)
    n_tok: int = 128            # token BiLSTM units per direction (argument pointer memory)
    lam: float = 0.5            # weight of the reconstruction term
    dropout: float = 0.1
    lex_drop: float = 0.0       # training only: share of word pieces whose input embedding is hidden
    n_ft: int = 0               # i2a_frames_ft: the embedder's last layers trained with the parser
    ft_heads: int = 12          # their attention heads (the embedder's; 16 for BERT-large)
    ft_ff: int = 1536           # their feed-forward width (the embedder's intermediate size)

    def to_dict(self) -> dict:
        return asdict(self)


class BiLSTM(nn.Module):
    def __init__(self, n_in: int, n_hidden: int, bidirectional: bool = True):
        super().__init__()
        self.rnn = nn.LSTM(n_in, n_hidden, batch_first=True, bidirectional=bidirectional)

    def forward(self, x: torch.Tensor, lengths: torch.Tensor | None = None) -> torch.Tensor:
        if lengths is None or bool((lengths == x.shape[1]).all()):   # no padding: packing changes nothing
            return self.rnn(x)[0]
        packed = pack_padded_sequence(x, lengths.cpu(), batch_first=True, enforce_sorted=False)
        return pad_packed_sequence(self.rnn(packed)[0], batch_first=True, total_length=x.shape[1])[0]


class MultiHeadAttention(nn.Module):
    """h heads of size d_k on inputs of size n_in; concat (h*d_k) -> W_O -> d_out."""

    def __init__(self, n_q: int, n_kv: int, n_head: int, d_k: int, d_out: int):
        super().__init__()
        self.n_head, self.d_k = n_head, d_k
        self.W_Q = nn.Linear(n_q, n_head * d_k)
        self.W_K = nn.Linear(n_kv, n_head * d_k)
        self.W_V = nn.Linear(n_kv, n_head * d_k)
        self.W_O = nn.Linear(n_head * d_k, d_out)

    def forward(self, x: torch.Tensor, mem: torch.Tensor | None = None,
                mask: torch.Tensor | None = None) -> torch.Tensor:
        mem = x if mem is None else mem
        B, Lq, _ = x.shape
        Lk = mem.shape[1]
        q = self.W_Q(x).view(B, Lq, self.n_head, self.d_k).transpose(1, 2)    # (B, h, Lq, d_k)
        k = self.W_K(mem).view(B, Lk, self.n_head, self.d_k).transpose(1, 2)  # (B, h, Lk, d_k)
        v = self.W_V(mem).view(B, Lk, self.n_head, self.d_k).transpose(1, 2)
        att = q @ k.transpose(-2, -1) / math.sqrt(self.d_k)                   # (B, h, Lq, Lk)
        if mask is not None:
            att = att.masked_fill(~mask[:, None, None, :], float("-inf"))
        y = F.softmax(att, dim=-1) @ v                                        # (B, h, Lq, d_k)
        return self.W_O(y.transpose(1, 2).reshape(B, Lq, self.n_head * self.d_k))  # (B, Lq, d_out)


class TokenMemory(nn.Module):
    """The instruction's word pieces, read by a BiLSTM: what the argument pointer points at."""

    def __init__(self, cfg: ParserConfig):
        super().__init__()
        self.proj = nn.Linear(2 * cfg.d, 2 * cfg.n_tok)
        self.rnn = BiLSTM(2 * cfg.n_tok, cfg.n_tok)
        self.drop = nn.Dropout(cfg.dropout)
        self.d, self.lex_drop = cfg.d, getattr(cfg, "lex_drop", 0.0)

    def forward(self, tokens: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
        if self.training and self.lex_drop > 0:
            # Hide some word pieces' input embeddings (their spelling) so that the network
            # also reads them through the contextual states, which place an unseen word
            # near the known ones of similar meaning ("whisk" near "stir").
            hide = torch.rand(tokens.shape[:2], device=tokens.device) < self.lex_drop
            tokens = torch.cat([tokens[..., :self.d], tokens[..., self.d:] * ~hide[..., None]], -1)
        x = self.drop(torch.tanh(self.proj(tokens)))                          # (B, T, 2 n_tok)
        return self.rnn(x, mask.sum(1))                                       # (B, T, 2 n_tok)


class ArgumentHeads(nn.Module):
    """Pointer-generator over the argument vocabulary for the two argument positions of a step."""

    def __init__(self, cfg: ParserConfig, n_state: int, n_args: int = 2):
        super().__init__()
        n_mem = 2 * cfg.n_tok
        self.word_value = nn.Linear(n_mem, N_OBJ)           # what a word names
        self.query = nn.Linear(n_state, n_args * n_mem)     # one pointer query per argument
        self.gen = nn.Linear(n_state, n_args * cfg.V)       # values no word names
        self.gate = nn.Linear(n_state, n_args)
        self.V, self.n_mem, self.n_args = cfg.V, n_mem, n_args

    def forward(self, s: torch.Tensor, mem: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
        with torch.autocast(s.device.type, enabled=False):  # probabilities in fp32 under bf16 training
            return self._forward(s.float(), mem.float(), mask)

    def _forward(self, s: torch.Tensor, mem: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
        B, L, _ = s.shape
        q = self.query(s).view(B, L, self.n_args, self.n_mem)                 # (B, L, 2, M)
        att = torch.einsum("blkm,btm->blkt", q, mem) / math.sqrt(self.n_mem)  # (B, L, 2, T)
        att = att.masked_fill(~mask[:, None, None, :], float("-inf"))
        p_word = F.softmax(self.word_value(mem), dim=-1)                      # (B, T, N_OBJ)
        p_ptr = torch.einsum("blkt,btv->blkv", F.softmax(att, -1), p_word)    # (B, L, 2, N_OBJ)
        p_ptr = F.pad(p_ptr, (0, self.V - N_OBJ))                             # (B, L, 2, V)
        p_gen = F.softmax(self.gen(s).view(B, L, self.n_args, self.V), dim=-1)
        g = torch.sigmoid(self.gate(s)).unsqueeze(-1)                         # (B, L, 2, 1)
        return torch.log(g * p_ptr + (1 - g) * p_gen + 1e-9)                  # log-probs (B, L, 2, V)


class Instruct2Act(nn.Module):
    """All five architectures; ``forward(x, targets=None) -> ((action_logits, arg_logp), loss)``.

    ``x`` is a dict: ``E`` (B, d) sentence embeddings, ``tokens`` (B, T, 2d) token features,
    ``mask`` (B, T) bool. ``targets``: ``actions`` (B, L) and ``args`` (B, L, 2) class ids.
    """

    def __init__(self, cfg: ParserConfig):
        super().__init__()
        if cfg.arch not in STEP_ARCHS:
            raise ValueError(f"unknown architecture {cfg.arch!r} (valid: {', '.join(ARCHS)})")
        self.cfg = cfg
        a, n = cfg.arch, cfg.n_lstm
        self.drop = nn.Dropout(cfg.dropout)
        self.memory = TokenMemory(cfg)
        if a == "i2a_grounded":
            self.pos = nn.Parameter(torch.zeros(cfg.L, cfg.d))
        self.bilstm = BiLSTM(cfg.d, n, bidirectional=a != "lstm")
        width = n if a == "lstm" else 2 * n
        if a in ("bilstm_mha", "instruct2act", "i2a_grounded"):
            n_kv = 2 * cfg.n_tok if a == "i2a_grounded" else 2 * n
            self.mha = MultiHeadAttention(2 * n, n_kv, cfg.n_head, cfg.d_k, cfg.d_out)
            width = cfg.d_out
        if a in ("instruct2act", "i2a_grounded"):
            self.ff = BiLSTM(cfg.d_out, cfg.n_ff)
            self.ln = nn.LayerNorm(2 * cfg.n_ff)
            self.encoder = BiLSTM(2 * cfg.n_ff, cfg.n_z)
            self.decoder = BiLSTM(2 * cfg.n_z, cfg.n_dec)
            width = 2 * cfg.n_dec
        self.head = nn.Linear(width, cfg.C)   # time-distributed dense (softmax in the loss)
        self.args = ArgumentHeads(cfg, width)

    def forward(self, x: dict, targets: dict | None = None):
        cfg = self.cfg
        mask = x["mask"]
        mem = self.memory(x["tokens"][..., :2 * cfg.d], mask)                 # (B, T, 256)
        R = x["E"].unsqueeze(1).expand(-1, cfg.L, -1)                         # (B, L, d)
        if cfg.arch == "i2a_grounded":
            R = R + self.pos
        h = self.drop(self.bilstm(R))                                         # (B, L, 512)
        rec = None
        if cfg.arch == "bilstm_mha":
            h = self.mha(h)                                                   # (B, L, 512)
        elif cfg.arch in ("instruct2act", "i2a_grounded"):
            if cfg.arch == "i2a_grounded":
                Ht = self.mha(h, mem, mask)                                   # steps attend to words
            else:
                Ht = self.mha(h)                                              # (B, L, 512)
            Bf = self.ln(self.ff(self.drop(Ht)))                              # (B, L, 256) = B
            Z = self.encoder(Bf)                                              # (B, L, 128)
            h = self.decoder(Z)                                               # (B, L, 256) = B^
            rec = F.mse_loss(h.float(), Bf.float())
        logits = self.head(self.drop(h))                                      # (B, L, C)
        arg_logp = self.args(h, mem, mask)                                    # (B, L, 2, V)
        loss = None
        if targets is not None:
            ce = F.cross_entropy(logits.float().reshape(-1, cfg.C), targets["actions"].reshape(-1))
            arg = F.nll_loss(arg_logp.reshape(-1, cfg.V), targets["args"].reshape(-1))
            loss = ce + arg + (cfg.lam * rec if rec is not None else 0.0)
            self.last_losses = {"ce": float(ce.detach()), "arg": float(arg.detach()),
                                "rec": float(rec.detach()) if rec is not None else 0.0}
        return (logits, arg_logp), loss

    @torch.no_grad()
    def predict(self, x: dict) -> tuple[torch.Tensor, torch.Tensor]:
        """Per-step log-probabilities: actions (B, L, C), arguments (B, L, 2, V)."""
        if self.training:   # walking the module tree costs more than a small member's own ops
            self.eval()
        (logits, arg_logp), _ = self(x)
        return F.log_softmax(logits.float(), -1), arg_logp

    def plans(self, x: dict) -> list:
        """The best valid plan of each instruction (:class:`decode.Decoded`)."""
        from instruct2act.parser.decode import decode

        act, arg = self.predict(x)
        return [decode(a, g) for a, g in zip(act.numpy(), arg.numpy())]

    def n_params(self) -> int:
        return sum(p.numel() for p in self.parameters())


SLOTS = ("o", "c", "d", "t")      # template slots, one head each (plans.md's o, c, d, t)
N_FRAMES = 3                      # a chain holds at most three templates


class Instruct2ActFrames(nn.Module):
    """Our design, ``i2a_frames``: predict the chain of templates directly, not 27 steps.

    The per-step networks above must find where the second and third templates start
    (offsets 3, 5, 7, 8 or 9 steps later) from one tiled vector; most of their errors on
    chains are of that kind. Here three frame queries (one per template of a chain, in
    execution order) read the instruction's words through a small transformer decoder
    (self-attention between the frames, so "before you B, A" can put A first; cross-
    attention to the token memory). Each frame state gives the template type (7 + none)
    and, through the same pointer-generator as above, its slot values o, c, d, t.
    The decoder (:func:`decode.decode_frames`) again searches only valid chains.
    """

    def __init__(self, cfg: ParserConfig):
        super().__init__()
        self.cfg = cfg
        n = 2 * cfg.n_tok
        self.memory = TokenMemory(cfg)
        self.sent = nn.Linear(cfg.d, n)
        self.queries = nn.Parameter(torch.randn(N_FRAMES, n) * 0.02)
        layer = nn.TransformerDecoderLayer(n, cfg.n_head, dim_feedforward=2 * n, dropout=cfg.dropout,
                                           batch_first=True, norm_first=True)
        self.decoder = nn.TransformerDecoder(layer, num_layers=2)
        self.type_head = nn.Linear(n, len(TASKS) + 1)
        self.args = ArgumentHeads(cfg, n, n_args=len(SLOTS))

    top_layers = 0  # embedder layers this model runs itself (see Instruct2ActFramesFT)

    def token_features(self, x: dict) -> torch.Tensor:
        """(B, T, 2d): the frozen embedder's last hidden state and input word-piece embedding."""
        return x["tokens"][..., :2 * self.cfg.d]

    def _memory_mask(self, mask: torch.Tensor, n_q: int, dtype: torch.dtype) -> torch.Tensor:
        """The padding as an additive cross-attention mask (B * heads, n_q, T). The same numbers
        as ``memory_key_padding_mask``, whose shape check imports sympy through torch's symbolic
        shapes on first use: 1.3 s of the parser's start-up."""
        m = torch.zeros(mask.shape, dtype=dtype, device=mask.device).masked_fill_(~mask, float("-inf"))
        return m[:, None, None, :].expand(-1, self.cfg.n_head, n_q, -1).reshape(-1, n_q, mask.shape[1])

    def forward(self, x: dict, targets: dict | None = None):
        mask = x["mask"]
        mem = self.memory(self.token_features(x), mask)                       # (B, T, 256)
        B = mem.shape[0]
        q = self.queries.unsqueeze(0).expand(B, -1, -1) + self.sent(x["E"]).unsqueeze(1)  # (B, 3, 256)
        h = self.decoder(q, mem, memory_mask=self._memory_mask(mask, q.shape[1], mem.dtype))  # (B, 3, 256)
        type_logits = self.type_head(h)                                       # (B, 3, 8)
        slot_logp = self.args(h, mem, mask)                                   # (B, 3, 4, V)
        loss = None
        if targets is not None:
            ce = F.cross_entropy(type_logits.float().reshape(-1, type_logits.shape[-1]),
                                 targets["types"].reshape(-1))
            arg = F.nll_loss(slot_logp.reshape(-1, self.cfg.V), targets["slots"].reshape(-1),
                             ignore_index=-100)
            loss = ce + arg
            self.last_losses = {"ce": float(ce.detach()), "arg": float(arg.detach()), "rec": 0.0}
        return (type_logits, slot_logp), loss

    @torch.inference_mode()
    def predict(self, x: dict) -> tuple[torch.Tensor, torch.Tensor]:
        """Log-probabilities: template types (B, 3, 8), slots (B, 3, 4, V)."""
        if self.training:   # walking the module tree costs more than a small member's own ops
            self.eval()
        (logits, slot_logp), _ = self(x)
        return F.log_softmax(logits.float(), -1), slot_logp

    def plans(self, x: dict) -> list:
        from instruct2act.parser.decode import decode_frames

        t, s = self.predict(x)
        return [decode_frames(a, b) for a, b in zip(t.numpy(), s.numpy())]

    def n_params(self) -> int:
        return sum(p.numel() for p in self.parameters())


class EncoderLayer(nn.Module):
    """One BERT encoder layer (post-norm, GELU), the same computation as the embedder's."""

    def __init__(self, d: int, n_head: int, d_ff: int, eps: float = 1e-12):
        super().__init__()
        self.query, self.key, self.value = nn.Linear(d, d), nn.Linear(d, d), nn.Linear(d, d)
        self.attn_out, self.ln1 = nn.Linear(d, d), nn.LayerNorm(d, eps=eps)
        self.ff_in, self.ff_out, self.ln2 = nn.Linear(d, d_ff), nn.Linear(d_ff, d), nn.LayerNorm(d, eps=eps)
        self.n_head = n_head

    # the embedder's parameter names of each module
    BERT_NAMES = {"query": "attention.self.query", "key": "attention.self.key", "value": "attention.self.value",
                  "attn_out": "attention.output.dense", "ln1": "attention.output.LayerNorm",
                  "ff_in": "intermediate.dense", "ff_out": "output.dense", "ln2": "output.LayerNorm"}

    def load_bert(self, w: dict, prefix: str) -> None:
        with torch.no_grad():
            for mod, name in self.BERT_NAMES.items():
                getattr(self, mod).weight.copy_(w[f"{prefix}{name}.weight"])
                getattr(self, mod).bias.copy_(w[f"{prefix}{name}.bias"])

    def fuse_half(self) -> None:
        """Inference only: every matrix as a :class:`HalfLinear`, q, k and v as one (one pass
        over the input instead of three)."""
        self.qkv = HalfLinear(torch.cat([self.query.weight, self.key.weight, self.value.weight]),
                              torch.cat([self.query.bias, self.key.bias, self.value.bias]))
        del self.query, self.key, self.value
        for name in ("attn_out", "ff_in", "ff_out"):
            lin = getattr(self, name)
            setattr(self, name, HalfLinear(lin.weight, lin.bias))

    def forward(self, x: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
        B, T, d = x.shape
        if hasattr(self, "qkv"):
            q, k, v = self.qkv(x).view(B, T, 3, self.n_head, d // self.n_head).permute(2, 0, 3, 1, 4)
        else:
            q, k, v = (f(x).view(B, T, self.n_head, d // self.n_head).transpose(1, 2)
                       for f in (self.query, self.key, self.value))
        a = F.scaled_dot_product_attention(q, k, v, attn_mask=mask[:, None, None, :])
        x = self.ln1(x + self.attn_out(a.transpose(1, 2).reshape(B, T, d)))
        return self.ln2(x + self.ff_out(F.gelu(self.ff_in(x))))


def _prepack_fp16(w: torch.Tensor, b: torch.Tensor | None):
    try:
        return torch.ops.quantized.linear_prepack_fp16(w, b)
    except (RuntimeError, AttributeError, NotImplementedError):  # a build or processor without fbgemm
        return None


class HalfLinear(nn.Module):
    """An inference-only ``nn.Linear`` whose weight is held in fp16; inputs, outputs and sums
    stay fp32.

    A parse multiplies a few dozen word pieces by each matrix once, so its time goes to
    reading the weights rather than to arithmetic: fbgemm's fp16-weight kernel reads half
    the bytes and runs the parse's matrices in about half the time (``bench parser``'s
    latency; the plans of the design sets are unchanged, see the model card). Where fbgemm
    cannot run, the same fp16-rounded weights are multiplied in fp32, so every processor
    computes the same numbers up to the order of the sums."""

    def __init__(self, weight: torch.Tensor, bias: torch.Tensor | None):
        super().__init__()
        w = weight.detach().float().half().float()   # rounded once, for both paths
        b = None if bias is None else bias.detach().float()
        self.in_features, self.out_features = w.shape[1], w.shape[0]
        self.packed = _prepack_fp16(w, b)
        self.weight = None if self.packed is not None else w
        self.bias = None if self.packed is not None else b

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        if self.packed is not None:
            return torch.ops.quantized.linear_dynamic_fp16(x.float(), self.packed)
        return F.linear(x.float(), self.weight, self.bias)

    def extra_repr(self) -> str:
        return f"in_features={self.in_features}, out_features={self.out_features}, fbgemm={self.packed is not None}"


def half_weights(module: nn.Module) -> nn.Module:
    """``module`` (in place) for inference with every ``nn.Linear`` a :class:`HalfLinear`
    (an :class:`EncoderLayer` also fuses q, k and v). ``nn.MultiheadAttention`` reads its
    matrices itself and keeps them. Not for training: the weights are no longer parameters."""
    if isinstance(module, EncoderLayer):
        module.fuse_half()
        return module
    for name, child in list(module.named_children()):
        if isinstance(child, nn.MultiheadAttention):
            continue
        if type(child) is nn.Linear:
            setattr(module, name, HalfLinear(child.weight, child.bias))
        else:
            half_weights(child)
    return module


class Instruct2ActFramesFT(Instruct2ActFrames):
    """Our design, ``i2a_frames_ft``: :class:`Instruct2ActFrames` that also trains the
    embedder's last ``n_ft`` layers (started from the embedder's own weights).

    The frozen embedder was trained to pool a sentence into one vector for similarity, not
    to mark which clause a word belongs to or which verb governs an object; the frame
    queries must recover that from features made for another purpose. Fine-tuning the top
    layers lets the word states themselves carry clause and role, while the lower layers
    (and the sentence vector) stay the pretrained ones, so the vocabulary's meaning is kept.
    The token features then hold a third part, the hidden state entering those layers
    (``Embedder.encode(top=n_ft)``); parsing costs the same embedder pass plus these layers.
    """

    def __init__(self, cfg: ParserConfig):
        if cfg.n_ft < 1:
            raise ValueError(f"i2a_frames_ft trains at least one embedder layer (n_ft = {cfg.n_ft})")
        super().__init__(cfg)
        self.top = nn.ModuleList([EncoderLayer(cfg.d, cfg.ft_heads, cfg.ft_ff) for _ in range(cfg.n_ft)])

    @property
    def top_layers(self) -> int:
        return self.cfg.n_ft

    def init_from_embedder(self, path) -> None:
        """Copy the embedder's last ``n_ft`` layers (``model.safetensors`` in its folder)."""
        from instruct2act.parser.embedder import bert_weights

        w = bert_weights(path)
        n_layers = 1 + max(int(k.split(".")[2]) for k in w if k.startswith("encoder.layer."))
        for j, layer in enumerate(self.top):
            layer.load_bert(w, f"encoder.layer.{n_layers - self.cfg.n_ft + j}.")

    def token_features(self, x: dict) -> torch.Tensor:
        d, t = self.cfg.d, x["tokens"]
        if t.shape[-1] != 3 * d:
            raise ValueError(f"i2a_frames_ft needs token features with the hidden state entering the last "
                             f"{self.cfg.n_ft} layers (Embedder.encode(top={self.cfg.n_ft}))")
        h = t[..., 2 * d:]
        for layer in self.top:
            h = layer(h, x["mask"])
        return torch.cat([h, t[..., d:2 * d]], -1)


def top_layers(model: nn.Module) -> int:
    """How many of the embedder's last layers ``model`` needs the input of (0: none)."""
    if isinstance(model, FramesEnsemble):
        return max(top_layers(m) for m in model.members)
    return getattr(model, "top_layers", 0)


class FramesEnsemble(nn.Module):
    """Several ``i2a_frames`` networks read as one: their log-probabilities are averaged.

    Members trained from different seeds on different generated rows make different
    mistakes on phrasings none of them saw; the mean of their log-probabilities (a
    normalised geometric mean) keeps what they agree on, and the same grammar-constrained
    decoder turns it into one valid plan. The members share the embedder and the token
    features, so a second member adds only its own small network (and an ``i2a_frames_ft``
    member its fine-tuned layers) to the parse time.
    """

    def __init__(self, members: list[nn.Module], names: list[str]):
        super().__init__()
        if not members or any(not isinstance(m, Instruct2ActFrames) for m in members):
            raise ValueError("an ensemble needs one or more i2a_frames / i2a_frames_ft members")
        # the members share one set of token features, with one hidden state entering the top layers
        ft = {top_layers(m) for m in members} - {0}
        if len(ft) > 1:
            raise ValueError(f"ensemble members fine-tuned different numbers of embedder layers ({sorted(ft)}); "
                             "an ensemble's fine-tuned members must agree")
        self.members = nn.ModuleList(members)
        self.names = list(names)
        self.cfg = members[0].cfg

    @staticmethod
    def _mean(outs: list) -> tuple[torch.Tensor, torch.Tensor]:
        return torch.stack([o[0] for o in outs]).mean(0), torch.stack([o[1] for o in outs]).mean(0)

    _pool = None   # (pid, executor): a forked child inherits no worker threads, so it makes its own

    def _predict_each(self, x: dict) -> list:
        """Every member's log-probabilities, the members run side by side: one instruction's
        ops are too small to keep two cores busy each, two members' are not (a parse 2-3 ms sooner).
        Limited to one thread (``Parser(threads=1)``), they run one after the other."""
        if len(self.members) == 1 or torch.get_num_threads() < 2:
            return [m.predict(x) for m in self.members]
        if FramesEnsemble._pool is None or FramesEnsemble._pool[0] != os.getpid():
            from concurrent.futures import ThreadPoolExecutor
            FramesEnsemble._pool = os.getpid(), ThreadPoolExecutor(max_workers=4, thread_name_prefix="i2a-member")
        return list(FramesEnsemble._pool[1].map(lambda m: m.predict(x), self.members))

    @torch.inference_mode()
    def predict(self, x: dict) -> tuple[torch.Tensor, torch.Tensor]:
        return self._mean(self._predict_each(x))

    def plans(self, x: dict) -> list:
        """The plans of the averaged log-probabilities, each with ``agree``: whether every member,
        decoded alone, gives the same plan. Members that read a sentence differently are a
        stronger sign of a wrong plan than a low step confidence (on the test split it flags 53
        of the default ensemble's 87 errors, the step confidence 39), so the parser marks such
        plans uncertain."""
        from instruct2act.parser.decode import decode_frames

        outs = self._predict_each(x)
        t, s = self._mean(outs)
        res = [decode_frames(a, b) for a, b in zip(t.numpy(), s.numpy())]
        if len(outs) > 1:
            own = [[decode_frames(a, b).plan for a, b in zip(o[0].numpy(), o[1].numpy())] for o in outs]
            for j, d in enumerate(res):
                d.agree = all(p[j] == own[0][j] for p in own[1:])
        return res

    def n_params(self) -> int:
        return sum(m.n_params() for m in self.members)


ENSEMBLE_SUFFIX = ".ens.json"   # an ensemble is a small manifest naming member checkpoints beside it


def model_name(path) -> str:
    """``parser/weights/x.pt`` or ``x.ens.json`` -> ``x``."""
    n = Path(path).name
    return n[:-len(ENSEMBLE_SUFFIX)] if n.endswith(ENSEMBLE_SUFFIX) else Path(n).stem


def weights_file(name, folder) -> Path:
    """The file behind a model name in ``folder`` (a checkpoint or an ensemble), or a given path."""
    p = Path(name)
    if p.suffix == ".pt" or p.name.endswith(ENSEMBLE_SUFFIX):
        return p
    ens = Path(folder) / f"{name}{ENSEMBLE_SUFFIX}"
    return ens if ens.exists() else Path(folder) / f"{name}.pt"


def model_names(folder) -> list[str]:
    """Every model in ``folder``: checkpoints and ensembles."""
    folder = Path(folder)
    return sorted([p.stem for p in folder.glob("*.pt")] + [model_name(p) for p in folder.glob(f"*{ENSEMBLE_SUFFIX}")])


def write_ensemble(path, members: list[str], meta: dict | None = None) -> None:
    Path(path).write_text(json.dumps({"members": list(members), "combine": "mean log-probability",
                                      "meta": meta or {}}, indent=1) + "\n")


def build(cfg: ParserConfig) -> nn.Module:
    """The network of ``cfg.arch``."""
    if cfg.arch == "i2a_frames":
        return Instruct2ActFrames(cfg)
    if cfg.arch == "i2a_frames_ft":
        return Instruct2ActFramesFT(cfg)
    return Instruct2Act(cfg)


def collate(E, tokens: list, idx=None) -> dict:
    """Batch dict from sentence embeddings (N, d) and a list of (T_i, 2d) token arrays."""
    import numpy as np

    idx = range(len(tokens)) if idx is None else idx
    idx = list(idx)
    T = max(len(tokens[i]) for i in idx)
    D = tokens[idx[0]].shape[1]
    buf = np.zeros((len(idx), T, D), np.float32)
    mask = np.zeros((len(idx), T), bool)
    for j, i in enumerate(idx):
        n = len(tokens[i])
        buf[j, :n] = tokens[i]
        mask[j, :n] = True
    return {"E": torch.as_tensor(np.asarray(E)[idx], dtype=torch.float32),
            "tokens": torch.from_numpy(buf), "mask": torch.from_numpy(mask)}


# matrices at least this big are stored as int8
Q8_MIN_NUMEL = 4096


def _quantise(v: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Symmetric int8 per output row: (codes, fp32 scales); the error is at most half a step."""
    scale = (v.abs().amax(dim=1, keepdim=True) / 127.0).clamp_min(1e-12)
    return torch.round(v / scale).to(torch.int8), scale


def save_checkpoint(model: nn.Module, path, meta: dict) -> None:
    """Config + weights + vocabulary + whatever ``meta`` holds (embedder, metrics, seed).
    Weight matrices are stored as int8 with a scale per row (what keeps the shipped package
    small), everything else as fp16; ``load_checkpoint`` restores fp32."""
    state, q8 = {}, {}
    for k, v in model.state_dict().items():
        v = v.detach().float() if v.is_floating_point() else v
        if v.is_floating_point() and v.dim() == 2 and v.numel() >= Q8_MIN_NUMEL:
            q8[k] = _quantise(v)
        else:
            state[k] = v.half() if v.is_floating_point() else v
    torch.save({"config": model.cfg.to_dict(), "state_dict": state, "q8": q8, "actions": list(ACTIONS),
                "values": list(VALUES), "meta": meta}, path)


def train_seconds(meta: dict) -> float:
    """A model's whole training time: its own run and that of the model it continued (--init)."""
    return (meta.get("train_s") or 0.0) + (meta.get("init_train_s") or 0.0)


def load_checkpoint(path) -> tuple[nn.Module, dict]:
    """A checkpoint (``.pt``) or an ensemble manifest (``.ens.json``) -> (model in eval mode, meta)."""
    path = Path(path)
    if path.name.endswith(ENSEMBLE_SUFFIX):
        spec = json.loads(path.read_text())
        loaded = [load_checkpoint(path.parent / f"{m}.pt") for m in spec["members"]]
        embedders = {meta.get("embedder") for _, meta in loaded}
        if len(embedders) != 1:
            raise InputError(f"{path}: members were trained with different embedders {sorted(map(str, embedders))}")
        meta = {**spec.get("meta", {}), "embedder": embedders.pop(), "members": spec["members"],
                "train_s": sum(train_seconds(m) for _, m in loaded)}
        return FramesEnsemble([m for m, _ in loaded], spec["members"]).eval(), meta
    ck = torch.load(path, map_location="cpu", weights_only=True)
    if ck["actions"] != list(ACTIONS) or ck["values"] != list(VALUES):
        raise InputError(f"{path}: checkpoint vocabulary differs from this grammar; retrain it")
    model = build(ParserConfig(**ck["config"]))
    state = {k: v.float() if v.is_floating_point() else v for k, v in ck["state_dict"].items()}
    state.update({k: q.float() * scale.float() for k, (q, scale) in ck.get("q8", {}).items()})
    model.load_state_dict(state)
    return model.eval(), ck["meta"]
