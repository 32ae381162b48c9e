"""The made-up-material options of `train parser` and `bench parser-generalisation`.

Each sets a share of the generated training rows (:func:`~instruct2act.parser.data.generate.generate_extra`)
that carry made-up words, a training recipe for reading unseen verbs and connectives (the
model card's "Made-up verbs in training"); the shipped splits never use them.
"""
from __future__ import annotations

import argparse

from instruct2act.parser.errors import DataError

# (flag, the generator's share it sets (a field of generate.Ctx), metavar, what it does)
MADE_UP_OPTIONS = [
    ("--pseudo-verbs", "pseudo", "P", "generated rows: this share of clauses have made-up verbs ('blorf the "
     "milk in the mug with the spoon'), so the parser learns to read an unseen verb through its sentence"),
    ("--pseudo-connectives", "pseudo_conn", "Q", "generated rows: this share of the chains said in order are "
     "joined by made-up connectives ('wipe the table, and skag blorf stir the tea'), so the parser reads "
     "an unseen joiner as 'then'"),
    ("--mid-politeness", "mid_polite", "M", "generated rows: this share of a chain's clauses carry politeness "
     "of their own ('wipe the table, and then when you can, stir the tea'), so a request goes on after "
     "'when you ...' or 'please'"),
    ("--pseudo-wrappers", "pseudo_wrap", "W", "generated rows: this share of requests are wrapped in made-up "
     "chatter ('blorf skag, so put the cup on the tray'), so words around a request that the parser does "
     "not know neither change it nor make it out of domain"),
    ("--structures", "struct", "S", "generated rows: this share are built with the structure material "
     "(a sentence before the request that names its object, afterthoughts that only describe an object, "
     "a second clause reusing the first one's verb, chains said in reverse with 'it' pointing back, lists "
     "of three), so the parser reads which words are a task and what 'it' points to"),
    ("--chains", "chains", "C", "generated rows: this share of the rows not built with the structure "
     "material are chains of two (65 %%) or three tasks, beyond the mix's own, so every template and "
     "phrasing also follows every other ('wipe the table and then put the can on the tray')"),
    ("--then-put", "then_put", "T", "generated rows: this share of the rows not built with the structure "
     "material are a task and then a put, place or set of another object ('pour the milk into the bowl "
     "and put the apple on the plate'), so a put after a task is read as a task of its own"),
    ("--then-put-no-pour", "then_put_np", "T", "generated rows: as --then-put, but never after a pour, "
     "whose own put says the same words ('pour X into Y then put it on Z' is one task): a wipe, stir, "
     "give or pick-and-place and then a put, place or set of another object"),
    ("--short-chains", "short", "S", "generated rows: this share of the rows not built with the structure "
     "material are chains of two (80 %%) or three tasks said tersely, each object 'the' and a common noun, "
     "no politeness or noise ('wipe the table then put the can on the tray'), so a short sentence can "
     "hold two tasks"),
    ("--contrast-pairs", "contrast", "P", "generated rows: this share of the rows not built with the structure "
     "material are drawn as minimal pairs, two rows alike but for what the second clause acts on: "
     "'pour X into Y then put it on Z' (one task) and '... then put the can on Z' (two); 'wipe the table "
     "then put the can on the tray' (two), '... then wipe the tray' (unsupported) and '... then hand me the "
     "tray' (two)"),
]


def _dest(flag: str) -> str:
    return flag[2:].replace("-", "_")


def add_made_up_options(ap: argparse.ArgumentParser) -> None:
    for flag, _, metavar, text in MADE_UP_OPTIONS:
        ap.add_argument(flag, type=float, default=0.0, metavar=metavar, help=text + " (default 0)")


def made_up_record(args) -> dict[str, float]:
    """The made-up-material shares by option name (``pseudo_verbs`` ...), for logs and reports."""
    return {_dest(flag): getattr(args, _dest(flag)) for flag, *_ in MADE_UP_OPTIONS}


def made_up_shares(args) -> dict[str, float]:
    """The made-up-material shares as the generator takes them (``pseudo=...``)."""
    return {key: getattr(args, _dest(flag)) for flag, key, *_ in MADE_UP_OPTIONS}


def check_shares(args) -> list[tuple[str, float]]:
    """The made-up-material options (``--pseudo-verbs`` ...) as (flag, share), each checked to be 0..1."""
    shares = [(flag, getattr(args, _dest(flag))) for flag, *_ in MADE_UP_OPTIONS]
    for flag, share in shares:
        if not 0 <= share <= 1:
            raise DataError(f"{flag} is a share, 0 to 1 (got {share})")
    return shares
