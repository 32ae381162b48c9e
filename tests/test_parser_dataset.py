"""The generated instruction dataset: sizes, determinism, held-out test, coverage of the spec."""
import json
import re
from pathlib import Path

import pytest

from instruct2act.parser.bench import dev_set_path
from instruct2act.parser.data import generate as gen
from instruct2act.parser.grammar import TASKS, plan_to_frames, validate_plan
from instruct2act.parser.research import holdouts

DATA = Path(gen.__file__).resolve().parent
DEV = dev_set_path()


def _load(name):
    return [json.loads(line) for line in (DATA / f"{name}.jsonl").read_text().splitlines()]


@pytest.fixture(scope="module")
def splits():
    return {k: _load(k) for k in ("train", "val", "test")}


def _key(text):
    return re.sub(r"[^a-z ]", "", text.lower())


def test_sizes_are_the_papers(splits):
    assert {k: len(v) for k, v in splits.items()} == {"train": 1792, "val": 448, "test": 570}


def test_shipped_files_are_what_the_seed_generates(splits):
    fresh = gen.generate(seed=0)
    for k in splits:
        assert [r["instruction"] for r in fresh[k]] == [r["instruction"] for r in splits[k]]
        assert [r["plan"] for r in fresh[k]] == [r["plan"] for r in splits[k]]


def test_every_plan_is_valid_and_no_sentence_repeats(splits):
    seen = set()
    for rows in splits.values():
        for r in rows:
            validate_plan(r["plan"], r["unsupported"])
            assert r["unsupported"] == (r["plan"] == [])
            k = _key(r["instruction"])
            assert k not in seen
            seen.add(k)


def test_categories_cover_the_brief(splits):
    cats = {r["category"] for r in splits["train"]}
    assert cats == {"pick_up", "pick_place", "pour", "pour_put", "stir", "clean", "give", "chain2",
                    "chain3", "missing", "unsupported"}
    for rows in splits.values():
        assert sum(r["unsupported"] for r in rows) / len(rows) > 0.05
        assert any("?" in " ".join(r["plan"]) for r in rows)


def test_spec_synonyms_are_in_training(splits):
    text = " ".join(r["instruction"].lower() for r in splits["train"])
    for word in ["water bottle", "flask", "tumbler", "beaker", "drinking glass", "cup of tea",
                 "coffee cup", "soup bowl", "teaspoon", "tablespoon", "cloth", "rag", "dishcloth",
                 "scrubber", "crate", "container", "bin", "saucer", "tin", "soda can", "coke can",
                 "pen", "sharpie", "felt-tip", "the patient", "the nurse", "the doctor"]:
        assert word in text, word


def test_test_split_holds_out_phrasings(splits):
    held = [n for fams in gen.FAMILIES.values() for n, h, _ in fams if h]
    held += [c[0] for c in gen.CONNECTIVES + gen.CONNECT3 if c[1]]
    train_fams = set()
    for r in splits["train"] + splits["val"]:
        train_fams |= set(re.split(r"[|/+]", r["family"]))
    assert not train_fams & set(held)
    test_fams = set()
    for r in splits["test"]:
        test_fams |= set(re.split(r"[|/+]", r["family"]))
    assert len(test_fams & set(held)) >= 0.8 * len(held)


def test_dev_set_sentences_are_not_in_the_data(splits):
    dev = {_key(json.loads(line)["instruction"]) for line in DEV.read_text().splitlines() if line.strip()}
    ours = {_key(r["instruction"]) for rows in splits.values() for r in rows}
    # a terse command can coincide by chance ("grab the teaspoon"); nothing longer may
    same = dev & ours
    assert len(same) <= 2 and all(len(s.split()) <= 4 for s in same), same


def test_made_up_verbs_are_no_real_word_and_keep_the_plans_valid():
    import hashlib
    import random

    from instruct2act.parser.embedder import default_path

    plain = gen.generate_extra(300, seed=4)
    made = gen.generate_extra(300, seed=4, pseudo=0.5)
    vocab = set((default_path() / "vocab.txt").read_text(encoding="utf-8").split())
    words = {w for r in made for w in re.findall(r"[a-z]+", r["instruction"].lower())}
    fresh = words - {w for r in plain for w in re.findall(r"[a-z]+", r["instruction"].lower())}
    invented = {w for w in fresh if w not in vocab and not any(w.startswith(v) for v in gen.IRREGULAR)}
    assert len(invented) > 50  # many rows have verbs no dictionary holds
    for r in made:
        validate_plan(r["plan"], r["unsupported"])
    # a made-up verb is never a real word of the embedder nor any verb of the generator (held-out ones too)
    r = random.Random(0)
    for _ in range(2000):
        w = gen.pseudo_verb(r)
        assert w not in vocab and w not in gen.IRREGULAR and w not in gen.IRREGULAR_B and w.isalpha()
    # a share of 0 leaves the generated rows (which the shipped weights trained on) as they were
    # before made-up verbs existed, under the rule of their time (near-twins kept): the fingerprint
    text = "\n".join(x["instruction"] for x in gen.generate_extra(300, seed=4, near_twins=True))
    assert hashlib.sha1(text.encode()).hexdigest() == "6fc730399af60e48631c2f3e12d48528746e43e7"


def test_made_up_connectives_join_forward_chains_only_and_keep_the_plans_valid():
    from instruct2act.parser.embedder import default_path

    rows = gen.generate_extra(400, seed=5, pseudo_conn=1.0)
    vocab = set((default_path() / "vocab.txt").read_text(encoding="utf-8").split())
    links = [r for r in rows if r["family"].split("/")[0].split("|")[-1] in ("madeup", "madeup3")]
    assert len(links) > 40
    for r in rows:
        validate_plan(r["plan"], r["unsupported"])
    # a made-up connective replaces only a chain said in its order: the reversed ones stay real
    reversed_names = {c[0] for c in gen.CONNECTIVES + gen.CONNECTIVES_B if c[3]} | {"butfirst3", "rev3_b", "rev3b_b"}
    assert any(r["family"].split("/")[0].split("|")[-1] in reversed_names for r in rows)
    # every made-up link brings words the embedder's vocabulary does not hold
    for r in links:
        words = set(re.findall(r"[a-z]+", r["instruction"].lower()))
        assert words - vocab, r["instruction"]
    assert "madeup" not in {p for r in gen.generate_extra(200, seed=5) for p in re.split(r"[|/+]", r["family"])}


def test_mid_chain_politeness_keeps_every_clause_and_valid_plans():
    plain = gen.generate_extra(300, seed=6)
    polite = gen.generate_extra(300, seed=6, mid_polite=1.0)
    for r in polite:
        validate_plan(r["plan"], r["unsupported"])
    phrases = [p.strip(" ,") for p in gen.POLITE_PRE + gen.POLITE_PRE_B + gen.POLITE_POST + gen.POLITE_POST_B]
    inner = [r for r in polite if r["category"].startswith("chain") and not r["family"].startswith("list")
             and any(f" {p} " in r["instruction"].lower()[len(p) + 2:-len(p) - 2] for p in phrases if len(p) > 6)]
    assert len(inner) > 30  # politeness inside the sentence, not only around it
    # a share of 0 draws nothing: the rows are those without the option
    assert [r["instruction"] for r in gen.generate_extra(300, seed=6, mid_polite=0.0)] == \
        [r["instruction"] for r in plain]


def test_the_chain_share_adds_chains_over_every_template_pair_and_changes_nothing_at_zero():
    plain = gen.generate_extra(300, seed=8, struct=0.3)
    chained = gen.generate_extra(300, seed=8, struct=0.3, chains=0.5)
    for r in chained:
        validate_plan(r["plan"], r["unsupported"])

    def share(rows):
        return sum(r["category"].startswith("chain") for r in rows) / len(rows)
    assert share(chained) > share(plain) + 0.2
    firsts = {plan_to_frames(r["plan"])[0].task for r in chained if r["category"] == "chain2"}
    assert firsts == set(TASKS) - {"pick_up"}     # a pick-up leaves the object held: only last
    assert [r["instruction"] for r in gen.generate_extra(300, seed=8, struct=0.3, chains=0.0)] == \
        [r["instruction"] for r in plain]


def test_then_put_rows_are_a_task_and_a_put_of_another_object_and_nothing_at_zero():
    plain = gen.generate_extra(300, seed=9, struct=0.3)
    rows = gen.generate_extra(300, seed=9, struct=0.3, then_put=0.6)
    puts = [r for r in rows if r["category"] == "chain2" and not r["family"].startswith(("backref", "ellipsis"))]
    assert len(puts) > len([r for r in plain if r["category"] == "chain2"]) + 60
    for r in rows:
        validate_plan(r["plan"], r["unsupported"])
    frames = [plan_to_frames(r["plan"]) for r in puts]
    seconds = [f[1] for f in frames if f[1].task == "pick_place"]
    assert len(seconds) > 100
    # after a pour, the put moves something else: the same object would be the pour's own put
    assert all(f[1].args["o"] != f[0].args["o"] for f in frames if f[0].task == "pour" and f[1].task == "pick_place")
    said = [r for r in puts if "|" in r["family"] and r["family"].split("|")[1].split("/")[0] in gen.PUT_FAMILIES]
    assert len(said) > 100
    assert [r["instruction"] for r in gen.generate_extra(300, seed=9, struct=0.3, then_put=0.0)] == \
        [r["instruction"] for r in plain]



def test_then_put_without_pour_never_follows_a_pour_and_draws_nothing_at_zero():
    plain = gen.generate_extra(300, seed=9, struct=0.3)
    rows = gen.generate_extra(300, seed=9, struct=0.3, then_put_np=0.6)
    frames = [plan_to_frames(r["plan"]) for r in rows if r["category"] == "chain2"]
    firsts = [f[0].task for f in frames if f[1].task == "pick_place"]
    assert len(firsts) > 100 and {"clean", "stir", "give", "pick_place"} <= set(firsts)
    # the mix's own chains may start with a pour; the added rows never do
    n_pour = sum(1 for f in frames if f[0].task == "pour" and f[1].task == "pick_place")
    plain_frames = [plan_to_frames(r["plan"]) for r in plain if r["category"] == "chain2"]
    assert n_pour <= sum(1 for f in plain_frames if f[0].task == "pour" and f[1].task == "pick_place")
    assert [r["instruction"] for r in gen.generate_extra(300, seed=9, struct=0.3, then_put_np=0.0)] == \
        [r["instruction"] for r in plain]

def test_short_chains_hold_two_or_three_tasks_in_few_plain_words_and_draw_nothing_at_zero():
    plain = gen.generate_extra(300, seed=9, struct=0.3)
    rows = gen.generate_extra(300, seed=9, struct=0.3, short=0.6)

    def short_chains(rs):
        return [r for r in rs if len(r["instruction"].split()) <= {"chain2": 12, "chain3": 17}.get(r["category"], 0)]
    added = short_chains(rows)
    assert len(added) > len(short_chains(plain)) + 80
    # terse: no politeness or chatter around them
    plain_added = [r for r in added if r["family"].endswith("/plain")]
    assert len(plain_added) > 0.9 * len(added)
    polite = tuple(w.strip(" ,").lower() for w in gen.POLITE_PRE + gen.POLITE_PRE_B + gen.RAMBLE_B)
    assert not [r for r in plain_added if r["instruction"].lower().startswith(polite)]
    assert {len(plan_to_frames(r["plan"])) for r in added} == {2, 3}
    assert [r["instruction"] for r in gen.generate_extra(300, seed=9, struct=0.3, short=0.0)] == \
        [r["instruction"] for r in plain]


def test_contrast_pairs_differ_only_in_what_the_second_clause_acts_on_and_draw_nothing_at_zero():
    import random

    ctx = gen.Ctx(random.Random(9), False, broad=True)
    pour, wipe, alike = [], [], 0
    for _ in range(200):
        group = [gen._contrast(ctx)] + ctx.pending[::-1]  # the rows drawn next
        ctx.pending.clear()
        cats = {r["category"] for r in group}
        (pour if "pour_put" in cats else wipe).append(group)
        # the same first clause and link: the rows agree in their first words (but for a typo)
        words = [re.sub(r"[^a-z ]", "", r["instruction"].lower()).split()[:3] for r in group]
        alike += all(w == words[0] for w in words)
    assert len(pour) > 60 and len(wipe) > 40 and alike > 0.8 * 200
    for g in pour:  # the pour's own put: one task; a put of another object: two
        assert sorted(len(plan_to_frames(r["plan"])) for r in g) == [1, 2]
        assert {r["category"] for r in g} == {"pour_put", "chain2"}
    for g in wipe:  # the wipe of a dish: unsupported; the other rows: the wipe and a task
        assert sorted(bool(r["plan"]) for r in g) == [False] + [True] * (len(g) - 1)
        assert all(plan_to_frames(r["plan"])[0].task == "clean" for r in g if r["plan"])
    assert {len(g) for g in wipe} == {2, 3}
    rows = gen.generate_extra(300, seed=9, struct=0.3, contrast=0.6)
    assert sum(r["family"].startswith("contrast") for r in rows) > 100
    plain = gen.generate_extra(300, seed=9, struct=0.3)
    assert [r["instruction"] for r in gen.generate_extra(300, seed=9, struct=0.3, contrast=0.0)] == \
        [r["instruction"] for r in plain]


def _families(row):
    return set(re.split(r"[|/+]", row["family"]))


def _selection_words():
    """Every form of the selection material's verbs and its connectives' own words."""
    verbs = {w for v, forms in gen.IRREGULAR_S.items() for w in (v, *forms)}
    return verbs | {"whereupon", "thereafter", "beforehand", "obliged", "windowsill", "toaster", "radiator"}


def test_selection_split_is_what_the_seed_generates_and_uses_its_own_material(splits):
    select = _load("select")
    assert len(select) == gen.N_SELECT == 600
    fresh = gen.generate_selection(seed=0)
    assert [r["instruction"] for r in fresh] == [r["instruction"] for r in select]
    assert [r["plan"] for r in fresh] == [r["plan"] for r in select]
    sel_names = {n for fams in gen.FAMILIES_S.values() for n, *_ in fams} | {c[0] for c in gen.CONNECTIVES_S + gen.CONNECT3_S}
    test_held = {n for fams in gen.FAMILIES.values() for n, h, _ in fams if h} | \
        {c[0] for c in gen.CONNECTIVES + gen.CONNECT3 if c[1]} | {"polite_test"}
    ours = {_key(r["instruction"]) for rows in splits.values() for r in rows}
    for r in select:
        validate_plan(r["plan"], r["unsupported"])
        assert not _families(r) & test_held, r  # never the test split's held-out material
        assert _key(r["instruction"]) not in ours
    # every row uses the selection material; its families cover every template and chain kind
    used = set().union(*(_families(r) for r in select))
    assert sel_names <= used
    assert {r["category"] for r in select} == {r["category"] for r in splits["train"]}


def test_no_training_material_uses_the_selection_material(splits):
    words = _selection_words()
    rows = splits["train"] + splits["val"] + gen.generate_extra(
        1500, seed=3, pseudo=0.3, pseudo_conn=0.3, mid_polite=0.3, pseudo_wrap=0.3)
    rows += holdouts.generate_generalisation(300, 50, seed=1)[0] + holdouts.generate_verb_holdout(300, 10, seed=1)[0]
    rows += holdouts.generate_connective_holdout(300, 10, seed=1)[0]
    for r in rows:
        assert not any(f.endswith("_s") for f in _families(r)), r
        assert not set(re.findall(r"[a-z]+", r["instruction"].lower())) & words, r["instruction"]
    # nor does the test split, whose held-out material is another
    assert not any(set(re.findall(r"[a-z]+", r["instruction"].lower())) & words for r in splits["test"])


def test_made_up_wrappers_keep_the_request_and_are_no_real_words():
    from instruct2act.parser.embedder import default_path

    vocab = set((default_path() / "vocab.txt").read_text(encoding="utf-8").split())
    rows = gen.generate_extra(400, seed=7, pseudo_wrap=1.0)
    wrapped = [r for r in rows if r["family"].endswith("+wrap")]
    assert len(wrapped) > 250 and any(r["unsupported"] for r in wrapped)  # out-of-domain ones stay so
    for r in rows:
        validate_plan(r["plan"], r["unsupported"])
    for r in wrapped:
        assert set(re.findall(r"[a-z]+", r["instruction"].lower())) - vocab, r["instruction"]
    # a share of 0 draws nothing: the rows are those without the option
    assert [r["instruction"] for r in gen.generate_extra(200, seed=7, pseudo_wrap=0.0)] == \
        [r["instruction"] for r in gen.generate_extra(200, seed=7)]



def test_lexicon_holds_only_text_where_words_are():
    """YAML reads a bare no, yes or on as a boolean: every word and table name of lexicon.yaml
    must still be text, and only the fields of families and connectives are not."""
    import yaml

    fields = {"held_out": bool, "reversed": bool, "order": list}

    def walk(node, where):
        if isinstance(node, dict):
            for k, v in node.items():
                assert isinstance(k, str), (where, k)
                if k in fields:
                    assert isinstance(v, fields[k]), (where, k, v)
                else:
                    walk(v, f"{where}.{k}")
        elif isinstance(node, list):
            for x in node:
                walk(x, where)
        else:
            assert isinstance(node, str), (where, node)

    walk(yaml.safe_load((DATA / "lexicon.yaml").read_text(encoding="utf-8")), "lexicon")
    assert gen.NOISE[5:7] == ["yes", "no"] and "on" in gen.ON["tray"]


def _twin_used(text: str) -> bool:
    """Whether a sentence carries a near-twin's words (the patterns and links as words)."""
    t = " " + re.sub(r"[^a-z ]", "", text.lower()) + " "
    return bool(re.search(r" and afterwards | followed by | once youve | rest(ing|ed)? ", t))


def test_near_twins_of_held_out_items_are_marked_in_training_and_never_generated(splits):
    marked = [r for r in splits["train"] if r.get("near_twin")]
    assert 40 < len(marked) < 200
    # the rows said with a near-twin connective (the family records it) are all marked, and
    # most marked rows carry a near-twin's words (typos hide some)
    for r in splits["train"]:
        if set(re.split(r"[|/+]", r["family"])) & set(gen.TWIN_CONNECTIVES):
            assert r.get("near_twin"), r
    assert sum(_twin_used(r["instruction"]) for r in marked) > 0.8 * len(marked)
    assert not any("near_twin" in r for r in splits["val"] + splits["test"])
    extra = gen.generate_extra(1500, seed=3, struct=0.3)
    names = {p for r in extra for p in re.split(r"[|/+]", r["family"])}
    assert not names & set(gen.TWIN_CONNECTIVES)
    assert not any(_twin_used(r["instruction"]) for r in extra)
    # the old rule, for reproducing the models trained before it, still draws them
    old = gen.generate_extra(1500, seed=3, near_twins=True)
    assert {p for r in old for p in re.split(r"[|/+]", r["family"])} & set(gen.TWIN_CONNECTIVES)


def test_structure_material_keeps_valid_plans_and_says_what_it_claims():
    rows = gen.generate_extra(1200, seed=4, struct=1.0)
    kinds = {}
    for r in rows:
        validate_plan(r["plan"], r["unsupported"])
        kinds.setdefault(r["family"].split("/")[0], []).append(r)
    assert {"lead", "appos", "backref", "ellipsis", "spill", "missinglast"} <= set(kinds)
    assert sum(r["category"] == "chain3" for r in rows) > 80  # the lists of three
    # a lead-in names the object and the request calls it "it"/"that": one task, no more
    for r in kinds["lead"]:
        assert len([s for s in r["plan"] if s.startswith("reach")]) == 1, r
    said_it = [r for r in kinds["lead"] if re.search(r"\b(it|that)\b", r["instruction"].lower())]
    assert len(said_it) > 0.85 * len(kinds["lead"])
    # a back-reference: two tasks sharing an object, said with "it"
    for r in kinds["backref"]:
        assert r["category"] == "chain2" and re.search(r"\bit\b", r["instruction"].lower()), r
    # the object "it" points to is the one the other clause names: pour into X, stir X
    shared = 0
    for r in kinds["backref"]:
        tilt = [s for s in r["plan"] if s.startswith("tilt(")]
        stir = [s for s in r["plan"] if s.startswith("stir(")]
        if tilt and stir:
            shared += 1
            assert tilt[0].split(", ")[1] == stir[0][5:], r
    assert shared > 10
    # an ellipsis repeats the first task's template on another (or the same) object
    for r in kinds["ellipsis"]:
        steps = [s.split("(")[0] for s in r["plan"]]
        half = len(steps) // 2
        assert steps[:half] == steps[half:], r
    # an afterthought only describes: one task
    for r in kinds["appos"]:
        assert len([s for s in r["plan"] if s.startswith("reach")]) == 1, r
    # with no share asked for, the stream is the one the earlier models were trained on
    assert [r["instruction"] for r in gen.generate_extra(50, seed=2, near_twins=True)] == \
        [r["instruction"] for r in gen.generate_extra(50, seed=2, near_twins=True, struct=0.0)]
