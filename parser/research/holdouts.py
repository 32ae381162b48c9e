"""Hold-out splits for `instruct2act bench parser-generalisation`: choosing designs by how they
generalise, from training material alone, never touching the test split.

Built from :mod:`instruct2act.parser.data.generate` (its material and sampler); nothing here
changes what that module generates for the shipped splits or for `train parser`'s extra rows.
"""
from __future__ import annotations

import random
import re

from instruct2act.parser.data.generate import (CONNECT3_B, CONNECTIVES_B, FAMILIES_B, FAMILIES_S, PUT_AFTER_B, Ctx,
                                               chain, draw_new, generate_extra, sample, sentence_key, single,
                                               split_sentences)

# names of the broader training-only verb frames and connectives (the generalisation split)
BROAD_NAMES = ({n for fams in FAMILIES_B.values() for n, *_ in fams} | {n for n, *_ in PUT_AFTER_B}
               | {c[0] for c in CONNECTIVES_B} | {c[0] for c in CONNECT3_B} | {"polite_ger"})


SELECTION_NAMES = frozenset(n for fams in FAMILIES_S.values() for n, *_ in fams)


def uses_broad(row: dict) -> bool:
    """Whether a generated row was built with a broader training-only verb frame or connective."""
    return any(p in BROAD_NAMES for p in re.split(r"[|/+]", row["family"]))


def _verb_only(row: dict, names) -> bool:
    """Whether a row is a single template phrased with one of the families ``names``, with no connective."""
    head = row["family"].split("/")[0]
    return "|" not in head and "+" not in head and head in names


def unseen_verb_only(row: dict) -> bool:
    """Whether a generalisation row's one unseen item is a verb frame: a single template
    phrased with a broader training-only family, with no connective."""
    return _verb_only(row, BROAD_NAMES)


def selection_verb_only(row: dict) -> bool:
    """Whether a selection row's one unseen item is a verb frame (a single template phrased
    with a selection family, no connective)."""
    return _verb_only(row, SELECTION_NAMES)


# One development family per template whose verbs no other development family uses as its
# main verb (clean has none): the verb hold-out split leaves them out of training.
VERB_HOLDOUT = {"pick_up": "lift", "pick_place": "drop", "pour": "tip", "stir": "mix", "give": "fetch"}


def _without(rows: list[dict], names) -> list[dict]:
    """``rows`` less those whose family (verb frames, connective) names any of ``names``."""
    names = set(names)
    return [r for r in rows if not set(re.split(r"[|/+]", r["family"])) & names]


def without_verb_holdout(rows: list[dict]) -> list[dict]:
    """``rows`` (e.g. the train split) less those phrased with a :data:`VERB_HOLDOUT` family."""
    return _without(rows, VERB_HOLDOUT.values())


def generate_verb_holdout(n_train: int, n_eval: int, seed: int = 0, **made_up: float) -> tuple[list[dict], list[dict]]:
    """A split that measures reading an unseen verb, never touching the test split:
    ``n_train`` rows of the development material without the :data:`VERB_HOLDOUT` families
    (train beside :func:`without_verb_holdout` of the train split), and ``n_eval``
    single-template rows phrased with them ("raise the mug", "toss the can in the box",
    "mix the tea in the cup", "fetch the plate for the nurse")."""
    held_names = frozenset(VERB_HOLDOUT.values())
    seen = split_sentences(seed)
    ctx = Ctx(random.Random(seed + 3000), False, exclude=held_names, **made_up)
    train = draw_new(n_train, lambda: sample(ctx), seen, "vtrain", "extra", digits=5)
    ev = Ctx(random.Random(seed + 4000), False, only=held_names)
    tasks = list(VERB_HOLDOUT)
    held = draw_new(n_eval, lambda: single(ev, ev.rng.choice(tasks)), seen, "verb", "verb_holdout",
                     keep=lambda row: row["family"].split("/")[0] in held_names)
    return train, held


# Development connectives that join clauses in their spoken order with words no other
# development connective uses ("followed by", "and after that", "and finally"; "and after
# that" stays in training as a link of pour-then-put): the connective hold-out split
# leaves them out of training.
CONNECTIVE_HOLDOUT = ("followedby", "afterthat", "afterthat3", "first3")


def without_connective_holdout(rows: list[dict]) -> list[dict]:
    """``rows`` less those joined by a :data:`CONNECTIVE_HOLDOUT` connective."""
    return _without(rows, CONNECTIVE_HOLDOUT)


def generate_connective_holdout(n_train: int, n_eval: int, seed: int = 0, **made_up: float) -> tuple[list[dict], list[dict]]:
    """A split that measures reading an unseen connective, never touching the test split:
    ``n_train`` rows of the development material without the :data:`CONNECTIVE_HOLDOUT`
    connectives (train beside :func:`without_connective_holdout` of the train split), and
    ``n_eval`` chains of two and three joined by them ("A, followed by B", "first A, then B,
    and finally C")."""
    held = frozenset(CONNECTIVE_HOLDOUT)
    seen = split_sentences(seed)
    ctx = Ctx(random.Random(seed + 5000), False, exclude=held, **made_up)
    train = draw_new(n_train, lambda: sample(ctx), seen, "ctrain", "extra", digits=5)
    ev = Ctx(random.Random(seed + 6000), False, only=held)
    rows = draw_new(n_eval, lambda: chain(ev, ev.rng.choice((2, 2, 3))), seen, "conn", "connective_holdout",
                     keep=lambda row: row["family"].split("/")[0].split("|")[-1] in held)
    return train, rows


def generate_generalisation(n_train: int, n_eval: int, seed: int = 0, **made_up: float) -> tuple[list[dict], list[dict]]:
    """A split for choosing designs by how they generalise, never touching the test split:
    ``n_train`` rows of the development material alone (beside the train split) and ``n_eval``
    rows that each use a broader training-only verb frame or connective, which those never
    contain. None equals a row of the three shipped splits or of each other."""
    train = generate_extra(n_train, seed=seed, broad=False, **made_up)
    seen = split_sentences(seed) | {sentence_key(r) for r in train}
    ctx = Ctx(random.Random(seed + 2000), False, broad=True)
    held = draw_new(n_eval, lambda: sample(ctx), seen, "gen", "generalisation", keep=uses_broad)
    return train, held
