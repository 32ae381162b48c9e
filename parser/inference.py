"""Load the shipped parser once, then turn instructions into plans.

    from instruct2act.parser.inference import Parser
    p = Parser()                       # default weights (parser/weights/DEFAULT) and embedder
    r = p.parse("put the can in the box")
    r.plan, r.unsupported, r.uncertain, r.step_confidence

A plan is ``uncertain`` when one of its steps is less likely than the threshold or, for an
ensemble, when its members decoded alone give different plans (``members_agree`` False),
or when no word of the instruction names one of its objects (:mod:`instruct2act.parser.mentions`;
where the words also name a thing the robot does not know, "hand me the stapler", the plan is
empty, ``unsupported``, with a ``reason``); the executive asks the person to confirm an
uncertain plan instead of guessing. A chain said
plainly whose whole reading holds fewer tasks than its clauses is read clause by clause
(:mod:`instruct2act.parser.clauses`; ``clause_check=False`` turns that off).
The networks and the embedder run with their weight matrices in fp16 (sums in fp32,
:class:`~instruct2act.parser.model.HalfLinear`), which halves what a parse reads from
memory; ``half=False`` runs them in fp32 as trained.

Input the models cannot read is answered before they run: no words (punctuation only)
and non-Latin script are ``unsupported`` with a ``reason``; text longer than the
embedder's window is ``unsupported`` with the reason "too long"; empty text is an
:class:`InputError` (exit code 2).
"""
from __future__ import annotations

import os
import re
import time
import unicodedata
from dataclasses import dataclass, field
from pathlib import Path

from instruct2act.parser.errors import InputError

WEIGHTS = Path(__file__).resolve().parent / "weights"
UNCERTAIN_BELOW = 0.5   # a step less likely than this marks the plan uncertain


@dataclass
class ParseResult:
    instruction: str
    plan: list[str]
    unsupported: bool
    uncertain: bool = False
    confidence: float = 1.0
    step_confidence: list[float] = field(default_factory=list)
    reason: str | None = None
    members_agree: bool = True   # an ensemble's members, each alone, give this plan
    latency_ms: float = 0.0

    def to_json(self) -> dict:
        d = {"instruction": self.instruction, "plan": self.plan, "unsupported": self.unsupported,
             "uncertain": self.uncertain, "confidence": round(self.confidence, 4),
             "step_confidence": [round(c, 4) for c in self.step_confidence],
             "members_agree": self.members_agree,
             "latency_ms": round(self.latency_ms, 2)}
        if self.reason:
            d["reason"] = self.reason
        return d


def default_model() -> str:
    f = WEIGHTS / "DEFAULT"
    return f.read_text().strip() if f.exists() else "instruct2act"


def plan_confidence(d) -> float:
    """A decoded plan's confidence: its least likely step (the whole plan's for the empty one)."""
    return min(d.step_confidence) if d.step_confidence else float(d.confidence)


def is_uncertain(d, threshold: float = UNCERTAIN_BELOW) -> bool:
    """Whether the executive should confirm a decoded plan before acting on it."""
    return plan_confidence(d) < threshold or not d.agree


def precheck(text: str) -> str | None:
    """Why ``text`` cannot be an instruction (or None): no words, or not in Latin script."""
    letters = [c for c in text if c.isalpha()]
    if not letters:
        return "no words in the instruction"
    latin = sum(1 for c in letters if "LATIN" in unicodedata.name(c, ""))
    if latin < 0.8 * len(letters):
        return "not English (non-Latin script)"
    return None


# The networks are small: a second core cuts a parse by about a third (the default
# ensemble: 30 -> 20 ms median on two cores), more cores add little.
DEFAULT_THREADS = max(1, min(2, os.cpu_count() or 1))


class Parser:
    """The embedder plus one trained model; ``parse`` / ``parse_many`` give :class:`ParseResult`."""

    def __init__(self, model: str | Path | None = None, embedder: str | None = None,
                 threads: int | None = None, threshold: float = UNCERTAIN_BELOW, clause_check: bool = True,
                 half: bool = True):
        import torch

        from instruct2act.parser.embedder import DEFAULT, Embedder, EmbedderError
        from instruct2act.parser.model import (half_weights, load_checkpoint, model_name, model_names, top_layers,
                                               weights_file)

        path = weights_file(model or default_model(), WEIGHTS)
        if not path.exists():
            names = model_names(WEIGHTS)
            raise InputError(f"no parser weights {path} (available: {', '.join(names) or 'none'}; "
                             "train them with: instruct2act train parser)")
        torch.set_num_threads(threads or DEFAULT_THREADS)
        self.model, self.meta = load_checkpoint(path)
        self.top = top_layers(self.model)  # embedder layers the model fine-tuned and runs itself
        self.name = model_name(path)
        if half:  # fp16 weight matrices: the parse reads half the bytes (model.HalfLinear)
            half_weights(self.model)
        self.embedder = Embedder(embedder, fast=True, half=half)
        trained = self.meta.get("embedder", DEFAULT)
        if self.embedder.name != trained:
            raise EmbedderError(f"weights {path.name} were trained with embedder {trained!r}, not "
                                f"{self.embedder.name!r}; train matching weights with: instruct2act "
                                f"train parser --embedder {embedder} --out DIR")
        self.threshold = threshold
        self.clause_check = clause_check  # see instruct2act.parser.clauses

    def parse(self, text: str) -> ParseResult:
        return self.parse_many([text])[0]

    def parse_many(self, texts: list[str], batch_size: int = 64) -> list[ParseResult]:
        """Plans for many instructions; embeds and runs the model in batches, keeps the order."""
        from instruct2act.parser.clauses import check
        from instruct2act.parser.mentions import review
        from instruct2act.parser.model import collate

        out: list[ParseResult | None] = [None] * len(texts)
        todo = []
        for i, raw in enumerate(texts):
            text = re.sub(r"\s+", " ", raw).strip()
            if not text:
                raise InputError(f"instruction {i + 1} is empty (give an English instruction)")
            why = precheck(text)
            if why is None and self.embedder.n_tokens(text) > self.embedder.window:
                why = (f"too long: {self.embedder.n_tokens(text)} word pieces, the embedder reads at "
                       f"most {self.embedder.window}")
            if why:
                out[i] = ParseResult(raw, [], True, reason=why)
            else:
                todo.append(i)
        for b in range(0, len(todo), batch_size):
            idx = todo[b:b + batch_size]
            t0 = time.perf_counter()
            E, toks = self.embedder.encode([texts[i] for i in idx], batch_size=batch_size, top=self.top)
            decoded = self.model.plans(collate(E, toks))
            if self.clause_check:
                decoded = check(self.model, self.embedder, [texts[i] for i in idx], decoded)
            for i, d in zip(idx, decoded):
                plan, doubtful, why = review(texts[i], d)   # every object named (instruct2act.parser.mentions)
                kept = plan == d.plan
                out[i] = ParseResult(texts[i], plan, not plan, confidence=plan_confidence(d),
                                     step_confidence=d.step_confidence if kept else [],
                                     uncertain=kept and (doubtful or is_uncertain(d, self.threshold)),
                                     members_agree=d.agree, reason=why or (None if plan else "outside the robot's skills"))
            ms = (time.perf_counter() - t0) * 1000 / len(idx)
            for i in idx:
                out[i].latency_ms = ms
        return out  # type: ignore[return-value]
