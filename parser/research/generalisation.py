"""`instruct2act bench parser-generalisation`: choose parser designs by how they generalise.

The validation split is drawn from the same phrasing families as training, so every
good model scores 98-100 % on it and it cannot rank designs; the test split measures
generalisation but is for reporting only. This benchmark builds a third, honest yardstick
from training material alone (:func:`~instruct2act.parser.research.holdouts.generate_generalisation`):
each architecture trains on the train split plus N generated rows of the development
material, and is scored on rows that each use a verb frame or connective of the broader
training-only material, which none of its training rows contain. Same training as
`instruct2act train parser` (Adam, early stopping on the validation loss, bf16 where the processor has it), a fixed
seed; the trained networks are not kept. The rows whose only unseen item is one verb frame
(a single template, no unseen connective) are scored apart: they are the benchmark's
measure of reading an unseen verb, the test split's commonest held-out item.

``--split verbs`` scores that alone, harder: one development verb family per template is
left out of training and validation (:data:`~instruct2act.parser.research.holdouts.VERB_HOLDOUT`),
and the scored rows are phrased with those verbs ("raise the mug", "tip the bottle into the
glass", "mix the tea in the cup").

``--split connectives`` does the same for connectives: the development connectives of
:data:`~instruct2act.parser.research.holdouts.CONNECTIVE_HOLDOUT` ("followed by", "and after
that", "and finally") are left out of training and validation, and the scored rows are
chains joined by them.

``--split select`` trains on everything `instruct2act train parser` may use (the
development and broader material, beside the train split) and scores the selection split
(``parser/data/select.jsonl``: phrasings of a material no training row uses, the split
that chooses the default model), so a training recipe is judged where the default is.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from instruct2act.parser.errors import DataError
from instruct2act.parser.research.made_up import add_made_up_options, check_shares, made_up_record, made_up_shares
from instruct2act.parser.train import DATA, FRAME_NETS, FT_LAYERS, FT_LR, LR, embed_splits, fit, ft_config, load_jsonl

ARCH_CHOICES = ("i2a_frames", "i2a_frames_ft", "i2a_grounded", "instruct2act", "bilstm_mha", "bilstm", "lstm")


def main(argv: list[str], prog: str) -> int:
    ap = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0].split(": ", 1)[1])
    ap.add_argument("--arch", nargs="+", default=["i2a_frames", "i2a_frames_ft"], choices=ARCH_CHOICES,
                    help="architectures to compare (default: i2a_frames i2a_frames_ft); with two or more "
                         "frame networks their ensemble is scored too")
    ap.add_argument("--split", choices=("broad", "verbs", "connectives", "select"), default="broad",
                    help="broad: score rows phrased with the broader training-only verb frames and "
                         "connectives; verbs: train without one verb family of each template and "
                         "score rows phrased with those; connectives: train without four forward "
                         "connectives and score chains joined by them; select: train on all the "
                         "training material and score the selection split (default broad)")
    ap.add_argument("--extra", type=int, default=12000, help="generated development-material rows beside the train split")
    ap.add_argument("--eval", type=int, default=800, help="rows of the generalisation split")
    ap.add_argument("--epochs", type=int, default=12, help="most epochs (early stopping ends sooner)")
    ap.add_argument("--seed", type=int, default=0)
    add_made_up_options(ap)
    ap.add_argument("--ft-layers", type=int, default=FT_LAYERS, metavar="K")
    ap.add_argument("--ft-lr", type=float, default=FT_LR)
    ap.add_argument("--data", type=Path, default=DATA, help="folder with train/val.jsonl")
    ap.add_argument("--limit", type=int, default=None, help="first N rows of train and val (smoke runs)")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--json", metavar="OUT", help="also write the figures as JSON to OUT")
    ap.add_argument("--errors", metavar="OUT", help="also write each model's wrong generalisation rows "
                                                    "(instruction, family, gold and predicted plan) as JSONL to OUT")
    ap.add_argument("--no-progress", action="store_true")
    args = ap.parse_args(argv)
    if args.epochs < 1 or args.eval < 1 or args.extra < 0:
        raise DataError("--epochs and --eval must be at least 1 and --extra at least 0")
    check_shares(args)

    import torch

    from instruct2act.parser.bench import evaluate, metrics
    from instruct2act.parser.data.generate import generate_extra
    from instruct2act.parser.research.holdouts import (generate_connective_holdout, generate_generalisation,
                                                       generate_verb_holdout, selection_verb_only, unseen_verb_only,
                                                       without_connective_holdout, without_verb_holdout)
    from instruct2act.parser.embedder import Embedder
    from instruct2act.parser.model import FramesEnsemble

    torch.set_num_threads(args.threads)
    rows = {k: load_jsonl(args.data / f"{k}.jsonl")[:args.limit] for k in ("train", "val")}
    made_up = made_up_shares(args)
    if args.split == "verbs":
        rows = {k: without_verb_holdout(v) for k, v in rows.items()}
        extra, held = generate_verb_holdout(args.extra, args.eval, seed=args.seed, **made_up)
        verbs = [True] * len(held)
    elif args.split == "connectives":
        rows = {k: without_connective_holdout(v) for k, v in rows.items()}
        extra, held = generate_connective_holdout(args.extra, args.eval, seed=args.seed, **made_up)
        verbs = [False] * len(held)
    elif args.split == "select":
        extra = generate_extra(args.extra, seed=args.seed, **made_up)
        held = load_jsonl(args.data / "select.jsonl")[:args.eval]
        verbs = [selection_verb_only(r) for r in held]
    else:
        extra, held = generate_generalisation(args.extra, args.eval, seed=args.seed, **made_up)
        verbs = [unseen_verb_only(r) for r in held]
    rows = {"train": rows["train"] + extra, "val": rows["val"], "generalisation": held}
    embedder = Embedder(None)
    top = args.ft_layers if "i2a_frames_ft" in args.arch else 0
    emb = embed_splits(embedder, rows, top, progress=not args.no_progress)
    from instruct2act.parser.precision import resolve

    precision = resolve("auto")
    result: dict = {"split": args.split, "precision": precision,
                    "n_train": len(rows["train"]), "n_val": len(rows["val"]),
                    "n_generalisation": len(held), "seed": args.seed, "epochs": args.epochs,
                    **made_up_record(args), "models": {}}
    frames, errors = {}, []

    def score(model, name: str) -> dict[str, float]:
        preds = {k: evaluate(model, emb[k], rows[k]) for k in ("val", "generalisation")}
        errors.extend({"model": name, "instruction": r["instruction"], "family": r["family"],
                       "category": r["category"], "plan": r["plan"], "predicted": p}
                      for r, p in zip(rows["generalisation"], preds["generalisation"]) if p != r["plan"])
        out = {k: metrics([r["plan"] for r in rows[k]], pred)["exact_plan_accuracy"] for k, pred in preds.items()}
        ok = [r["plan"] == p for r, p in zip(rows["generalisation"], preds["generalisation"])]
        for key, part in (("verbs", True), ("rest", False)):
            sel = [o for o, v in zip(ok, verbs) if v == part]
            out[key] = sum(sel) / len(sel) if sel else None
        return out

    def pct(x) -> str:
        return "-" if x is None else f"{100 * x:.1f}%"

    for arch in args.arch:
        t0 = time.time()
        kw = ft_config(embedder, args.ft_layers) if arch == "i2a_frames_ft" else {}
        model, hist, secs = fit(arch, emb, rows, embedder.dim, seed=args.seed, epochs=args.epochs,
                                lr=LR.get(arch, 1e-4), progress=not args.no_progress, bucket=arch in FRAME_NETS,
                                bf16=precision == "bf16",
                                embedder_path=embedder.path, ft_lr=args.ft_lr, **kw)
        s = score(model, arch)
        result["models"][arch] = {"val_exact": s["val"], "generalisation_exact": s["generalisation"],
                                  "unseen_verb_exact": s["verbs"], "other_exact": s["rest"],
                                  "epochs_run": len(hist["train"]), "train_s": round(secs, 1),
                                  "params": model.n_params()}
        if arch in FRAME_NETS:
            frames[arch] = model
        print(f"{arch}: val {100 * s['val']:.1f} %, generalisation {100 * s['generalisation']:.1f} %"
              f" (unseen verb only {pct(s['verbs'])}, the rest {pct(s['rest'])})"
              f" ({len(hist['train'])} epochs, {time.time() - t0:.0f} s)", flush=True)
    if len(frames) >= 2:
        name = "+".join(frames)
        s = score(FramesEnsemble(list(frames.values()), list(frames)), name)
        result["models"][name] = {"val_exact": s["val"], "generalisation_exact": s["generalisation"],
                                  "unseen_verb_exact": s["verbs"], "other_exact": s["rest"]}
    result["n_unseen_verb"] = sum(verbs)
    hdr = f"{'model':<28}{'val exact':>10}{'generalisation exact':>22}{'unseen verb only':>18}{'the rest':>10}"
    print(f"\n{len(rows['train'])} training rows, {len(held)} generalisation rows ({sum(verbs)} whose only unseen "
          f"item is one verb frame; seed {args.seed})\n{hdr}\n" + "-" * len(hdr))
    for name, m in result["models"].items():
        print(f"{name:<28}{100 * m['val_exact']:>9.1f}%{100 * m['generalisation_exact']:>21.1f}%"
              f"{pct(m['unseen_verb_exact']):>18}{pct(m['other_exact']):>10}")
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps(result, indent=1))
    if args.errors:
        Path(args.errors).parent.mkdir(parents=True, exist_ok=True)
        Path(args.errors).write_text("".join(json.dumps(e) + "\n" for e in errors))
    return 0
