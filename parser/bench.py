"""`instruct2act bench parser [--json OUT]`: the paper's comparison table, on the test split and the dev set.

For every trained model in parser/weights: step accuracy (every step string right, position
by position), exact-plan accuracy (the whole plan right, or correctly unsupported),
weighted F1 and weighted recall over the sub-action classes per position (``none`` where
one plan is shorter), parameters and training time; plus the default model's parse
latency after load and its start-up time to the first plan, and its confusion matrix.
For every model, how the ``uncertain`` flag of `instruct2act parse` covers its wrong plans
(``uncertain_rate``, ``errors_flagged``, ``exact_when_confident``).
The test split's exact-plan accuracy is also given per hold-out group: rows phrased with a
verb family or a connective that the training material never uses, and rows with neither.
"""
from __future__ import annotations

import argparse
import functools
import json
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from instruct2act.parser.train import DATA, WEIGHTS, load_jsonl, read_train_log

# The outside dev set: the workplace's shared copy beside the checkout, else the verbatim
# copy in tests/data (so any checkout has it).
_REPO = Path(__file__).resolve().parents[1]
DEV_CANDIDATES = (_REPO.parent / "shared" / "data" / "parser_dev.jsonl",
                  _REPO / "tests" / "data" / "parser_dev.jsonl")
LABELS = ("reach", "grasp", "lift", "move", "tilt", "place", "release", "give", "wipe", "stir",
          "retract", "none")


def dev_set_path() -> Path:
    """The outside development set (``$I2A_DEV_SET`` overrides)."""
    import os
    if os.environ.get("I2A_DEV_SET"):
        return Path(os.environ["I2A_DEV_SET"])
    for p in DEV_CANDIDATES:
        if p.exists():
            return p
    return DEV_CANDIDATES[-1]


def aligned(gold: list[str], pred: list[str]) -> tuple[list[str], list[str], list[str], list[str]]:
    """Gold/pred step strings and action labels position by position (empty plan = one ``none``)."""
    n = max(len(gold), len(pred), 1)
    g = gold + ["none"] * (n - len(gold))
    p = pred + ["none"] * (n - len(pred))
    act = lambda s: s.split("(")[0]  # noqa: E731
    return g, p, [act(s) for s in g], [act(s) for s in p]


def metrics(gold_plans: list[list[str]], pred_plans: list[list[str]]) -> dict:
    steps_ok = steps = exact = 0
    ga, pa = [], []
    for g, p in zip(gold_plans, pred_plans):
        exact += g == p
        gs, ps, gl, pl = aligned(g, p)
        steps += len(gs)
        steps_ok += sum(a == b for a, b in zip(gs, ps))
        ga += gl
        pa += pl
    f1 = rec = 0.0
    for lab in set(ga):
        tp = sum(1 for a, b in zip(ga, pa) if a == lab and b == lab)
        sup = ga.count(lab)
        npred = pa.count(lab)
        r = tp / sup
        pr = tp / npred if npred else 0.0
        f1 += sup * (2 * pr * r / (pr + r) if pr + r else 0.0)
        rec += sup * r
    n = len(ga)
    return {"step_accuracy": steps_ok / steps, "exact_plan_accuracy": exact / len(gold_plans),
            "weighted_f1": f1 / n, "weighted_recall": rec / n, "n": len(gold_plans)}


def confusion(gold_plans, pred_plans) -> np.ndarray:
    idx = {lab: i for i, lab in enumerate(LABELS)}
    m = np.zeros((len(LABELS), len(LABELS)), int)
    for g, p in zip(gold_plans, pred_plans):
        _, _, gl, pl = aligned(g, p)
        for a, b in zip(gl, pl):
            m[idx[a], idx[b]] += 1
    return m


def plot_confusion(mats: dict[str, np.ndarray], path: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(mats), figsize=(6.5 * len(mats), 6))
    axes = np.atleast_1d(axes)
    for ax, (name, m) in zip(axes, mats.items()):
        norm = m / np.maximum(m.sum(1, keepdims=True), 1)
        ax.imshow(norm, cmap="Blues", vmin=0, vmax=1)
        ax.set_xticks(range(len(LABELS)), LABELS, rotation=60, fontsize=8)
        ax.set_yticks(range(len(LABELS)), LABELS, fontsize=8)
        for i in range(len(LABELS)):
            for j in range(len(LABELS)):
                if m[i, j]:
                    ax.text(j, i, m[i, j], ha="center", va="center", fontsize=6,
                            color="white" if norm[i, j] > 0.5 else "black")
        ax.set(xlabel="predicted", ylabel="true", title=f"{title}: {name}")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


HOLDOUT_GROUPS = ("held-out verb and connective", "held-out verb", "held-out connective", "neither held out")


def holdout_group(row: dict, held: tuple[frozenset, frozenset]) -> str:
    """Which of HOLDOUT_GROUPS a generated row falls in, from its ``family`` tag
    ("verb|verb|connective/politeness", a clause of a pour being "verb+verb") and
    ``held`` = :func:`held_out_names`."""
    held_verbs, held_links = held
    parts = re.split(r"[|+]", row.get("family", "").split("/")[0])
    verb = any(p in held_verbs for p in parts)
    link = any(p in held_links for p in parts)
    return HOLDOUT_GROUPS[0 if verb and link else 1 if verb else 2 if link else 3]


@functools.lru_cache(maxsize=1)
def held_out_names() -> tuple[frozenset, frozenset]:
    """(verb family names, connective names) that lexicon.yaml keeps out of training."""
    from instruct2act.parser.data.generate import _LEX

    verbs, links = set(), set()
    for key, value in _LEX.items():
        if key.startswith(("FAMILIES", "PUT_AFTER")):
            for fam in (value if isinstance(value, list) else [f for fs in value.values() for f in fs]):
                if fam[1]:
                    verbs.add(fam[0])
        elif key.startswith("CONNECT"):
            links.update(c[0] for c in value if c[1])
    return frozenset(verbs), frozenset(links)


def group_metrics(rows: list[dict], preds: list[list[str]]) -> dict:
    """Exact-plan accuracy and row count per hold-out group."""
    groups = [holdout_group(r, held_out_names()) for r in rows]
    out = {}
    for g in HOLDOUT_GROUPS:
        idx = [i for i, h in enumerate(groups) if h == g]
        out[g] = {"rows": len(idx), "exact_plan_accuracy":
                  (sum(rows[i]["plan"] == preds[i] for i in idx) / len(idx)) if idx else None}
    return out


ERROR_KINDS = ("refused a supported request", "acted on an unsupported one", "a task dropped", "a task added",
               "tasks in the wrong order", "a wrong task", "'?' where the object is named",
               "an object where '?' was due", "a wrong object")


def error_kind(gold: list[str], pred: list[str]) -> str | None:
    """What is wrong with a predicted plan, as one of ERROR_KINDS (None when it is right): the
    structure first (refused, dropped, added, reordered, another task), then the slots."""
    from instruct2act.parser.grammar import plan_to_frames

    if gold == pred:
        return None
    if not pred or not gold:
        return ERROR_KINDS[0 if gold else 1]
    g, p = plan_to_frames(gold), plan_to_frames(pred)
    if len(p) != len(g):
        return ERROR_KINDS[2 if len(p) < len(g) else 3]
    gt, pt = [f.task for f in g], [f.task for f in p]
    if gt != pt:
        return ERROR_KINDS[4 if sorted(gt) == sorted(pt) else 5]
    for fg, fp in zip(g, p):
        for slot, value in fg.args.items():
            if fp.args.get(slot) != value:
                if fp.args.get(slot) == "?":
                    return ERROR_KINDS[6]
                if value == "?":
                    return ERROR_KINDS[7]
    return ERROR_KINDS[8]


def error_table(rows: list[dict], preds: list[list[str]]) -> dict[str, dict[str, int]]:
    """Wrong plans counted by kind (:func:`error_kind`) and the row's category."""
    out: dict[str, dict[str, int]] = {}
    for r, pred in zip(rows, preds):
        kind = error_kind([] if r["unsupported"] else r["plan"], pred)
        if kind:
            cats = out.setdefault(kind, {})
            cats[r["category"]] = cats.get(r["category"], 0) + 1
    return out


def evaluate(model, embedded, rows, flags: list | None = None, embedder=None) -> list[list[str]]:
    """The model's plans for ``rows``; with ``flags``, also appends whether each plan is one
    `instruct2act parse` marks uncertain. With ``embedder``, the clause check runs as in
    `instruct2act parse` (:mod:`instruct2act.parser.clauses`)."""
    from instruct2act.parser.clauses import check
    from instruct2act.parser.inference import is_uncertain, precheck
    from instruct2act.parser.mentions import review
    from instruct2act.parser.model import collate

    E, toks = embedded
    preds = []
    for b in range(0, len(rows), 128):
        idx = list(range(b, min(b + 128, len(rows))))
        decoded = model.plans(collate(E, toks, idx))
        if embedder is not None:
            decoded = check(model, embedder, [rows[i]["instruction"] for i in idx], decoded)
        for i, d in zip(idx, decoded):
            # the same input checks and review as `instruct2act parse`
            refused = precheck(rows[i]["instruction"]) is not None
            plan, doubtful, _ = review(rows[i]["instruction"], d)
            preds.append([] if refused else plan)
            if flags is not None:
                flags.append(not refused and plan == d.plan and (doubtful or is_uncertain(d)))
    return preds


def flag_metrics(gold_plans: list[list[str]], pred_plans: list[list[str]], uncertain: list[bool]) -> dict:
    """How well the uncertain flag (the executive asks before acting) covers the wrong plans."""
    wrong = [g != p for g, p in zip(gold_plans, pred_plans)]
    sure = [not u for u in uncertain]
    return {"uncertain_rate": sum(uncertain) / len(uncertain),
            "errors_flagged": (sum(w and u for w, u in zip(wrong, uncertain)) / sum(wrong)) if any(wrong) else None,
            "exact_when_confident": (sum(not w and c for w, c in zip(wrong, sure)) / sum(sure)) if any(sure) else None}


def timing(model_name: str, weights: Path, texts: list[str], half: bool = True) -> dict:
    """Median parse latency after load (one instruction at a time, with the parser's default
    threads and with one) and start-up to first plan (`instruct2act parse`, its defaults)."""
    from instruct2act.parser.inference import DEFAULT_THREADS, Parser

    from instruct2act.parser.model import weights_file

    path = weights_file(model_name, weights)
    out: dict = {"threads": DEFAULT_THREADS}
    for threads in sorted({1, DEFAULT_THREADS}):
        p = Parser(path, threads=threads, half=half)
        p.parse(texts[0])
        lat = []
        for t in texts:
            t0 = time.perf_counter()
            p.parse(t)
            lat.append((time.perf_counter() - t0) * 1000)
        # on a one-core machine the one run gives both figures
        for suffix in [x for x, ok in (("_1_thread", threads == 1), ("", threads == DEFAULT_THREADS)) if ok]:
            out[f"latency_ms_median{suffix}"] = statistics.median(lat)
            out[f"latency_ms_p95{suffix}"] = float(np.percentile(lat, 95))
    starts = []
    for _ in range(3):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "instruct2act.executive.cli", "parse", texts[0],
                        "--model", str(path)], check=True, capture_output=True)
        starts.append(time.perf_counter() - t0)
    return {**out, "startup_s_median": statistics.median(starts)}


def main(argv: list[str], prog: str) -> int:
    ap = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0])
    ap.add_argument("--json", metavar="OUT", help="also write the figures as JSON to OUT")
    ap.add_argument("--weights", type=Path, default=WEIGHTS, help="folder with the trained models")
    ap.add_argument("--models", nargs="+", help="models to compare (default: all in --weights)")
    ap.add_argument("--data", type=Path, default=DATA, help="folder with test.jsonl")
    ap.add_argument("--dev", type=Path, default=None, help="the outside dev set (parser_dev.jsonl)")
    ap.add_argument("--out", type=Path, default=Path("runs/bench-parser"), help="folder for the PNG")
    ap.add_argument("--limit", type=int, default=None, help="first N rows of each set (smoke runs)")
    ap.add_argument("--no-timing", action="store_true", help="skip the latency and start-up figures")
    ap.add_argument("--no-clause-check", action="store_true",
                    help="score the models' whole-sentence readings alone, without the clause check "
                    "that `instruct2act parse` applies to every model (instruct2act.parser.clauses)")
    ap.add_argument("--fp32", action="store_true",
                    help="run the networks and the embedder with fp32 weight matrices, as trained, instead of "
                    "the fp16 matrices `instruct2act parse` uses (parser.model.HalfLinear)")
    ap.add_argument("--threads", type=int, default=2)
    args = ap.parse_args(argv)

    import torch

    from instruct2act.parser.embedder import Embedder, encode_cached
    from instruct2act.parser.errors import InputError
    from instruct2act.parser.inference import default_model
    from instruct2act.parser.model import (half_weights, load_checkpoint, model_names, top_layers, train_seconds,
                                           weights_file)

    torch.set_num_threads(args.threads)
    names = args.models or model_names(args.weights)
    if not names:
        raise InputError(f"no trained models in {args.weights} (train them: instruct2act train parser)")
    dev = args.dev or dev_set_path()
    sets = {"test": load_jsonl(args.data / "test.jsonl"), "dev": load_jsonl(dev)}
    if args.limit:
        sets = {k: v[:args.limit] for k, v in sets.items()}
    log = read_train_log(args.weights)
    embedders: dict[str, Embedder] = {}
    result = {"test_set": str(args.data / "test.jsonl"), "dev_set": str(dev), "models": {}, "dev": {},
              "clause_check": not args.no_clause_check, "weights": "fp32" if args.fp32 else "fp16"}
    preds_all: dict[str, dict[str, list]] = {}
    for name in names:
        path = weights_file(name, args.weights)
        if not path.exists():
            raise InputError(f"no weights {path} (available: {', '.join(model_names(args.weights))})")
        model, meta = load_checkpoint(path)
        n_params = model.n_params()   # HalfLinear's matrices are no longer parameters
        if not args.fp32:   # every model as `instruct2act parse` runs it
            half_weights(model)
        emb_name = meta.get("embedder")
        if emb_name not in embedders:
            embedders[emb_name] = Embedder(None if emb_name == "all-MiniLM-L6-v2" else emb_name,
                                           fast=not args.fp32, half=not args.fp32)
        e = embedders[emb_name]
        preds_all[name] = {}
        for split, rows in sets.items():
            emb = encode_cached(e, [r["instruction"] for r in rows], tag=f"bench-{split}", top=top_layers(model))
            flags: list[bool] = []
            preds = evaluate(model, emb, rows, flags, embedder=None if args.no_clause_check else e)
            preds_all[name][split] = preds
            m = metrics([r["plan"] for r in rows], preds)
            m.update(flag_metrics([r["plan"] for r in rows], preds, flags))
            # a model continued from another (--init) counts that one's training too
            logged = {**log.get(name, {}), **meta}
            m.update(params=n_params, train_s=train_seconds(logged) if "train_s" in logged else None)
            if split == "test":
                m["holdout_groups"] = group_metrics(rows, preds)
            result["models" if split == "test" else "dev"][name] = m
    best = default_model() if default_model() in names else names[-1]
    args.out.mkdir(parents=True, exist_ok=True)
    png = args.out / "confusion_matrix.png"
    plot_confusion({f"{best} on {k}": confusion([r["plan"] for r in rows], preds_all[best][k])
                    for k, rows in sets.items()}, png, "sub-actions")
    result["confusion_png"] = str(png)
    result["default_model"] = best
    result["errors"] = {k: error_table(rows, preds_all[best][k]) for k, rows in sets.items()}
    if not args.no_timing:
        result["timing"] = timing(best, args.weights, [r["instruction"] for r in sets["test"][:100]],
                                  half=not args.fp32)
    # the table
    w = max([20] + [len(n) + 2 for n in names])  # names as long as "i2a_frames_ft_pv2_ens" keep a gap
    hdr = f"{'model':<{w}}{'set':<6}{'step acc':>9}{'exact':>8}{'w. F1':>8}{'w. recall':>10}{'params':>9}{'train':>8}"
    print(f"weight matrices: {result['weights']}" + ("" if args.fp32 else " (as `instruct2act parse` runs them; "
                                                            "--fp32: as trained)"))
    print(hdr)
    print("-" * len(hdr))
    for split, key in (("test", "models"), ("dev", "dev")):
        for name in names:
            m = result[key][name]
            ts = f"{m['train_s']:.0f} s" if m.get("train_s") is not None else "-"
            print(f"{name:<{w}}{split:<6}{100 * m['step_accuracy']:>8.1f}%{100 * m['exact_plan_accuracy']:>7.1f}%"
                  f"{100 * m['weighted_f1']:>7.1f}%{100 * m['weighted_recall']:>9.1f}%"
                  f"{m['params'] / 1e6:>8.2f}M{ts:>8}")
    print("\ntest split, exact plans per hold-out group (phrasings the training material never uses):")
    groups = result["models"][names[0]]["holdout_groups"]
    print(f"{'model':<{w}}" + "".join(f"{g} ({groups[g]['rows']})".rjust(len(g) + 8) for g in HOLDOUT_GROUPS))
    for name in names:
        gm = result["models"][name]["holdout_groups"]
        print(f"{name:<{w}}" + "".join(("-" if gm[g]["exact_plan_accuracy"] is None else
                                        f"{100 * gm[g]['exact_plan_accuracy']:.1f}%").rjust(len(g) + 8)
                                       for g in HOLDOUT_GROUPS))
    print(f"\nthe uncertain flag on the {best} plans (the executive confirms those before acting):")
    for split, key in (("test", "models"), ("dev", "dev")):
        m = result[key][best]
        caught = "-" if m["errors_flagged"] is None else f"{100 * m['errors_flagged']:.0f} %"
        sure = "-" if m["exact_when_confident"] is None else f"{100 * m['exact_when_confident']:.1f} %"
        print(f"  {split}: {100 * m['uncertain_rate']:.1f} % of plans flagged, {caught} of the wrong plans among "
              f"them; exact among the unflagged {sure}")
    print(f"\nthe {best} model's wrong plans by kind (and the rows' categories):")
    for split, table in result["errors"].items():
        total = sum(n for cats in table.values() for n in cats.values())
        print(f"  {split}: {total} wrong of {len(sets[split])}")
        for kind in ERROR_KINDS:
            if kind in table:
                cats = ", ".join(f"{c} {n}" for c, n in sorted(table[kind].items(), key=lambda x: -x[1]))
                print(f"    {kind:<32}{sum(table[kind].values()):>4}   {cats}")
    if "timing" in result:
        t = result["timing"]
        print(f"\n{best}: parse latency median {t['latency_ms_median']:.1f} ms (p95 {t['latency_ms_p95']:.1f} ms)"
              f" on {t['threads']} threads, {t['latency_ms_median_1_thread']:.1f} ms (p95"
              f" {t['latency_ms_p95_1_thread']:.1f} ms) on one; start-up to first plan {t['startup_s_median']:.2f} s")
    print(f"confusion matrix: {png}")
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps(result, indent=1))
    return 0
