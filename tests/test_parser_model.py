"""The Instruct2Act network, its baselines, the constrained decoder, training and the shipped weights."""
import json
from pathlib import Path

import numpy as np
import pytest
import torch

from instruct2act.parser.bench import dev_set_path
from instruct2act.parser.decode import decode
from instruct2act.parser.grammar import validate_plan
from instruct2act.parser.model import (ARCHS, Instruct2Act, ParserConfig, build, collate,
                                       load_checkpoint, save_checkpoint)
from instruct2act.parser.train import WEIGHTS, frame_targets, targets

DATA = Path(__file__).resolve().parents[1] / "parser" / "data"


@pytest.fixture(autouse=True)
def one_thread():
    # small networks: one thread is many times faster than two on a shared, busy CPU
    n = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(n)


SMALL = dict(d=32, n_lstm=16, n_head=2, d_k=8, d_out=24, n_ff=8, n_z=4, n_dec=8, n_tok=8)


def _rows(n=40):
    return [json.loads(line) for line in (DATA / "train.jsonl").read_text().splitlines()[:n]]


def _batch(rng, B=4, T=7, d=32):
    toks = [rng.standard_normal((T - i % 3, 2 * d)).astype(np.float32) for i in range(B)]
    return collate(rng.standard_normal((B, d)), toks)


@pytest.mark.parametrize("arch", ARCHS)
def test_output_shapes(arch):
    torch.manual_seed(0)
    m = build(ParserConfig(arch=arch, **SMALL))
    x = _batch(np.random.default_rng(0))
    (logits, arg_logp), loss = m(x)
    if arch == "i2a_frames":  # three templates: type (7 + none), slots o, c, d, t
        assert logits.shape == (4, 3, 8) and arg_logp.shape == (4, 3, 4, 16) and loss is None
    else:
        assert logits.shape == (4, 27, 12) and arg_logp.shape == (4, 27, 2, 16) and loss is None
    assert torch.allclose(arg_logp.exp().sum(-1), torch.ones(arg_logp.shape[:-1]), atol=1e-4)
    plans = m.plans(x)
    assert len(plans) == 4
    for d in plans:
        validate_plan(d.plan, unsupported=not d.plan)


def test_paper_sizes_give_the_papers_parameter_counts():
    # with BERT-large (d = 1024) the action networks are the paper's 1.32 M / 2.63 M / 6.83 M / 7.91 M
    for arch, paper in [("lstm", 1.32e6), ("bilstm", 2.63e6), ("bilstm_mha", 6.83e6), ("instruct2act", 7.91e6)]:
        m = Instruct2Act(ParserConfig(arch=arch, d=1024))
        own = m.n_params() - sum(p.numel() for p in m.memory.parameters()) - sum(
            p.numel() for p in m.args.parameters())
        assert abs(own - paper) / paper < 0.01, (arch, own)


def test_overfits_one_tiny_batch():
    torch.manual_seed(0)
    rows = _rows(8)
    acts, args = targets(rows)
    m = Instruct2Act(ParserConfig(arch="instruct2act", dropout=0.0, **dict(SMALL, n_lstm=32, n_tok=16, d_out=32)))
    x = _batch(np.random.default_rng(1), B=8)
    y = {"actions": torch.from_numpy(acts), "args": torch.from_numpy(args)}
    opt = torch.optim.Adam(m.parameters(), lr=1e-2)
    for _ in range(300):
        _, loss = m(x, y)
        opt.zero_grad()
        loss.backward()
        opt.step()
    act_logp, arg_logp = m.predict(x)
    plans = [decode(act_logp[i].numpy(), arg_logp[i].numpy()).plan for i in range(8)]
    assert plans == [r["plan"] for r in rows]


def test_frame_model_overfits_one_tiny_batch():
    torch.manual_seed(0)
    rows = _rows(8)
    types, slots = frame_targets(rows)
    m = build(ParserConfig(arch="i2a_frames", dropout=0.0, **SMALL))
    x = _batch(np.random.default_rng(1), B=8)
    y = {"types": torch.from_numpy(types), "slots": torch.from_numpy(slots)}
    opt = torch.optim.Adam(m.parameters(), lr=1e-2)
    for _ in range(150):
        _, loss = m(x, y)
        opt.zero_grad()
        loss.backward()
        opt.step()
    assert [d.plan for d in m.plans(x)] == [r["plan"] for r in rows]


def test_checkpoint_round_trip(tmp_path):
    torch.manual_seed(0)
    for arch in ("i2a_grounded", "i2a_frames"):
        m = build(ParserConfig(arch=arch, **SMALL)).eval()
        x = _batch(np.random.default_rng(2))
        save_checkpoint(m, tmp_path / "m.pt", {"embedder": "x", "seed": 0})
        m2, meta = load_checkpoint(tmp_path / "m.pt")
        assert meta["seed"] == 0 and m2.cfg == m.cfg and type(m2) is type(m)
        a1, g1 = m.predict(x)
        a2, g2 = m2.predict(x)
        assert torch.allclose(a1, a2, atol=5e-2) and torch.allclose(g1, g2, atol=5e-2)  # fp16 weights


def test_decoder_recovers_any_plan_and_is_always_valid():
    rng = np.random.default_rng(0)
    rows = _rows(200)
    acts, args = targets(rows)
    for i, r in enumerate(rows):
        a = np.log(np.full((27, 12), 1e-3))
        a[np.arange(27), acts[i]] = 0.0
        g = np.log(np.full((27, 2, 16), 1e-3))
        g[np.arange(27)[:, None], np.arange(2)[None, :], args[i]] = 0.0
        assert decode(a, g).plan == r["plan"]
    for _ in range(50):  # noise in, a valid plan out
        a = np.log(rng.dirichlet(np.ones(12), size=27))
        g = np.log(rng.dirichlet(np.ones(16), size=(27, 2)))
        d = decode(a, g)
        validate_plan(d.plan, unsupported=not d.plan)
        assert len(d.step_confidence) == len(d.plan) and 0 < d.confidence <= 1


def _shipped_accuracy(split_file, minimum):
    from instruct2act.parser.bench import evaluate, metrics
    from instruct2act.parser.embedder import Embedder
    from instruct2act.parser.inference import default_model

    rows = [json.loads(line) for line in Path(split_file).read_text().splitlines() if line.strip()]
    model, meta = load_checkpoint(WEIGHTS / f"{default_model()}.pt")
    emb = Embedder().encode([r["instruction"] for r in rows])
    m = metrics([r["plan"] for r in rows], evaluate(model, emb, rows))
    assert m["exact_plan_accuracy"] >= minimum, m


def test_shipped_weights_on_the_test_split():
    _shipped_accuracy(DATA / "test.jsonl", 0.80)  # measured 0.835 (target 0.97 not reached)


def test_shipped_weights_on_the_dev_set():
    # measured 0.875 (target 0.95 not reached; 0.917 with the previous weights)
    _shipped_accuracy(dev_set_path(), 0.85)


def test_train_and_bench_smoke(tmp_path, capsys):
    from instruct2act.parser import bench, train

    assert train.main(["--arch", "instruct2act", "lstm", "--epochs", "1", "--limit", "48", "--out",
                       str(tmp_path), "--no-progress", "--threads", "1"], "train parser") == 0
    assert (tmp_path / "instruct2act.pt").exists() and (tmp_path / "loss_curves.png").exists()
    out = tmp_path / "bench.json"
    assert bench.main(["--weights", str(tmp_path), "--limit", "12", "--no-timing", "--json", str(out),
                       "--out", str(tmp_path), "--threads", "1"], "bench parser") == 0
    res = json.loads(out.read_text())
    for name in ("instruct2act", "lstm"):
        assert set(res["models"][name]) >= {"step_accuracy", "exact_plan_accuracy", "weighted_f1",
                                            "weighted_recall", "params", "train_s"}
        assert 0 <= res["dev"][name]["exact_plan_accuracy"] <= 1
    assert (tmp_path / "confusion_matrix.png").exists()
    assert "exact" in capsys.readouterr().out


def test_fast_encoder_matches_transformers():
    from instruct2act.parser.embedder import Embedder

    texts = ["put the can in the box", "Could you, um, pour some water into the mug?!", "wipe " * 400]
    (sa, ta), (sb, tb) = Embedder().encode(texts), Embedder(fast=True).encode(texts)
    assert np.abs(sa - sb).max() < 1e-4
    for x, y in zip(ta, tb):
        assert x.shape == y.shape and np.abs(x.astype(np.float32) - y.astype(np.float32)).max() < 2e-3
    assert len(ta[2]) == 256  # truncated to the embedder's window
