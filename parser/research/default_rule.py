"""How the default model is chosen: the ranking on the validation and selection splits, the
sign test that decides which models are the leader's equals, and ``train parser --rescore``.

`instruct2act train parser` calls :func:`choose_default` after every training run and
``--ensemble``; the model card's "Which model is the default" says why the rule is this one.
"""
from __future__ import annotations

import math
from pathlib import Path

from instruct2act.parser.errors import DataError
from instruct2act.parser.train import (embed_splits, exact_scores, frame_nll, load_jsonl, read_train_log,
                                       selection_score, write_train_log)


def rank_key(entry: dict) -> tuple[float, float]:
    """How well a logged model generalises: the mean of its validation and selection
    exact-plan accuracy (fit to the training families and reading phrasings no training row
    has, weighted alike), then the validation NLL of the gold plans (lower is better)."""
    fit = entry.get("val_exact_plan_accuracy", 0.0)
    general = entry.get("select_exact_plan_accuracy", fit)
    return (fit + general) / 2, -entry.get("val_nll", float("inf"))


def fit_key(entry: dict) -> tuple[float, float]:
    """The validation ranking: exact-plan accuracy, then the validation NLL of the gold plans."""
    return entry.get("val_exact_plan_accuracy", 0.0), -entry.get("val_nll", float("inf"))


SIGNIFICANCE = 0.05  # one-sided sign test on the rows two models disagree on


def beaten(leader: dict, other: dict) -> bool:
    """Whether ``leader`` is right on significantly more of the validation and selection rows
    than ``other`` (exact one-sided sign test on the rows exactly one of them gets right)."""
    a = leader.get("val_correct", "") + leader.get("select_correct", "")
    b = other.get("val_correct", "") + other.get("select_correct", "")
    if not a or len(a) != len(b):
        return rank_key(leader) > rank_key(other)  # no row scores to compare: the ranking decides
    wins = sum(x == "1" and y == "0" for x, y in zip(a, b))
    n = wins + sum(x == "0" and y == "1" for x, y in zip(a, b))
    p = sum(math.comb(n, k) for k in range(wins, n + 1)) / 2 ** n if n else 1.0
    return p < SIGNIFICANCE


def choose_default(log: dict, out: Path) -> str:
    """The default model of `instruct2act parse`; never the test or dev sets decide.

    Validation alone saturates near 100 % (it shares the training families) and cannot see
    a model trade fit there for generalisation, so the selection split (phrasings of a
    material no training row uses) counts as much: the leader is the best by
    :func:`rank_key`. The selection split's 600 rows separate models only so finely, so
    every model the leader does not beat significantly (:func:`beaten`) is its equal, and
    among those the best fit to validation (:func:`fit_key`) is the default. Where some
    logged models have a selection score, only those compete (``--rescore`` scores the others),
    and where some were trained without the near-twins of held-out items, only those."""
    from instruct2act.parser.model import weights_file

    # the log keeps the history of models no longer shipped: only those with weights here compete
    present = {k: v for k, v in log.items() if weights_file(k, out).exists()}
    log = present or log
    # models trained on near-twins of held-out test items (lexicon.yaml's NEAR_TWINS: all
    # before that rule, which logged no "near_twins") compete only where no other does
    log = {k: v for k, v in log.items() if v.get("near_twins") is False} or log
    scored = [k for k in log if "select_exact_plan_accuracy" in log[k]] or list(log)
    leader = max(scored, key=lambda k: rank_key(log[k]))
    equals = [k for k in scored if k == leader or not beaten(log[leader], log[k])]
    best = max(equals, key=lambda k: fit_key(log[k]))
    (out / "DEFAULT").write_text(best + "\n")
    e = log[best]
    sel = f", selection {e['select_exact_plan_accuracy']:.3f}" if "select_exact_plan_accuracy" in e else ""
    nll = f", val NLL {e['val_nll']:.4f}" if "val_nll" in e else ""
    ties = f"; not significantly below the leader {leader}: {', '.join(equals)}" if len(equals) > 1 else ""
    print(f"default model: {best} (exact-plan accuracy: validation {e['val_exact_plan_accuracy']:.3f}{sel}{nll}{ties})")
    return best


def rescore(args) -> int:
    """``--rescore [MODEL ...]``: score trained models on the validation and selection splits, log it."""
    from instruct2act.parser.embedder import Embedder
    from instruct2act.parser.model import load_checkpoint, model_names, top_layers, weights_file

    names = args.rescore or model_names(args.out)
    missing = [n for n in names if not weights_file(n, args.out).exists()]
    if missing or not names:
        raise DataError(f"no trained model {', '.join(missing) or 'at all'} in {args.out} (train it first)")
    log = read_train_log(args.out)
    rows = load_jsonl(args.data / "val.jsonl")[:args.limit]
    embedders: dict = {}
    for name in names:
        model, meta = load_checkpoint(weights_file(name, args.out))
        key = meta.get("embedder", "all-MiniLM-L6-v2")
        if key not in embedders:
            embedders[key] = Embedder(None if key == "all-MiniLM-L6-v2" else key)
        embedder = embedders[key]
        emb = embed_splits(embedder, {"val": rows}, top_layers(model), progress=False)["val"]
        val = exact_scores(model, emb, rows, "val", embedder)
        nll = frame_nll(model, emb, rows)
        entry = log.setdefault(name, {k: v for k, v in meta.items() if k != "partial"})
        entry.update({**val, **({"val_nll": round(nll, 5)} if nll is not None else {}),
                      **selection_score(model, embedder, args.data, args.limit)})
        entry.setdefault("params", model.n_params())
        sel = entry.get("select_exact_plan_accuracy")
        print(f"{name}: val exact {val['val_exact_plan_accuracy']:.3f}"
              + (f", selection exact {sel:.3f}" if sel is not None else "")
              + (f", val NLL {nll:.4f}" if nll is not None else ""), flush=True)
    write_train_log(args.out, log)
    choose_default(log, args.out)
    return 0
