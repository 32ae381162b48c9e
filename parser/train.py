"""`instruct2act train parser`: train the parser models and write the shipped weights.

Adam (lr 1e-4), batch 64, early stopping on the validation loss (patience 5, min delta
1e-6) with the best weights restored, learning-rate reduction on plateau, up to 300
epochs, a fixed seed. The embeddings of each split are computed once and cached.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from instruct2act.parser.errors import DataError
from instruct2act.parser.precision import CHOICES as PRECISIONS
from instruct2act.parser.precision import bf16_supported
from instruct2act.parser.precision import resolve as resolve_precision
from instruct2act.parser.grammar import ACTIONS, DEFAULT_TOOL, MAX_STEPS, TEMPLATES, VALUES, parse_step
from instruct2act.parser.research.made_up import add_made_up_options, check_shares, made_up_record, made_up_shares

HERE = Path(__file__).resolve().parent
DATA = HERE / "data"
WEIGHTS = HERE / "weights"
SPLITS = ("train", "val", "test")
DEFAULT_ARCHS = ("i2a_frames_ft", "i2a_frames_aug", "i2a_frames", "i2a_grounded", "instruct2act", "bilstm_mha",
                 "bilstm", "lstm")
# The paper's Adam rate for its model and the baselines; our grounded model converges in
# far fewer epochs at 1e-3 with the same early stopping.
LR = {"i2a_grounded": 1e-3, "i2a_frames": 1e-3, "i2a_frames_aug": 1e-3, "i2a_frames_ft": 1e-3}
# i2a_frames_ft: the embedder's last FT_LAYERS layers train with the parser, at a rate small
# enough to keep what pretraining put in them
FT_LAYERS, FT_LR = 2, 5e-5
# i2a_frames_aug: our frame model trained on the train split plus generated rows of the
# same material (the generator is cheap; 1,792 sentences are too few to learn to read).
EXTRA = {"i2a_frames_aug": 24000, "i2a_frames_ft": 24000}
NETWORK = {"i2a_frames_aug": "i2a_frames"}
FRAME_NETS = ("i2a_frames", "i2a_frames_ft")
# length-bucketed batches for the large generated set (the others keep plain shuffled
# batches, as their shipped weights were trained)
BUCKET = {"i2a_frames_aug", "i2a_frames_ft"}


TRAIN_LOG = "train_log.json"


def read_train_log(folder: Path) -> dict:
    """``folder``/train_log.json: each model's training record and scores by name (``{}`` where
    there is none). The one reader of the log: training, ``--rescore``, ``--ensemble`` and
    `bench parser` all go through it."""
    path = Path(folder) / TRAIN_LOG
    return json.loads(path.read_text()) if path.exists() else {}


def write_train_log(folder: Path, log: dict) -> None:
    (Path(folder) / TRAIN_LOG).write_text(json.dumps(log, indent=1))


def init_seconds(path: Path) -> float:
    """The training seconds behind a checkpoint a run continues from (its own and those of
    the checkpoints it continued), so a continued model's cost is reported whole."""
    from instruct2act.parser.model import load_checkpoint, train_seconds

    return round(train_seconds(load_checkpoint(path)[1]), 1)


def load_jsonl(path: Path) -> list[dict]:
    if not path.exists():
        raise DataError(f"{path}: no such file (regenerate with python -m instruct2act.parser.data.generate)")
    rows = []
    with open(path) as fh:
        for n, line in enumerate(fh, 1):
            if line.strip():
                try:
                    row = json.loads(line)
                    row["instruction"], row["plan"]
                except (json.JSONDecodeError, KeyError) as exc:
                    raise DataError(f"{path}:{n}: bad row ({exc})") from exc
                rows.append(row)
    return rows


def targets(rows: list[dict], L: int = MAX_STEPS) -> tuple[np.ndarray, np.ndarray]:
    """Action ids (N, L) with END padding and argument ids (N, L, 2) with NONE padding."""
    END, NONE = len(ACTIONS), len(VALUES)
    acts = np.full((len(rows), L), END, np.int64)
    args = np.full((len(rows), L, 2), NONE, np.int64)
    for i, r in enumerate(rows):
        for t, step in enumerate(r["plan"]):
            a, xs = parse_step(step)
            acts[i, t] = ACTIONS.index(a)
            for k, x in enumerate(xs):
                args[i, t, k] = VALUES.index(x)
    return acts, args


def frame_targets(rows: list[dict]) -> tuple[np.ndarray, np.ndarray]:
    """Template ids (N, 3) with "none" padding and slot value ids (N, 3, 4), -100 where unused."""
    from instruct2act.parser.grammar import TASKS, plan_to_frames
    from instruct2act.parser.model import N_FRAMES, SLOTS

    types = np.full((len(rows), N_FRAMES), len(TASKS), np.int64)
    slots = np.full((len(rows), N_FRAMES, len(SLOTS)), -100, np.int64)
    for i, r in enumerate(rows):
        for f, fr in enumerate(plan_to_frames(r["plan"])):
            types[i, f] = TASKS.index(fr.task)
            for name in TEMPLATES[fr.task][0]:
                v = fr.args.get(name, DEFAULT_TOOL.get(fr.task, "?") if name == "t" else "?")
                slots[i, f, SLOTS.index(name)] = VALUES.index(v)
    return types, slots


def ft_config(embedder, layers: int) -> dict:
    """``ParserConfig`` fields of an ``i2a_frames_ft`` over ``embedder``'s last ``layers`` layers."""
    c = json.loads((embedder.path / "config.json").read_text())
    return {"n_ft": layers, "ft_heads": int(c["num_attention_heads"]), "ft_ff": int(c["intermediate_size"])}


def embed_splits(embedder, splits: dict[str, list[dict]], top: int = 0, progress: bool = True) -> dict[str, tuple]:
    from instruct2act.parser.embedder import encode_cached

    return {k: encode_cached(embedder, [r["instruction"] for r in rows], tag=k, top=top, progress=progress)
            for k, rows in splits.items()}


def _batches(rng: np.random.Generator, lengths: np.ndarray, batch: int, bucket: bool) -> list[np.ndarray]:
    """One epoch's batches in random order. ``bucket``: rows sorted by length inside random
    pools of 32 batches, so a batch pads little (long generated chains otherwise triple the
    work of the token-attention models) while every epoch still mixes differently."""
    perm = rng.permutation(len(lengths))
    if not bucket:
        return [perm[i:i + batch] for i in range(0, len(perm), batch)]
    pool = 32 * batch
    out = []
    for i in range(0, len(perm), pool):
        chunk = perm[i:i + pool]
        chunk = chunk[np.argsort(lengths[chunk], kind="stable")]
        out += [chunk[j:j + batch] for j in range(0, len(chunk), batch)]
    return [out[k] for k in rng.permutation(len(out))]


def fit(arch: str, emb: dict, rows: dict, d: int, seed: int = 0, epochs: int = 300,
        lr: float = 1e-4, batch: int = 64, patience: int = 5, min_delta: float = 1e-6,
        progress: bool = True, bf16: bool | None = None, max_minutes: float | None = None,
        on_improve=None, bucket: bool = False, embedder_path=None, ft_lr: float = FT_LR, init=None,
        **cfg_kw):
    """Train one architecture; returns (model, history, train seconds).

    ``bf16``: mixed precision (bf16 matrix products, fp32 weights and losses), about three
    times faster on CPUs with AMX / AVX-512 bf16; ``None`` uses it only where this processor
    supports it (``precision.resolve("auto")``). ``bucket``: batches of similar length
    (see ``_batches``). ``i2a_frames_ft`` starts its top layers from ``embedder_path``'s
    weights and trains them at ``ft_lr``. ``init``: a trained checkpoint of the same network to
    continue from (its configuration is kept; ``cfg_kw`` is then ignored)."""
    import torch
    from tqdm import tqdm

    from instruct2act.parser.model import ParserConfig, build, collate, load_checkpoint
    from instruct2act.parser.precision import resolve

    if bf16 is None:
        bf16 = resolve("auto") == "bf16"
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    if init is not None:
        model, _ = load_checkpoint(init)
        if model.cfg.arch != NETWORK.get(arch, arch) or model.cfg.d != d:
            raise DataError(f"--init {init}: a {model.cfg.arch} network of width {model.cfg.d}, "
                            f"not {NETWORK.get(arch, arch)} of width {d}")
    else:
        model = build(ParserConfig(arch=NETWORK.get(arch, arch), d=d, **cfg_kw))
    groups = [{"params": [p for n, p in model.named_parameters() if not n.startswith("top.")], "lr": lr}]
    if getattr(model, "top_layers", 0):
        if init is None:
            model.init_from_embedder(embedder_path)
        groups.append({"params": list(model.top.parameters()), "lr": ft_lr})
    opt = torch.optim.Adam(groups)
    sched = torch.optim.lr_scheduler.ReduceLROnPlateau(opt, factor=0.5, patience=2, min_lr=1e-6)
    (E_tr, T_tr), (E_va, T_va) = emb["train"], emb["val"]
    lengths = np.array([len(t) for t in T_tr])
    frames = NETWORK.get(arch, arch) in FRAME_NETS
    make = frame_targets if frames else targets
    keys = ("types", "slots") if frames else ("actions", "args")
    ya_tr, yg_tr = make(rows["train"])
    ya_va, yg_va = make(rows["val"])
    val_batches = [list(range(i, min(i + 256, len(T_va)))) for i in range(0, len(T_va), 256)]
    hist: dict[str, list[float]] = {k: [] for k in ("train", "val", "train_rec", "val_rec", "lr")}
    best, best_state, bad = float("inf"), None, 0
    t0 = time.time()
    bar = tqdm(range(epochs), desc=f"train {arch}", disable=not progress, leave=True)
    for _ in bar:
        model.train()
        tot = rec = 0.0
        for idx in _batches(rng, lengths, batch, bucket):
            x = collate(E_tr, T_tr, idx)
            y = dict(zip(keys, (torch.from_numpy(ya_tr[idx]), torch.from_numpy(yg_tr[idx]))))
            with torch.autocast("cpu", dtype=torch.bfloat16, enabled=bf16):
                _, loss = model(x, y)
            opt.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(model.parameters(), 5.0)
            opt.step()
            tot += loss.item() * len(idx)
            rec += model.last_losses["rec"] * len(idx)
        model.eval()
        vtot = vrec = 0.0
        with torch.no_grad():
            for idx in val_batches:
                y = dict(zip(keys, (torch.from_numpy(ya_va[idx]), torch.from_numpy(yg_va[idx]))))
                with torch.autocast("cpu", dtype=torch.bfloat16, enabled=bf16):
                    _, loss = model(collate(E_va, T_va, idx), y)
                vtot += loss.item() * len(idx)
                vrec += model.last_losses["rec"] * len(idx)
        tl, vl = tot / len(T_tr), vtot / len(T_va)
        for k, v in zip(hist, (tl, vl, rec / len(T_tr), vrec / len(T_va), opt.param_groups[0]["lr"])):
            hist[k].append(v)
        sched.step(vl)
        bar.set_postfix(train=f"{tl:.4f}", val=f"{vl:.4f}")
        if vl < best - min_delta:
            best, bad = vl, 0
            best_state = {k: v.detach().clone() for k, v in model.state_dict().items()}
            if on_improve is not None:  # the best weights so far are on disk at every epoch
                on_improve(model, hist, time.time() - t0)
        else:
            bad += 1
            if bad >= patience:
                break
        if max_minutes is not None and time.time() - t0 > 60 * max_minutes:
            break
    model.load_state_dict(best_state)
    return model.eval(), hist, time.time() - t0


def plot_losses(histories: dict[str, dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for name, h in histories.items():
        line = axes[0].plot(h["train"], label=f"{name} train")[0]
        axes[0].plot(h["val"], "--", color=line.get_color(), label=f"{name} val")
        if max(h["train_rec"]) > 0:
            axes[1].plot(h["train_rec"], color=line.get_color(), label=f"{name} train")
            axes[1].plot(h["val_rec"], "--", color=line.get_color(), label=f"{name} val")
    axes[0].set(title="loss (CE + argument NLL + λ·MSE)", xlabel="epoch", yscale="log")
    axes[1].set(title="autoencoder reconstruction MSE", xlabel="epoch", yscale="log")
    for ax in axes:
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str], prog: str) -> int:
    ap = argparse.ArgumentParser(prog=prog, description="Train the instruction parser models on the "
                                 "parser/data splits and write parser/weights (reproduces the shipped weights).")
    ap.add_argument("--arch", nargs="+", default=list(DEFAULT_ARCHS), choices=DEFAULT_ARCHS,
                    help="architectures to train (default: all)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--epochs", type=int, default=300, help="most epochs (early stopping ends sooner)")
    ap.add_argument("--lr", type=float, default=None,
                    help="Adam learning rate (default: the paper's 1e-4; 1e-3 for i2a_grounded)")
    ap.add_argument("--batch", type=int, default=64)
    ap.add_argument("--data", type=Path, default=DATA, help="folder with train/val/test.jsonl")
    ap.add_argument("--embedder", default=None, help="local path or cached name (default all-MiniLM-L6-v2)")
    ap.add_argument("--out", type=Path, default=WEIGHTS)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--precision", choices=PRECISIONS, default="auto",
                    help="matrix-product precision during training (weights stay fp32); auto: bf16 "
                         "where oneDNN has bf16 kernels (AVX-512 / AMX), else fp32 (default auto; "
                         "the log records which ran)")
    ap.add_argument("--max-minutes", type=float, default=None,
                    help="stop a model's training after this many minutes (best weights kept)")
    ap.add_argument("--limit", type=int, default=None, help="first N rows of train and val (smoke runs)")
    ap.add_argument("--extra", type=int, default=None,
                    help="generated training rows added to the train split (default: 24000 for "
                         "i2a_frames_aug, none for the others)")
    ap.add_argument("--name", default=None,
                    help="file name of the trained model in --out (default: the architecture's; one --arch only), "
                         "e.g. a second seed of an ensemble member")
    ap.add_argument("--rescore", nargs="*", metavar="MODEL", default=None,
                    help="train nothing: score trained models of --out (default: all) on the validation "
                         "and selection splits, log the figures and re-choose the default")
    ap.add_argument("--ensemble", nargs="+", metavar=("NAME", "MEMBER"), default=None,
                    help="train nothing: combine trained i2a_frames models of --out into ensemble NAME "
                         "(NAME.ens.json), score it on the validation and selection splits like any model")
    ap.add_argument("--lex-drop", type=float, default=None, metavar="P",
                    help="training only: hide the input embedding of this share of word pieces "
                         "(reads words through their context; default 0, or the arch's setting)")
    add_made_up_options(ap)
    ap.add_argument("--keep-near-twins", action="store_true",
                    help="also train on the rows that use a near-twin of a held-out test item (lexicon.yaml's "
                         "NEAR_TWINS; left out by default): how the models before that rule were trained")
    ap.add_argument("--ft-layers", type=int, default=FT_LAYERS, metavar="K",
                    help=f"i2a_frames_ft: how many of the embedder's last layers train with it (default {FT_LAYERS})")
    ap.add_argument("--ft-lr", type=float, default=FT_LR,
                    help=f"i2a_frames_ft: Adam rate of those layers (default {FT_LR:g})")
    ap.add_argument("--init", default=None, metavar="MODEL",
                    help="continue training from this trained model of --out (or a .pt path) instead of "
                         "fresh weights: its network and width are kept; the new rows, schedule and "
                         "rates are this run's (one --arch only)")
    ap.add_argument("--no-progress", action="store_true")
    args = ap.parse_args(argv)
    if args.epochs < 1:
        raise DataError(f"--epochs must be at least 1 (got {args.epochs})")
    if args.name is not None and len(args.arch) != 1:
        raise DataError("--name names one model: give exactly one --arch with it")
    init = None
    if args.init is not None:
        if len(args.arch) != 1:
            raise DataError("--init continues one model: give exactly one --arch with it")
        init = Path(args.init) if args.init.endswith(".pt") else args.out / f"{args.init}.pt"
        if not init.exists():
            raise DataError(f"--init {args.init}: no checkpoint {init}")
    if args.ft_layers < 1:
        raise DataError(f"--ft-layers must be at least 1 (got {args.ft_layers})")
    extra_n = max([args.extra if args.extra is not None else EXTRA.get(a, 0) for a in args.arch])
    for flag, share in check_shares(args):
        if share and args.ensemble is None and not extra_n:
            raise DataError(f"{flag} changes only generated rows: give --extra N (or an arch that "
                            "trains on them, such as i2a_frames_ft)")
    if args.ensemble is not None:
        if len(args.ensemble) < 3:
            raise DataError("--ensemble NAME MEMBER MEMBER [...]: a name and at least two trained models")
        return build_ensemble(args)
    if args.rescore is not None:
        from instruct2act.parser.research.default_rule import rescore

        return rescore(args)
    precision = resolve_precision(args.precision)
    if not args.no_progress:
        print(f"precision: {precision} ({'requested' if args.precision != 'auto' else 'auto'}: "
              f"{bf16_supported()[1]})")

    import torch

    from instruct2act.parser.embedder import Embedder
    from instruct2act.parser.model import save_checkpoint

    torch.set_num_threads(args.threads)
    rows = {k: load_jsonl(args.data / f"{k}.jsonl")[:args.limit] for k in ("train", "val")}
    if not args.keep_near_twins:
        rows["train"] = [r for r in rows["train"] if not r.get("near_twin")]
    embedder = Embedder(args.embedder)
    # i2a_frames_ft reads the hidden state entering the embedder's last layers as well
    top = args.ft_layers if any(NETWORK.get(a, a) == "i2a_frames_ft" for a in args.arch) else 0
    if top > embedder.n_layers:
        raise DataError(f"--ft-layers {top}: the embedder has {embedder.n_layers} layers")
    emb = embed_splits(embedder, rows, top)
    if extra_n:
        from instruct2act.parser.data.generate import generate_extra
        from instruct2act.parser.embedder import encode_cached

        extra_rows = generate_extra(extra_n, seed=args.seed, near_twins=args.keep_near_twins,
                                    **made_up_shares(args))
        extra_emb = encode_cached(embedder, [r["instruction"] for r in extra_rows], tag="extra", top=top)
    args.out.mkdir(parents=True, exist_ok=True)
    log = read_train_log(args.out)
    for arch in args.arch:
        name = args.name or arch
        lr = args.lr or LR.get(arch, 1e-4)
        n_extra = args.extra if args.extra is not None else EXTRA.get(arch, 0)
        a_rows, a_emb = rows, emb
        if n_extra:  # the split's train rows plus generated rows of the same (non-test) material
            a_rows = {**rows, "train": rows["train"] + extra_rows[:n_extra]}
            a_emb = {**emb, "train": (np.concatenate([emb["train"][0], extra_emb[0][:n_extra]]),
                                      emb["train"][1] + extra_emb[1][:n_extra])}
        def save_partial(m, h, secs, name=name, lr=lr, n_extra=n_extra):
            save_checkpoint(m, args.out / f"{name}.pt", {
                "embedder": embedder.name, "seed": args.seed, "epochs_run": len(h["train"]),
                "train_s": round(secs, 1), "best_val_loss": min(h["val"]), "lr": lr, "partial": True,
                "n_extra": n_extra})

        model, hist, secs = fit(arch, a_emb, a_rows, embedder.dim, max_minutes=args.max_minutes,
                                on_improve=save_partial, seed=args.seed, epochs=args.epochs,
                                lr=lr, batch=args.batch, progress=not args.no_progress,
                                bf16=precision == "bf16", bucket=arch in BUCKET,
                                embedder_path=embedder.path, ft_lr=args.ft_lr, init=init,
                                **({"lex_drop": args.lex_drop} if args.lex_drop else {}),
                                **(ft_config(embedder, args.ft_layers)
                                   if NETWORK.get(arch, arch) == "i2a_frames_ft" else {}))
        scores = {**exact_scores(model, emb["val"], rows["val"], "val", embedder),
                  **selection_score(model, embedder, args.data, args.limit)}
        nll = frame_nll(model, emb["val"], rows["val"])
        meta = {"embedder": embedder.name, **accuracies(scores),
                **({"val_nll": round(nll, 5)} if nll is not None else {}),
                "seed": args.seed, "epochs_run": len(hist["train"]),
                "train_s": round(secs, 1), "best_val_loss": min(hist["val"]), "lr": lr,
                "batch": args.batch, "precision": precision, "n_train": len(a_rows["train"]), "n_extra": n_extra,
                "bucketed": arch in BUCKET, "threads": args.threads, "arch": arch,
                "lex_drop": args.lex_drop or 0.0, "near_twins": args.keep_near_twins,
                **({"init": init.stem, "init_train_s": init_seconds(init)} if init is not None else {}),
                **{dest: share if n_extra else 0.0 for dest, share in made_up_record(args).items()},
                **({"ft_layers": args.ft_layers, "ft_lr": args.ft_lr} if NETWORK.get(arch, arch) == "i2a_frames_ft" else {})}
        save_checkpoint(model, args.out / f"{name}.pt", meta)
        log[name] = {**meta, **scores, "params": model.n_params(), "history": hist}
        write_train_log(args.out, log)
        print(f"{name}: {meta['epochs_run']} epochs, {secs:.0f} s, best val loss {meta['best_val_loss']:.4f}, "
              f"val exact {scores['val_exact_plan_accuracy']:.3f},"
              f" {model.n_params() / 1e6:.2f} M params -> {args.out / (name + '.pt')}")
    from instruct2act.parser.research.default_rule import choose_default

    choose_default(log, args.out)
    plot_losses({k: v["history"] for k, v in log.items() if v.get("history")}, args.out / "loss_curves.png")
    return 0


def frame_nll(model, embedded, rows: list[dict]) -> float | None:
    """Mean negative log-likelihood per row of the gold templates and slot values under a
    frame network or ensemble (an ensemble's mean log-probabilities renormalised: the
    normalised geometric mean it decodes); None for the per-step networks."""
    import torch

    from instruct2act.parser.model import FramesEnsemble, Instruct2ActFrames, collate

    if not isinstance(model, (Instruct2ActFrames, FramesEnsemble)):
        return None
    types, slots = frame_targets(rows)
    E, toks = embedded
    total = 0.0
    for b in range(0, len(rows), 128):
        idx = list(range(b, min(b + 128, len(rows))))
        t, s = (z.log_softmax(-1) for z in model.predict(collate(E, toks, idx)))
        yt, ys = torch.from_numpy(types[idx]), torch.from_numpy(slots[idx])
        nll = -t.gather(-1, yt[..., None]).squeeze(-1).sum(1)
        used = ys >= 0
        nll = nll - (s.gather(-1, ys.clamp(min=0)[..., None]).squeeze(-1) * used).sum((1, 2))
        total += float(nll.sum())
    return total / len(rows)


def exact_scores(model, embedded, rows: list[dict], split: str, embedder=None) -> dict:
    """``{split}_exact_plan_accuracy`` and ``{split}_correct``, a '0'/'1' per row (the plan
    right or not), which :func:`~instruct2act.parser.research.default_rule.choose_default`
    compares models on row by row. With ``embedder``, the plans are `parse`'s, clause check
    included."""
    from instruct2act.parser.bench import evaluate

    ok = [p == r["plan"] for p, r in zip(evaluate(model, embedded, rows, embedder=embedder), rows)]
    return {f"{split}_exact_plan_accuracy": round(sum(ok) / max(1, len(ok)), 4),
            f"{split}_correct": "".join("1" if o else "0" for o in ok)}


def accuracies(scores: dict) -> dict:
    """``scores`` without the per-row strings (for checkpoints and manifests; the log keeps them)."""
    return {k: v for k, v in scores.items() if not k.endswith("_correct")}


def selection_score(model, embedder, data: Path, limit: int | None = None) -> dict:
    """:func:`exact_scores` on ``data``/select.jsonl (``{}`` without that file)."""
    from instruct2act.parser.model import top_layers

    path = data / "select.jsonl"
    if not path.exists():
        return {}
    rows = load_jsonl(path)[:limit]
    emb = embed_splits(embedder, {"select": rows}, top_layers(model), progress=False)["select"]
    return exact_scores(model, emb, rows, "select", embedder)


def build_ensemble(args) -> int:
    """``--ensemble NAME M1 M2 ...``: write NAME.ens.json, score it on validation and selection, log it,
    re-choose the default."""
    from instruct2act.parser.embedder import Embedder
    from instruct2act.parser.model import ENSEMBLE_SUFFIX, load_checkpoint, top_layers, write_ensemble
    from instruct2act.parser.research.default_rule import choose_default

    name, members = args.ensemble[0], args.ensemble[1:]
    missing = [m for m in members if not (args.out / f"{m}.pt").exists()]
    if missing:
        raise DataError(f"no trained model {', '.join(missing)} in {args.out} (train it first)")
    path = args.out / f"{name}{ENSEMBLE_SUFFIX}"
    write_ensemble(path, members)
    try:
        model, meta = load_checkpoint(path)
    except ValueError as exc:
        path.unlink()
        raise DataError(str(exc)) from exc
    rows = load_jsonl(args.data / "val.jsonl")[:args.limit]
    embedder = Embedder(None if meta["embedder"] == "all-MiniLM-L6-v2" else meta["embedder"])
    emb = embed_splits(embedder, {"val": rows}, top_layers(model))
    scores = {**exact_scores(model, emb["val"], rows, "val", embedder),
              **selection_score(model, embedder, args.data, args.limit)}
    log = read_train_log(args.out)
    info = {"embedder": meta["embedder"], **accuracies(scores),
            "val_nll": round(frame_nll(model, emb["val"], rows), 5),
            "members": members, "train_s": meta["train_s"],
            # trained without the near-twins only if every member was
            "near_twins": any(log.get(m, {}).get("near_twins", True) for m in members)}
    write_ensemble(path, members, info)
    log[name] = {**info, **scores, "params": model.n_params()}
    write_train_log(args.out, log)
    print(f"{name}: ensemble of {', '.join(members)}, val exact {scores['val_exact_plan_accuracy']:.3f}, "
          f"val NLL {info['val_nll']:.4f}, "
          f"{model.n_params() / 1e6:.2f} M params -> {path}")
    choose_default(log, args.out)
    return 0
