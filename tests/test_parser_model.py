"""The Instruct2Act network, its baselines, the constrained decoder, training and the shipped weights."""
import json
import re
from pathlib import Path

import numpy as np
import pytest
import torch

from instruct2act.parser.bench import dev_set_path
from instruct2act.parser.decode import decode
from instruct2act.parser.grammar import Frame, chain_steps, validate_plan
from instruct2act.parser.model import (ARCHS, ENSEMBLE_SUFFIX, Instruct2Act, ParserConfig, build, collate,
                                       load_checkpoint, model_names, save_checkpoint, weights_file,
                                       write_ensemble)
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


SMALL_FT = dict(n_ft=1, ft_heads=2, ft_ff=64)  # one fine-tuned encoder layer of width 32


def _batch(rng, B=4, T=7, d=32, parts=2):
    toks = [rng.standard_normal((T - i % 3, parts * d)).astype(np.float32) for i in range(B)]
    return collate(rng.standard_normal((B, d)), toks)


@pytest.mark.parametrize("arch", ARCHS)
def test_output_shapes(arch):
    torch.manual_seed(0)
    ft = arch == "i2a_frames_ft"
    m = build(ParserConfig(arch=arch, **SMALL, **(SMALL_FT if ft else {})))
    x = _batch(np.random.default_rng(0), parts=3 if ft else 2)
    (logits, arg_logp), loss = m(x)
    if arch.startswith("i2a_frames"):  # three templates: type (7 + none), slots o, c, d, t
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
    for _ in range(600):           # 300 fell one plan short on an AVX-512 machine (its float sums differ)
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


def test_lex_drop_hides_only_the_input_embeddings_and_only_in_training():
    from instruct2act.parser.model import TokenMemory

    torch.manual_seed(0)
    mem = TokenMemory(ParserConfig(arch="i2a_frames", lex_drop=1.0, dropout=0.0, **SMALL))
    x = _batch(np.random.default_rng(2))
    other = x["tokens"].clone()
    other[..., 32:] = torch.randn_like(other[..., 32:])  # another spelling, same context
    mem.train()
    assert torch.allclose(mem(x["tokens"], x["mask"]), mem(other, x["mask"]))
    other_ctx = x["tokens"].clone()
    other_ctx[..., :32] += 1.0
    assert not torch.allclose(mem(x["tokens"], x["mask"]), mem(other_ctx, x["mask"]))
    mem.eval()  # at inference every word is read whole
    assert not torch.allclose(mem(x["tokens"], x["mask"]), mem(other, x["mask"]))


def test_checkpoint_round_trip(tmp_path, monkeypatch):
    torch.manual_seed(0)
    for arch in ("i2a_grounded", "i2a_frames"):
        m = build(ParserConfig(arch=arch, **SMALL)).eval()
        x = _batch(np.random.default_rng(2))
        save_checkpoint(m, tmp_path / "m.pt", {"embedder": "x", "seed": 0})
        m2, meta = load_checkpoint(tmp_path / "m.pt")
        assert meta["seed"] == 0 and m2.cfg == m.cfg and type(m2) is type(m)
        a1, g1 = m.predict(x)
        a2, g2 = m2.predict(x)
        assert torch.allclose(a1, a2, atol=5e-2) and torch.allclose(g1, g2, atol=5e-2)  # int8/fp16 weights
    # the matrices are stored as int8 codes, each within half a step of its fp32 weight
    # (these are tiny: lower the size from which a matrix is quantised)
    import instruct2act.parser.model as model_module
    monkeypatch.setattr(model_module, "Q8_MIN_NUMEL", 64)
    save_checkpoint(m, tmp_path / "m.pt", {"embedder": "x", "seed": 0})
    m2, _ = load_checkpoint(tmp_path / "m.pt")
    ck = torch.load(tmp_path / "m.pt", weights_only=True)
    assert ck["q8"] and all(q.dtype == torch.int8 for q, _ in ck["q8"].values())
    sd = m.state_dict()
    for k, (q, scale) in ck["q8"].items():
        assert (sd[k] - q.float() * scale.float()).abs().max() <= 0.5 * scale.float().max() * 1.01
    restored = m2.state_dict()
    assert set(restored) == set(sd)


def test_shipped_parser_weights_stay_under_40_mb():
    total = sum(p.stat().st_size for p in WEIGHTS.iterdir() if p.suffix in (".pt", ".json"))
    assert total < 40e6, f"{total / 1e6:.1f} MB of parser weights"


def test_ensemble_averages_its_members_log_probabilities(tmp_path):
    torch.manual_seed(0)
    members = [build(ParserConfig(arch="i2a_frames", **SMALL)).eval() for _ in range(2)]
    for k, m in enumerate(members):
        save_checkpoint(m, tmp_path / f"m{k}.pt", {"embedder": "x", "seed": k, "train_s": 10.0 + k})
    write_ensemble(tmp_path / f"e{ENSEMBLE_SUFFIX}", ["m0", "m1"])
    assert model_names(tmp_path) == ["e", "m0", "m1"]
    ens, meta = load_checkpoint(weights_file("e", tmp_path))
    assert meta["members"] == ["m0", "m1"] and meta["train_s"] == 21.0 and meta["embedder"] == "x"
    x = _batch(np.random.default_rng(3))
    (t0, s0), (t1, s1) = (load_checkpoint(tmp_path / f"m{k}.pt")[0].predict(x) for k in range(2))
    t, s = ens.predict(x)
    assert torch.allclose(t, (t0 + t1) / 2, atol=1e-5) and torch.allclose(s, (s0 + s1) / 2, atol=1e-5)
    # the members run side by side on two threads or more, one after the other on one: the same numbers
    threads = torch.get_num_threads()
    try:
        torch.set_num_threads(1)
        ts, ss = ens.predict(x)
        torch.set_num_threads(2)
        tp, sp = ens.predict(x)
    finally:
        torch.set_num_threads(threads)
    assert torch.allclose(ts, tp, atol=1e-6) and torch.allclose(ss, sp, atol=1e-6)   # (thread counts may sum in another order)
    assert not torch.allclose(t0, t1)  # the members really differ
    own = [load_checkpoint(tmp_path / f"m{k}.pt")[0].plans(x) for k in range(2)]
    for d, d0, d1 in zip(ens.plans(x), *own):
        validate_plan(d.plan, unsupported=not d.plan)
        assert d.agree == (d0.plan == d1.plan) and d0.agree and d1.agree
    assert ens.n_params() == 2 * members[0].n_params()
    # members trained with different embedders cannot be averaged
    save_checkpoint(members[1], tmp_path / "m1.pt", {"embedder": "y", "seed": 1})
    with pytest.raises(ValueError, match="different embedders"):
        load_checkpoint(tmp_path / f"e{ENSEMBLE_SUFFIX}")
    # fine-tuned members share one hidden state entering their top layers: same layer count
    from instruct2act.parser.model import FramesEnsemble

    ft = [build(ParserConfig(arch="i2a_frames_ft", **SMALL, **{**SMALL_FT, "n_ft": k})) for k in (1, 2)]
    with pytest.raises(ValueError, match="different numbers of embedder layers"):
        FramesEnsemble(ft, ["a", "b"])
    assert FramesEnsemble([ft[0], members[0]], ["a", "m"]).cfg is ft[0].cfg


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


def test_members_that_disagree_make_a_confident_plan_uncertain():
    from instruct2act.parser.decode import Decoded
    from instruct2act.parser.inference import is_uncertain

    sure = Decoded([], ["retract()"], [0.99], 0.99)
    assert not is_uncertain(sure)
    assert is_uncertain(Decoded([], ["retract()"], [0.99], 0.99, agree=False))
    assert is_uncertain(Decoded([], ["retract()"], [0.3], 0.99))
    assert not is_uncertain(Decoded([], ["retract()"], [0.3], 0.99), threshold=0.2)


def _shipped_accuracy(split_file, minimum):
    from instruct2act.parser.bench import evaluate, metrics
    from instruct2act.parser.embedder import Embedder
    from instruct2act.parser.inference import default_model
    from instruct2act.parser.model import top_layers

    rows = [json.loads(line) for line in Path(split_file).read_text().splitlines() if line.strip()]
    model, meta = load_checkpoint(weights_file(default_model(), WEIGHTS))
    emb = Embedder().encode([r["instruction"] for r in rows], top=top_layers(model))
    m = metrics([r["plan"] for r in rows], evaluate(model, emb, rows))
    assert m["exact_plan_accuracy"] >= minimum, m


def test_shipped_weights_on_the_test_split():
    _shipped_accuracy(DATA / "test.jsonl", 0.89)  # measured 0.911 (0.914 in parse, clause check included; target 0.97)


def test_shipped_weights_on_the_dev_set():
    # measured 0.975 with the shipped ensemble (0.983 in parse, clause check included; target 0.95)
    _shipped_accuracy(dev_set_path(), 0.95)


def test_plain_chains_probe_is_valid_and_runs_on_the_shipped_default(capsys):
    from instruct2act.parser.research import plain_chains

    probe = plain_chains.rows()
    assert len(probe) == len({s for _, s, _ in probe}) == 552
    for _, _, plan in probe:
        validate_plan(plan)
    assert plain_chains.main(["--show", "1", "--threads", "1", "--no-clause-check"]) == 0
    assert plain_chains.main(["--show", "1", "--threads", "1"]) == 0
    whole, checked = (float(x) for x in re.findall(r": ([\d.]+) % of 552 exact", capsys.readouterr().out))
    # a diagnostic, not a target: the default's whole readings 90.8 %, with the clause check 100 %
    assert whole >= 85.0 and checked >= 98.0 and checked >= whole
    it = plain_chains.it_rows()
    assert len(it) == len({s for _, s, _ in it}) == 88
    for _, _, plan in it:
        validate_plan(plan)
    assert plain_chains.main(["--it", "--show", "0", "--threads", "1", "--no-clause-check"]) == 0
    assert plain_chains.main(["--it", "--show", "0", "--threads", "1"]) == 0
    whole, checked = (float(x) for x in re.findall(r": ([\d.]+) % of 88 exact", capsys.readouterr().out))
    # the whole readings drop a task of a third of them (64.8 %); with "it" resolved, 100 %
    assert checked >= 95.0 and checked > whole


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
        m = res["models"][name]
        assert 0 <= m["uncertain_rate"] <= 1
        for k in ("errors_flagged", "exact_when_confident"):
            assert m[k] is None or 0 <= m[k] <= 1
    assert (tmp_path / "confusion_matrix.png").exists()
    printed = capsys.readouterr().out
    assert "exact" in printed and "wrong plans by kind" in printed
    # the error table counts every wrong plan of the default once
    wrong = 12 - round(12 * res["models"][res["default_model"]]["exact_plan_accuracy"])
    assert sum(n for cats in res["errors"]["test"].values() for n in cats.values()) == wrong
    assert res["clause_check"] is True and res["weights"] == "fp16"
    # the fp16 matrices the parse runs are still counted as the model's parameters
    assert res["models"]["lstm"]["params"] == load_checkpoint(tmp_path / "lstm.pt")[0].n_params()
    assert bench.main(["--weights", str(tmp_path), "--limit", "12", "--no-timing", "--json", str(out),
                       "--out", str(tmp_path), "--threads", "1", "--models", "lstm", "--no-clause-check",
                       "--fp32"], "bench parser") == 0
    res32 = json.loads(out.read_text())
    assert res32["clause_check"] is False and res32["weights"] == "fp32"
    assert res32["models"]["lstm"]["params"] == res["models"]["lstm"]["params"]


def test_error_kinds_name_what_is_wrong_with_a_plan():
    from instruct2act.parser.bench import error_kind
    from instruct2act.parser.grammar import Frame, chain_steps

    pp = Frame("pick_place", {"o": "can", "d": "box"})
    give = Frame("give", {"o": "apple"})
    stir = Frame("stir", {"t": "spoon", "c": "mug"})
    assert error_kind(chain_steps([pp]), chain_steps([pp])) is None
    assert error_kind(chain_steps([pp]), []) == "refused a supported request"
    assert error_kind([], chain_steps([pp])) == "acted on an unsupported one"
    assert error_kind(chain_steps([pp, give]), chain_steps([pp])) == "a task dropped"
    assert error_kind(chain_steps([give]), chain_steps([give, give])) == "a task added"
    assert error_kind(chain_steps([pp, give]), chain_steps([give, pp])) == "tasks in the wrong order"
    assert error_kind(chain_steps([pp]), chain_steps([stir])) == "a wrong task"
    assert error_kind(chain_steps([pp]), chain_steps([Frame("pick_place", {"o": "can", "d": "?"})])) \
        == "'?' where the object is named"
    assert error_kind(chain_steps([Frame("give", {"o": "?"})]), chain_steps([give])) == "an object where '?' was due"
    assert error_kind(chain_steps([pp]), chain_steps([Frame("pick_place", {"o": "can", "d": "tray"})])) \
        == "a wrong object"


def test_train_named_members_and_ensemble_smoke(tmp_path, capsys):
    from instruct2act.parser import train
    from instruct2act.parser.research import default_rule
    from instruct2act.parser.inference import Parser

    for seed in (0, 1):
        assert train.main(["--arch", "i2a_frames", "--name", f"f{seed}", "--seed", str(seed), "--epochs", "1",
                           "--limit", "48", "--out", str(tmp_path), "--no-progress", "--threads", "1"],
                          "train parser") == 0
    assert train.main(["--ensemble", "ens", "f0", "f1", "--limit", "48", "--out", str(tmp_path)],
                      "train parser") == 0
    log = json.loads((tmp_path / "train_log.json").read_text())
    assert log["ens"]["members"] == ["f0", "f1"] and 0 <= log["ens"]["val_exact_plan_accuracy"] <= 1
    assert log["f1"]["seed"] == 1 and (tmp_path / "DEFAULT").read_text().strip() in log
    r = Parser(tmp_path / f"ens{ENSEMBLE_SUFFIX}").parse("put the can in the box")
    validate_plan(r.plan, unsupported=r.unsupported)
    # every model is scored on the selection split too, which chooses the default with validation
    assert all(0 <= log[k]["select_exact_plan_accuracy"] <= 1 for k in ("f0", "f1", "ens"))
    # --rescore scores a model whose log entry is gone, and re-chooses the default
    log.pop("f1")
    (tmp_path / "train_log.json").write_text(json.dumps(log))
    assert train.main(["--rescore", "f1", "--limit", "24", "--out", str(tmp_path)], "train parser") == 0
    log = json.loads((tmp_path / "train_log.json").read_text())
    assert log["f1"]["seed"] == 1 and 0 <= log["f1"]["select_exact_plan_accuracy"] <= 1
    assert (tmp_path / "DEFAULT").read_text().strip() == max(log, key=lambda k: default_rule.rank_key(log[k]))
    with pytest.raises(train.DataError, match="no trained model nope"):
        train.main(["--rescore", "nope", "--out", str(tmp_path)], "train parser")
    with pytest.raises(train.DataError, match="no trained model nope"):
        train.main(["--ensemble", "bad", "f0", "nope", "--out", str(tmp_path)], "train parser")
    with pytest.raises(train.DataError, match="exactly one --arch"):
        train.main(["--arch", "lstm", "bilstm", "--name", "x", "--out", str(tmp_path)], "train parser")


def test_fused_informal_forms_are_read_as_the_words_they_stand_for():
    from instruct2act.parser.embedder import informal
    from instruct2act.parser.inference import Parser

    assert informal("Gimme the can, lemme see") == "give me the can, let me see"
    assert informal("the gimmel and the lemmey stay") == "the gimmel and the lemmey stay"   # whole words only
    give = Frame("give", {"o": "can"}).steps()
    assert Parser(threads=1).parse("gimme the can").plan == give   # was out of domain: "gi ##mme"


def test_vague_nouns_and_a_vessel_said_by_its_contents_are_read_as_the_material_says_them():
    from instruct2act.parser.embedder import informal
    from instruct2act.parser.inference import Parser

    assert informal("put the uh thingy on the tray") == "put the uh thing on the tray"
    assert informal("pour the tea in the cup into the bowl") == "pour the tea from the cup into the bowl"
    assert informal("pour the milk in the bowl") == "pour the milk in the bowl"           # "in" is where it goes
    assert informal("stir the soup in the cup but pour the glass into it") == "stir the soup in the cup but pour the glass into it"
    # a self-correction replaces what it corrects; an afterthought after "I mean", or "no rush", corrects nothing
    assert informal("put the can on the tray, no wait, on the plate") == "put the can on the plate"
    assert informal("put the mug, sorry, the glass on the tray") == "put the glass on the tray"
    assert informal("put the can on the tray uh on the plate") == "put the can on the plate"   # said without commas
    assert informal("put the tumbler on the left") == "put the tumbler on the left"
    assert informal("stir this bowl with your spoon, i mean the deep dish") == "stir this bowl with your spoon, i mean the deep dish"
    assert informal("put the can on the tray, no rush") == "put the can on the tray"   # a tail, dropped
    # markers after a full stop, several together, with fillers; "I mean" another object not said before
    assert informal("give me the spoon. actually, make that the marker") == "give me the marker"
    assert informal("pass me the bowl, er, no, the plate") == "pass me the plate"
    assert informal("put the marker in the box. no, on the tray") == "put the marker on the tray"
    assert informal("put the apple in the box, I mean the bowl") == "put the apple in the bowl"
    assert informal("put the can in the bin, i mean the crate") == "put the can in the bin, i mean the crate"
    assert informal("put the cup on the tray. no rush") == "put the cup on the tray."
    # a closing bare stir stirs what was just filled
    assert informal("pour the milk into the bowl and stir") == "pour the milk into the bowl and stir it"
    assert informal("stir") == "stir"
    # fillers between commas are dropped; a determiner with fillers alone names nothing
    assert informal("put the, like, thing on the tray") == "put the thing on the tray"
    assert informal("give me the um") == "give me that" and informal("put the um the er on the tray") == "put that on the tray"
    assert informal("put the um can on the tray") == "put the um can on the tray"
    p = Parser(threads=1)
    assert p.parse("put the thingy on the tray").plan == Frame("pick_place", {"o": "?", "d": "tray"}).steps()  # was an apple
    assert p.parse("pour the water in the glass into the mug").plan == Frame("pour", {"o": "glass", "c": "mug"}).steps()
    assert p.parse("give me the um").plan == Frame("give", {"o": "?"}).steps()   # was the sponge
    # a stirred drink with no vessel said is in the vessel the material names by it; one said stays
    assert informal("stir my tea") == "stir my cup of tea" and informal("give the coffee a stir") == "give the coffee cup a stir"
    assert informal("stir the tea in the glass") == "stir the tea in the glass"
    assert informal("stir the soup") == "stir the soup"   # left to the networks
    assert informal("give the soup a good stir") == "give the soup bowl a good stir"
    mug = Frame("stir", {"t": "spoon", "c": "mug"}).steps()
    assert p.parse("stir my tea").plan == mug and p.parse("stir the coffee please").plan == mug   # were unsupported and a bowl
    assert p.parse("stir the tea in the glass").plan == Frame("stir", {"t": "spoon", "c": "glass"}).steps()


def test_what_is_not_wanted_and_why_are_dropped_before_reading():
    from instruct2act.parser.embedder import informal, unwrapped
    from instruct2act.parser.inference import Parser

    assert informal("don't give me the mug, give me the glass") == "give me the glass"
    assert informal("I don't need the apple, just hand me the can") == "hand me the can"
    assert informal("do not put the apple on the plate, put it in the bowl") == "put the apple in the bowl"
    assert informal("put the can in the box, but don't forget to wipe the table") == "put the can in the box, then wipe the table"
    assert informal("hand me the sponge so I can clean up") == "hand me the sponge"
    assert informal("lift the tin so i can see it") == "lift the tin so i can see it"   # the material's own pick-up
    assert informal("tilt the bottle over the mug") == "pour the bottle into the mug"   # the primitives' words
    assert informal("pour me a glass of water") == "pour a glass of water"   # the person poured for is no vessel
    assert informal("the tray is on the table. put the mug on the tray") == "put the mug on the tray"   # context only
    assert informal("i spilled some juice, could you wipe the table") == "could you wipe the table"   # said with a comma
    assert informal("i want the apple, please put the can in the box") == "i want the apple, please put the can in the box"
    # where an object is, said in a relative clause, only describes it; said last in a put, it may be where it goes
    assert informal("put the apple that's in the bowl on the plate") == "put the apple on the plate"
    assert informal("hand me the box with the apple in it") == "hand me the box"
    assert informal("pick up the can that's on the tray") == "pick up the can"
    assert informal("put the apple that's in the bowl") == "put the apple that's in the bowl"
    assert informal("pour the tea that's in the cup into the bowl") == "pour the tea from the cup into the bowl"
    # an object said first with where it is, then pointed back to: where it is says which one, not where it goes
    assert informal("the can on the tray, put it in the box") == "the can, put it in the box"
    assert informal("the mug that's by the bowl - could you give it to me") == "the mug - could you give it to me"
    assert informal("the can on the tray, the apple in the bowl") == "the can on the tray, the apple in the bowl"
    assert informal("the can on the tray, then hand it to me") == "the can on the tray, then hand it to me"   # a put first
    assert informal("the apple and the can, put them in the box") == "put the apple and the can in the box"
    assert informal("put it in the box, the can") == "put the can in the box"   # the object said after "it"
    assert informal("pick up the can and put it in the box, the big one") == \
        "pick up the can and put it in the box, the big one"   # "it" is the can; the tail only describes it
    assert informal("not the glass, the mug, hand it to me") == "the mug, hand it to me"
    assert informal("not the spoon, give me the pen instead") == "give me the pen instead"
    assert informal("not the spoon, give it to me") == "not the spoon, give it to me"   # it points back: left
    assert informal("move the marker on the plate to the box") == "move the marker to the box"
    assert informal("move the bottle on the left to the bowl") == "move the bottle on the left to the bowl"
    assert informal("put the mug on the tray to the left of the bowl") == "put the mug on the tray to the left of the bowl"
    assert informal("grab me the apple") == "get me the apple" and informal("grab her mug") == "grab her mug"
    # the request is read inside what wraps it
    assert unwrapped("okay, put it in the box, the can please.") == ("okay, ", "put it in the box, the can", " please.")
    assert unwrapped("put the can in the box") == ("", "put the can in the box", "")
    assert unwrapped("i need you to wipe the table") == ("i need you to ", "wipe the table", "")
    assert informal("okay, the can on the tray, put it in the box") == "the can, put it in the box"
    assert informal("please, the can on the tray, put it in the box") == "please, the can, put it in the box"
    assert informal("please put it in the box, the can please") == "please put the can in the box please"
    assert informal("my cup should be on the tray, then give it to me") == "my cup should be on the tray, then give it to me"
    assert informal("there's a can on the table. put it in the box") == "there's a can on the table. put it in the box"
    assert informal("pour her drink bottle into the glass") == "pour her drink bottle into the glass"
    assert informal("grasp the mug, move it to the tray and release it") == "grasp the mug, move it to the tray"
    assert informal("don't drop it") == "don't drop it" and informal("if you don't mind, wipe the table") == \
        "wipe the table"   # a lead that asks nothing, not a clause of what is not wanted
    p = Parser(threads=1)
    assert p.parse("wipe the table if you don't mind").plan == Frame("clean", {"t": "sponge", "s": "table"}).steps()
    assert p.parse("don't give me the mug, give me the glass").plan == Frame("give", {"o": "glass"}).steps()   # was both
    assert p.parse("the mug on the tray, give it to me").plan == Frame("give", {"o": "mug"}).steps()   # was a put
    assert p.parse("the apple and the can, put them in the box").plan == chain_steps(   # was the apple alone
        [Frame("pick_place", {"o": "apple", "d": "box"}), Frame("pick_place", {"o": "can", "d": "box"})])
    assert p.parse("put the spoon in the mug so i can stir my tea").plan == \
        Frame("pick_place", {"o": "spoon", "d": "mug"}).steps()   # was a stir


def test_a_greeting_a_pause_and_a_demonstrative_change_no_reading():
    """A greeting before the request, a filler set off by commas, and "that" or "this" for "the" leave
    the plan as the plain request's (each had changed some probe sentences' plans)."""
    from instruct2act.parser.embedder import informal, unpaused, unwrapped
    from instruct2act.parser.inference import Parser

    assert informal("hello again. put the can in the box") == "put the can in the box"
    assert informal("good morning robot! wipe the table please") == "wipe the table please"
    assert informal("hello") == "hello" and informal("hi there") == "hi there"   # a greeting alone is none
    assert unwrapped("hi, hand me the cup") == ("hi, ", "hand me the cup", "")
    assert unpaused("pour, um, water into the glass, er, then stir it") == "pour, water into the glass, then stir it"
    assert unpaused("hand um, me the cup") == "hand me the cup"
    assert unpaused("put the, um, thing on the tray") == "put the, um, thing on the tray"   # informal's own rule
    assert informal("put the, um, thing on the tray") == "put the thing on the tray"
    assert informal("alright, um, pick up the apple") == "pick up the apple"   # discourse markers alone
    assert informal("could you, um, pick up the apple") == "could you, um, pick up the apple"   # as trained
    assert informal("move that marker on the plate to the box") == "move that marker to the box"
    # a first phrase that only says when, and the politeness said after, wrap the request too
    assert unwrapped("before we finish up, pour milk into the bowl") == ("before we finish up, ", "pour milk into the bowl", "")
    assert unwrapped("before you wipe the table, put the can in the box")[0] == ""   # a task said first
    assert unwrapped("once it's ready, give it to me")[0] == ""   # it points to a thing
    assert unwrapped("put the can on the tray, no wait, on the plate if you don't mind") == \
        ("", "put the can on the tray, no wait, on the plate", " if you don't mind")
    assert unwrapped("put the spoon in the mug, no rush.")[2] == ", no rush."
    p = Parser(threads=1)
    give = Frame("give", {"o": "mug"}).steps()
    assert p.parse("hello again. the can is on the table. put it in the box").plan == \
        Frame("pick_place", {"o": "can", "d": "box"}).steps()   # was a put on the table
    assert p.parse("hi there, could you hand me the mug?").plan == give
    assert p.parse("pour um, water into the mug, stir it, then give it to me").plan == chain_steps(
        [Frame("pour", {"o": "bottle", "c": "mug"}), Frame("stir", {"c": "mug", "t": "spoon"}),
         Frame("give", {"o": "mug"})])   # the give had been dropped
    assert p.parse("give um, me the table").plan == []   # the table is no thing to carry, paused or not
    assert p.parse("move that marker on the plate to the box").plan == \
        Frame("pick_place", {"o": "marker", "d": "box"}).steps()   # was a put on the plate
    assert p.parse("before we finish up, pour milk into the bowl, and then put the bowl on the tray").plan == \
        chain_steps([Frame("pour", {"o": "bottle", "c": "bowl"}),
                     Frame("pick_place", {"o": "bowl", "d": "tray"})])   # the bottle had gone on the tray
    assert p.parse("put the can on the tray, no wait, on the plate if you don't mind").plan == \
        Frame("pick_place", {"o": "can", "d": "plate"}).steps()   # the correction had been missed


def test_a_trained_ramble_lead_a_list_of_three_clauses_and_a_put_back_after_a_pour():
    """A trained ramble lead ("one more thing, ", "right then, ", "my hands are full, so ") wraps the
    request as "okay, " does; three clauses said with commas alone are a list of three; a whole reading
    of a pour alone gives way to clauses that put the poured vessel back (each had changed probe plans)."""
    from instruct2act.parser.clauses import splits
    from instruct2act.parser.embedder import unwrapped
    from instruct2act.parser.inference import Parser

    assert unwrapped("one more thing, stir the mug")[:2] == ("one more thing, ", "stir the mug")
    assert unwrapped("right then, pour water in the mug and stir it")[0] == "right then, "   # "then" no connective
    assert unwrapped("so basically wipe the table")[0] == "so basically "
    assert unwrapped("my hands are full, so pour water into the glass")[0] == "my hands are full, so "
    assert unwrapped("the glass is empty, so fill it")[0] == ""   # it names a thing: the context rule's
    assert unwrapped("put the can in the box so i can reach it")[0] == ""   # a task said first
    assert unwrapped("would you be so kind as to wipe the table")[1] == "wipe the table"   # trained openings
    assert unwrapped("any chance you could hand me the cup")[1] == "hand me the cup"
    assert unwrapped("put it in the box, that's all") == ("", "put it in the box", ", that's all")   # trained tails
    assert unwrapped("hand me the cup before i forget")[2] == " before i forget"
    assert unwrapped("give me the ok sign")[2] == ""   # "ok" only as a tail
    assert unwrapped("put the can in the box please and thank you")[2] == " please and thank you"
    assert unwrapped("put the can in the box real quick, thanks robot")[1] == "put the can in the box"
    assert unwrapped("it's a bit of a mess here, take the can off the tray")[1] == "take the can off the tray"
    assert unwrapped("hmm, let me think... wipe the table")[1] == "wipe the table"
    assert unwrapped("you should put the can in the box")[0] == "you should "
    assert unwrapped("good job, wipe the table")[0] == ""   # "good, " only alone
    # the networks read the request without a lead that asks nothing and a tail's words besides the thanks
    from instruct2act.parser.embedder import informal

    assert informal("one more thing, stir the mug") == "stir the mug"
    assert informal("robot, could you stir the mug") == "robot, could you stir the mug"   # as trained
    assert informal("nab the tray for me please") == "nab the tray for me please"   # "for me" may ask for a give
    assert informal("pls wipe the table") == "pls wipe the table" and informal("anyway, wipe the table") == "wipe the table"
    assert informal("hand me the cup, that would be great!") == "hand me the cup!"
    assert informal("give it to me when you can, thanks") == "give it to me, thanks"
    assert splits("wipe the table, give me the can, put the apple in the box")[0] == \
        ["wipe the table", "give me the can", "put the apple in the box"]
    p = Parser(threads=1)
    wipe, can, apple = Frame("clean", {"t": "sponge", "s": "table"}), Frame("give", {"o": "can"}), \
        Frame("pick_place", {"o": "apple", "d": "box"})
    assert p.parse("wipe the table, give me the can, put the apple in the box, thanks a lot").plan == \
        chain_steps([wipe, can, apple])   # two tasks had been dropped
    assert p.parse("one more thing, stir the mug, hand it to me, then wipe the table").plan == chain_steps(
        [Frame("stir", {"c": "mug", "t": "spoon"}), Frame("give", {"o": "mug"}), wipe])   # the wipe had been dropped
    assert p.parse("fill up the mug with coffee, then please put the bottle back on the tray").plan == \
        Frame("pour_put", {"o": "bottle", "c": "mug", "d": "tray"}).steps()   # the put had been dropped
    assert p.parse("okay so um i spilled some juice, could you wipe the table and then, uh, pass me the cup").plan == \
        chain_steps([wipe, Frame("give", {"o": "mug"})])   # the clauses had read the spill as a wipe too


def test_the_shipped_parser_reads_trained_chains_said_out_of_order_and_as_sentences():
    """Chains with trained connectives that the whole readings had got wrong: said out of the order done,
    as sentences, with a pour whose vessel no clause puts away."""
    from instruct2act.parser.inference import Parser

    p = Parser(threads=1)
    wipe, stir = Frame("clean", {"t": "sponge", "s": "table"}), Frame("stir", {"t": "spoon", "c": "bowl"})
    can, marker = Frame("pick_place", {"o": "can", "d": "tray"}), Frame("give", {"o": "marker"})
    pour, apple = Frame("pour", {"o": "bottle", "c": "mug"}), Frame("pick_place", {"o": "apple", "d": "bowl"})
    assert p.parse("stir the bowl and then put the can on the tray, but first wipe the table").plan == \
        chain_steps([wipe, stir, can])
    assert p.parse("stir the bowl after you've wiped the table and given me the marker").plan == \
        chain_steps([wipe, marker, stir])
    assert p.parse("clean the counter. stir the bowl. put the apple in the bowl, thanks").plan == \
        chain_steps([wipe, stir, apple])
    assert p.parse("wipe the table, pour the water into the mug and then put the apple in the bowl").plan == \
        chain_steps([wipe, pour, apple])
    # a `?` of the whole reading that a clause's "it" says gives way; "a wipe" the deed names no tool
    assert p.parse("pick up the sponge, wipe the table with it, and after that put it in the box").plan == \
        chain_steps([wipe, Frame("pick_place", {"o": "sponge", "d": "box"})])
    assert p.parse("the bench needs a wipe, then pass it to grandma").plan == chain_steps([wipe, Frame("give", {"o": "?"})])


def test_fast_encoder_matches_transformers():
    from instruct2act.parser.embedder import Embedder

    texts = ["put the can in the box", "Could you, um, pour some water into the mug?!", "wipe " * 400]
    (sa, ta), (sb, tb) = Embedder().encode(texts), Embedder(fast=True).encode(texts)
    assert np.abs(sa - sb).max() < 1e-4
    for x, y in zip(ta, tb):
        assert x.shape == y.shape and np.abs(x.astype(np.float32) - y.astype(np.float32)).max() < 2e-3
    assert len(ta[2]) == 256  # truncated to the embedder's window


def test_half_linear_is_the_linear_of_its_fp16_rounded_weight(monkeypatch):
    """Both paths of HalfLinear (fbgemm's fp16-weight kernel, and fp32 sums of the same rounded
    weights where fbgemm cannot run) give the fp32 product of the fp16-rounded matrix."""
    import instruct2act.parser.model as M

    torch.manual_seed(0)
    lin = torch.nn.Linear(48, 40)
    x = torch.randn(2, 7, 48)
    want = torch.nn.functional.linear(x, lin.weight.half().float(), lin.bias)
    fast = M.HalfLinear(lin.weight, lin.bias)
    monkeypatch.setattr(M, "_prepack_fp16", lambda w, b: None)
    plain = M.HalfLinear(lin.weight, lin.bias)
    assert plain.packed is None and plain.weight.dtype == torch.float32
    with torch.inference_mode():
        for m in (fast, plain):
            assert m(x).shape == (2, 7, 40) and (m(x) - want).abs().max() < 1e-5
        # rounding the weights moves the product, but only at fp16's precision
        assert 0 < (want - lin(x)).abs().max() < 5e-3


def test_half_weights_keep_an_encoder_layer_and_a_frames_network():
    """half_weights swaps every nn.Linear (an EncoderLayer's q, k and v become one matrix),
    leaves nn.MultiheadAttention's own matrices alone, and changes the outputs only at fp16's
    precision."""
    import copy

    from instruct2act.parser.model import EncoderLayer, HalfLinear, half_weights

    torch.manual_seed(0)
    layer = EncoderLayer(64, 4, 128).eval()
    x, mask = torch.randn(2, 9, 64), torch.ones(2, 9, dtype=torch.bool)
    mask[1, 6:] = False
    half = half_weights(copy.deepcopy(layer))
    assert isinstance(half.qkv, HalfLinear) and not hasattr(half, "query")
    with torch.inference_mode():
        d = (half(x, mask) - layer(x, mask))[mask].abs().max()
    assert 0 < d < 1e-2
    m = build(ParserConfig(arch="i2a_frames", **SMALL)).eval()
    h = half_weights(copy.deepcopy(m))
    assert not any(type(c) is torch.nn.Linear for c in h.modules()
                   if not isinstance(c, torch.nn.modules.linear.NonDynamicallyQuantizableLinear))
    assert isinstance(h.decoder.layers[0].self_attn, torch.nn.MultiheadAttention)
    xb = collate(np.random.default_rng(0).normal(size=(2, 32)).astype(np.float32),
                 [np.random.default_rng(i).normal(size=(n, 64)).astype(np.float16) for i, n in enumerate((5, 8))])
    (ta, sa), (tb, sb) = m.predict(xb), h.predict(xb)
    assert (ta - tb).abs().max() < 1e-2 and (sa.exp() - sb.exp()).abs().max() < 1e-2


def test_the_parsers_fp16_weights_give_the_fp32_plans():
    """`instruct2act parse` runs the shipped ensemble and the embedder with fp16 weight matrices;
    on validation rows it gives the plans of the fp32 computation the weights were trained in."""
    from instruct2act.parser.inference import Parser
    from instruct2act.parser.train import load_jsonl

    rows = [r["instruction"] for r in load_jsonl(DATA / "val.jsonl")][::15]
    fp32, half = Parser(half=False), Parser()
    assert half.embedder.variant == "fp16w" and fp32.embedder.variant == ""
    a, b = fp32.parse_many(rows), half.parse_many(rows)
    assert [r.plan for r in a] == [r.plan for r in b]
    assert max(abs(x - y) for r, q in zip(a, b) for x, y in zip(r.step_confidence, q.step_confidence)) < 0.05
    (ea, _), (eb, _) = fp32.embedder.encode(rows[:5]), half.embedder.encode(rows[:5])
    assert 0 < np.abs(ea - eb).max() < 1e-2


def test_fine_tuned_layers_start_as_the_embedders_own():
    """Before training, i2a_frames_ft's copy of the embedder's last two layers turns the hidden
    state entering them into the embedder's own output (both encoder paths), so it starts
    from exactly the frozen features the other models read."""
    from instruct2act.parser.embedder import Embedder
    from instruct2act.parser.model import top_layers

    texts = ["put the can in the box", "whisk the milk in the mug, then hand me the tray please"]
    slow, fast = Embedder(), Embedder(fast=True)
    m = build(ParserConfig(arch="i2a_frames_ft", d=slow.dim, n_ft=2))
    m.init_from_embedder(slow.path)
    assert top_layers(m) == 2 and m.n_params() > 3.5e6  # two 1.77 M-parameter layers
    for e in (slow, fast):
        _, toks = e.encode(texts, top=2)
        assert all(t.shape[1] == 3 * e.dim for t in toks)
        x = collate(np.zeros((2, e.dim)), toks)
        with torch.no_grad():
            feats = m.token_features(x)
        final = x["tokens"][..., :2 * e.dim]
        assert (feats - final)[x["mask"]].abs().max() < 2e-2  # fp16 features
    # the copy replaced the random initialisation
    assert not torch.equal(m.top[0].query.weight, build(ParserConfig(arch="i2a_frames_ft", d=slow.dim,
                                                                       n_ft=2)).top[0].query.weight)
    with pytest.raises(ValueError, match="hidden state entering"):
        m.token_features(collate(np.zeros((2, e.dim)), e.encode(texts)[1]))


def test_train_fine_tuned_smoke(tmp_path):
    from instruct2act.parser import train
    from instruct2act.parser.inference import Parser

    assert train.main(["--arch", "i2a_frames_ft", "--extra", "0", "--epochs", "1", "--limit", "48",
                       "--out", str(tmp_path), "--no-progress", "--threads", "1"], "train parser") == 0
    model, meta = load_checkpoint(tmp_path / "i2a_frames_ft.pt")
    assert meta["ft_layers"] == 2 and model.cfg.n_ft == 2 and model.cfg.ft_heads == 12
    r = Parser(tmp_path / "i2a_frames_ft.pt").parse("put the can in the box")
    validate_plan(r.plan, unsupported=r.unsupported)
    with pytest.raises(train.DataError, match="--pseudo-verbs changes only generated rows"):
        train.main(["--arch", "lstm", "--pseudo-verbs", "0.3", "--limit", "8", "--out", str(tmp_path)], "train parser")
    with pytest.raises(train.DataError, match="--pseudo-verbs is a share"):
        train.main(["--arch", "i2a_frames_ft", "--pseudo-verbs", "2", "--out", str(tmp_path)], "train parser")
    with pytest.raises(train.DataError, match="--pseudo-connectives changes only generated rows"):
        train.main(["--arch", "lstm", "--pseudo-connectives", "0.3", "--limit", "8", "--out", str(tmp_path)],
                   "train parser")
    with pytest.raises(train.DataError, match="--pseudo-connectives is a share"):
        train.main(["--arch", "i2a_frames_ft", "--pseudo-connectives", "-1", "--out", str(tmp_path)], "train parser")
    with pytest.raises(train.DataError, match="--mid-politeness changes only generated rows"):
        train.main(["--arch", "lstm", "--mid-politeness", "0.2", "--limit", "8", "--out", str(tmp_path)],
                   "train parser")
    with pytest.raises(train.DataError, match="--ft-layers"):
        train.main(["--arch", "i2a_frames_ft", "--ft-layers", "9", "--limit", "8", "--out", str(tmp_path)],
                   "train parser")


def test_default_is_chosen_on_validation_and_selection_alike(tmp_path):
    from instruct2act.parser.research.default_rule import choose_default

    def entry(val_ok, sel_ok, nll):  # 100 validation and 100 selection rows, the first ones right
        return {"val_exact_plan_accuracy": val_ok / 100, "val_correct": "1" * val_ok + "0" * (100 - val_ok),
                "select_exact_plan_accuracy": sel_ok / 100, "select_correct": "1" * sel_ok + "0" * (100 - sel_ok),
                "val_nll": nll}

    log = {"leader": entry(100, 90, 0.05), "close": entry(100, 86, 0.01), "far": entry(100, 70, 0.001)}
    # "close" is right on 4 rows fewer than the leader and on none more: not significant
    # (p = 1/16), so the two are equals and the better validation fit of "close" wins;
    # "far" fits validation best of all but generalises significantly worse
    assert choose_default(log, tmp_path) == "close"
    assert (tmp_path / "DEFAULT").read_text().strip() == "close"
    log["close"] = entry(100, 84, 0.01)  # 6 rows fewer: p = 1/64
    assert choose_default(log, tmp_path) == "leader"
    log["fits"] = entry(100, 89, 0.0)  # one row below the leader, the best validation fit
    assert choose_default(log, tmp_path) == "fits"
    # "reads" now leads (validation counts as much as selection: mean 0.98), but it is right
    # on 11 rows more than "fits" and 4 fewer (p = 0.06): "fits" stays the default
    log["reads"] = entry(96, 100, 0.5)
    assert choose_default(log, tmp_path) == "fits"
    log["reads"] = entry(99, 100, 0.5)  # 11 more, 1 fewer: significant
    assert choose_default(log, tmp_path) == "reads"
    # a model never scored on the selection split does not compete with those that were
    log["old"] = {"val_exact_plan_accuracy": 1.0, "val_nll": 0.0}
    assert choose_default(log, tmp_path) != "old"
    assert choose_default({"old": log["old"], "other": {"val_exact_plan_accuracy": 0.9}}, tmp_path) == "old"


def test_generalisation_split_never_meets_its_training_rows():
    import re

    from instruct2act.parser.research.holdouts import generate_generalisation, uses_broad

    train, held = generate_generalisation(300, 60, seed=0)
    assert len(train) == 300 and len(held) == 60
    assert not any(uses_broad(r) for r in train) and all(uses_broad(r) for r in held)
    key = lambda r: re.sub(r"[^a-z ]", "", r["instruction"].lower())  # noqa: E731
    assert not {key(r) for r in train} & {key(r) for r in held}
    for r in held:
        validate_plan(r["plan"], unsupported=r["unsupported"])


def test_verb_holdout_split_keeps_its_verb_families_out_of_training():
    import re

    from instruct2act.parser.research.holdouts import VERB_HOLDOUT, generate_verb_holdout, without_verb_holdout

    names = set(VERB_HOLDOUT.values())
    fams = lambda r: set(re.split(r"[|/+]", r["family"]))  # noqa: E731
    train, held = generate_verb_holdout(400, 80, seed=0, pseudo=0.2)
    assert len(train) == 400 and len(held) == 80
    assert not any(fams(r) & names for r in train)
    assert all(r["family"].split("/")[0] in names and r["category"] in VERB_HOLDOUT for r in held)
    split = [json.loads(line) for line in (DATA / "train.jsonl").read_text().splitlines()]
    kept = without_verb_holdout(split)
    assert 0 < len(kept) < len(split) and not any(fams(r) & names for r in kept)
    # the held-out verbs themselves never occur in the training rows
    words = {w for r in train + kept for w in re.findall(r"[a-z]+", r["instruction"].lower())}
    assert not words & {"raise", "toss", "fetch", "fetched", "fetching", "tossed"}
    for r in held:
        validate_plan(r["plan"], unsupported=r["unsupported"])


def test_connective_holdout_split_keeps_its_connectives_out_of_training():
    import re

    from instruct2act.parser.research.holdouts import (CONNECTIVE_HOLDOUT, generate_connective_holdout,
                                                       without_connective_holdout)

    names = set(CONNECTIVE_HOLDOUT)
    fams = lambda r: set(re.split(r"[|/+]", r["family"]))  # noqa: E731
    train, held = generate_connective_holdout(400, 60, seed=0, pseudo=0.2, pseudo_conn=0.5)
    assert len(train) == 400 and len(held) == 60
    assert not any(fams(r) & names for r in train)
    assert any("madeup" in fams(r) or "madeup3" in fams(r) for r in train)
    assert all(r["family"].split("/")[0].split("|")[-1] in names and r["category"] in ("chain2", "chain3")
               for r in held)
    split = [json.loads(line) for line in (DATA / "train.jsonl").read_text().splitlines()]
    kept = without_connective_holdout(split)
    assert 0 < len(kept) < len(split) and not any(fams(r) & names for r in kept)
    # their cue words never occur in the training rows
    words = {w for r in train + kept for w in re.findall(r"[a-z]+", r["instruction"].lower())}
    assert not words & {"followed", "finally"}
    for r in held:
        validate_plan(r["plan"], unsupported=r["unsupported"])


def test_generalisation_bench_smoke(tmp_path, capsys):
    from instruct2act.parser.research import generalisation

    out, err = tmp_path / "gen.json", tmp_path / "errors.jsonl"
    assert generalisation.main(["--arch", "i2a_frames", "i2a_frames_ft", "--limit", "48", "--extra", "64",
                                "--eval", "24", "--epochs", "1", "--threads", "1", "--no-progress",
                                "--json", str(out), "--errors", str(err)], "bench parser-generalisation") == 0
    res = json.loads(out.read_text())
    assert res["n_generalisation"] == 24 and res["n_train"] == 48 + 64
    assert set(res["models"]) == {"i2a_frames", "i2a_frames_ft", "i2a_frames+i2a_frames_ft"}
    assert all(0 <= m["generalisation_exact"] <= 1 for m in res["models"].values())
    # the error file holds exactly each model's wrong rows
    errors = [json.loads(line) for line in err.read_text().splitlines()]
    for name, m in res["models"].items():
        wrong = [e for e in errors if e["model"] == name]
        assert len(wrong) == round(24 * (1 - m["generalisation_exact"]))
        assert all(e["predicted"] != e["plan"] for e in wrong)
    assert "generalisation exact" in capsys.readouterr().out
    assert all(m["unseen_verb_exact"] is None or 0 <= m["unseen_verb_exact"] <= 1 for m in res["models"].values())

    def split(name, n_eval, *made_up):  # one frozen-feature model on a split, its figures
        assert generalisation.main(["--split", name, "--arch", "i2a_frames", "--limit", "48", "--extra", "64",
                                    "--eval", str(n_eval), "--epochs", "1", "--threads", "1", "--no-progress",
                                    *made_up, "--json", str(out)], "bench parser-generalisation") == 0
        return json.loads(out.read_text())

    # the verb hold-out split, with made-up verbs in training
    res = split("verbs", 16, "--pseudo-verbs", "0.3")
    assert res["split"] == "verbs" and res["n_generalisation"] == 16 and res["n_train"] < 48 + 64
    m = res["models"]["i2a_frames"]
    assert m["unseen_verb_exact"] == m["generalisation_exact"] and m["other_exact"] is None
    # the connective hold-out split, with made-up connectives in training
    res = split("connectives", 16, "--pseudo-connectives", "0.3")
    assert res["split"] == "connectives" and res["pseudo_connectives"] == 0.3 and res["n_generalisation"] == 16
    m = res["models"]["i2a_frames"]
    assert m["other_exact"] == m["generalisation_exact"] and m["unseen_verb_exact"] is None
    # the selection split, with made-up chatter in training
    res = split("select", 40, "--pseudo-wrappers", "0.3")
    assert res["split"] == "select" and res["pseudo_wrappers"] == 0.3
    assert res["n_generalisation"] == 40 and res["n_train"] == 48 + 64 and 0 < res["n_unseen_verb"] < 40


def test_precision_auto_never_picks_bf16_where_it_is_unsupported(monkeypatch):
    from instruct2act.parser import precision

    monkeypatch.setenv(precision.ENV_OFF, "1")
    assert precision.bf16_supported() == (False, f"{precision.ENV_OFF} is set")
    assert precision.resolve("auto") == "fp32" and precision.resolve("fp32") == "fp32"
    with pytest.raises(precision.PrecisionError, match="--precision bf16: not available.*auto or fp32"):
        precision.resolve("bf16")
    monkeypatch.delenv(precision.ENV_OFF)
    # what the processor says decides auto: oneDNN's own flag gates the probe
    if not torch.ops.mkldnn._is_mkldnn_bf16_supported():
        assert precision.resolve("auto") == "fp32"
    ok, why = precision.bf16_supported()
    assert precision.resolve("auto") == ("bf16" if ok else "fp32") and why


def test_fp32_training_path_trains_on_every_processor(tmp_path, monkeypatch, capsys):
    from instruct2act.executive import cli
    from instruct2act.parser import precision, train

    assert train.main(["--arch", "lstm", "--epochs", "2", "--limit", "48", "--out", str(tmp_path),
                       "--no-progress", "--threads", "1", "--precision", "fp32"], "train parser") == 0
    entry = json.loads((tmp_path / "train_log.json").read_text())["lstm"]
    assert entry["precision"] == "fp32" and entry["epochs_run"] == 2
    assert entry["history"]["train"][1] < entry["history"]["train"][0]      # it learns
    monkeypatch.setenv(precision.ENV_OFF, "1")
    code = cli.main(["train", "parser", "--arch", "lstm", "--epochs", "1", "--limit", "8", "--out",
                     str(tmp_path), "--no-progress", "--precision", "bf16"])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "--precision bf16: not available" in err


def test_train_init_continues_from_a_trained_checkpoint(tmp_path):
    from instruct2act.parser import train

    args = ["--arch", "i2a_frames_ft", "--extra", "0", "--epochs", "1", "--limit", "48",
            "--out", str(tmp_path), "--no-progress", "--threads", "1"]
    assert train.main(args + ["--name", "first"], "train parser") == 0
    # a vanishing rate leaves the continued model where it started; the default rate moves it
    assert train.main(args + ["--name", "same", "--init", "first", "--lr", "1e-12", "--ft-lr", "1e-12"],
                      "train parser") == 0
    assert train.main(args + ["--name", "moved", "--init", "first"], "train parser") == 0
    first, _ = load_checkpoint(tmp_path / "first.pt")
    same, meta = load_checkpoint(tmp_path / "same.pt")
    moved, _ = load_checkpoint(tmp_path / "moved.pt")
    assert meta["init"] == "first" and same.cfg == first.cfg
    assert meta["init_train_s"] == round(load_checkpoint(tmp_path / "first.pt")[1]["train_s"], 1)
    a, b, c = first.state_dict(), same.state_dict(), moved.state_dict()
    assert all(torch.allclose(a[k], b[k], atol=1e-6) for k in a)
    assert any(not torch.allclose(a[k], c[k], atol=1e-4) for k in a)
    with pytest.raises(train.DataError, match="no checkpoint"):
        train.main(args + ["--name", "x", "--init", "nope"], "train parser")
    with pytest.raises(train.DataError, match="not i2a_frames_ft"):
        train.main(args + ["--name", "x", "--init", str(WEIGHTS / "lstm.pt")], "train parser")


def test_constructions_probe_is_valid_and_runs_on_the_shipped_default(capsys):
    from instruct2act.parser.research import constructions

    probe = constructions.rows()
    assert len(probe) == len({s for _, s, _ in probe}) == 1399
    for kind, _, plan in probe:
        assert (plan == []) == (kind == "unsupported")
        if plan:
            validate_plan(plan)
    assert constructions.main(["--show", "0", "--threads", "1", "--no-clause-check"]) == 0
    assert constructions.main(["--show", "3", "--threads", "1"]) == 0
    whole, checked = (float(x) for x in re.findall(r": ([\d.]+) % of 1399 exact", capsys.readouterr().out))
    # a diagnostic, not a target: with the clause check the default gets all but a few
    assert checked >= 95.0 and checked > whole
