"""The clause check: a chain said plainly is read clause by clause when the whole-sentence
reading holds fewer tasks than it has clauses.

The models read a short chain ("wipe the table then put the can on the tray") as one task
more often than a long one: in their generated training material few sentences of ten
words hold two tasks. Where the words split at a forward connective the models were trained
with ("then", "and then", "after that", "and"; never a test split's held-out one) into two or three
clauses, none after the first pointing back ("it", "that one", "too": the whole sentence is
needed there; "that" before a noun, as in "put that cup on the tray", only picks an object),
and the whole reading holds fewer tasks than that, each clause is parsed alone. If every
clause is then one sure task (confidence at least ``SURE``, an ensemble's members agreeing,
no slot left `?` but in the first clause, which has nothing before it to point to) and the
tasks make a chain of the grammar, that chain is the plan, in the grammar's own form
(:func:`~instruct2act.parser.grammar.canonical`: a pour and a put of the poured vessel are
one pour-then-put). Everything else keeps the whole reading.
"""
from __future__ import annotations

import re

from instruct2act.parser.grammar import MISSING, Frame, canonical, chain_ok, chain_steps
from instruct2act.parser.inference import plan_confidence

SURE = 0.9   # a clause read alone counts only when its least likely step is at least this likely

# "A, then B", "A and then B", "A. then B", "A then B", "A, and after that B", "A, after that B", "A and B"
# (a list, "the can on the tray and the apple in the bowl", has no clause a sure task alone)
SPLIT = re.compile(r"(?:\s*[,.;]\s*|\s+)(?:and\s+)?(?:then(?:\s+after\s+that)?|after\s+that)\s+|,?\s+and\s+", re.I)
CONDITION = re.compile(r"\b(before|after|once|until|while)\b", re.I)
BACKREF = re.compile(r"\b(it|its|them|they|there|one|ones|same|too|also|"
                     r"other|another|both|either|again|well|first)\b|" + CONDITION.pattern, re.I)
# a demonstrative points back unless a noun follows it ("that one", "put that on the tray", "pass me that";
# not "put that cup on the tray")
DEMONSTRATIVE = re.compile(r"\b(?:that|this|these|those)\b(?:\s+([a-z'-]+))?", re.I)
NOT_A_NOUN = frozenset("""one ones thing stuff a an the and or then now too as so if when of to for with
    from in into on onto over up down away back off out here there across through by at again
    please is was i you""".split())


def points_back(clause: str) -> bool:
    """Whether ``clause`` refers to something said before it (so it cannot be read alone)."""
    if BACKREF.search(clause):
        return True
    return any(not m.group(1) or m.group(1).lower() in NOT_A_NOUN for m in DEMONSTRATIVE.finditer(clause))


def split(text: str) -> list[str] | None:
    """The clauses of a chain said in order, or None when the words do not split cleanly."""
    parts = [p.strip(" ,.;!?") for p in SPLIT.split(text.strip())]
    if not 2 <= len(parts) <= 3 or any(len(p.split()) < 2 for p in parts):
        return None
    if any(points_back(p) for p in parts[1:]) or CONDITION.search(parts[0]):
        return None   # a clause pointing back, or a first clause said as a condition
    return parts


def wanted(text: str, whole) -> list[str] | None:
    """The clauses to read alone for ``text`` whose whole reading decoded to ``whole``."""
    parts = split(text)
    return parts if parts and len(whole.frames) < len(parts) else None


def _sure(d, first: bool) -> Frame | None:
    if len(d.frames) != 1 or not d.agree or plan_confidence(d) < SURE:
        return None
    f = d.frames[0]
    return None if MISSING in f.args.values() and not first else f


def combine(whole, parts: list) -> tuple[list[Frame], list[str], float] | None:
    """The chain of the clauses read alone (decoded ``parts``), or None to keep ``whole``."""
    frames = [_sure(d, i == 0) for i, d in enumerate(parts)]
    if None in frames:
        return None
    frames, _ = canonical(frames)   # "pour the bottle ..., then put the bottle on the tray": one template
    if len(frames) <= len(whole.frames) or not chain_ok(tuple(f.task for f in frames)):
        return None
    return frames, chain_steps(frames), min(plan_confidence(d) for d in parts)


def check(model, embedder, texts: list[str], decoded: list) -> list:
    """``decoded`` (the whole readings of ``texts``) with the clause check applied."""
    from instruct2act.parser.decode import Decoded
    from instruct2act.parser.model import collate, top_layers

    asks = [(i, p) for i, (t, d) in enumerate(zip(texts, decoded)) if (p := wanted(t, d))]
    if not asks:
        return decoded
    flat = [c for _, p in asks for c in p]
    E, toks = embedder.encode(flat, top=top_layers(model))
    parts = model.plans(collate(E, toks))
    out, k = list(decoded), 0
    for i, p in asks:
        got = combine(decoded[i], parts[k:k + len(p)])
        k += len(p)
        if got:
            frames, plan, conf = got
            out[i] = Decoded(frames, plan, [conf] * len(plan), conf, True)
    return out
