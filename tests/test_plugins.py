"""Primitive discovery through the entry-point group, on real (throwaway) installed distributions.

Each test writes ``*.dist-info`` folders and plugin modules into ``tmp_path``, puts that on
``sys.path`` and runs the real discovery: importlib.metadata finds them exactly as it finds
a pip-installed plugin.
"""
import json
import re
import subprocess
import sys
import textwrap

import pytest

from instruct2act.executive import cli
from instruct2act.primitives import registry
from instruct2act.primitives.base import PrimitiveError, check_class

WAVE = '''
from py_trees.common import Status
from instruct2act.primitives.base import Primitive

class Wave(Primitive):
    NAME = "wave"
    HELP = "wave the gripper at nobody in particular"

    def initialise(self):
        pass

    def update(self):
        return Status.SUCCESS
'''


def _prim(cls: str, name: str) -> str:
    """Source of a valid primitive class ``cls`` with NAME ``name``."""
    return WAVE.replace("class Wave", f"class {cls}").replace('NAME = "wave"', f'NAME = "{name}"')


def make_dist(root, dist: str, version: str, eps: dict[str, str], modules: dict[str, str]) -> None:
    """A distribution as pip leaves it: ``<dist>-<version>.dist-info`` plus its modules."""
    root.mkdir(parents=True, exist_ok=True)
    info = root / f"{dist.replace('-', '_')}-{version}.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {dist}\nVersion: {version}\n")
    lines = "".join(f"{k} = {v}\n" for k, v in eps.items())
    (info / "entry_points.txt").write_text(f"[instruct2act.primitives]\n{lines}")
    for mod, src in modules.items():
        (root / f"{mod}.py").write_text(textwrap.dedent(src))


FAKE_MODULES = ("fakeplug_ok", "fakeplug_broken", "fakeplug_boom", "fakeplug_bad", "fakeplug_zz",
                "fakeplug_aa", "fakeplug_late")


@pytest.fixture(autouse=True)
def _fresh_registry():
    """Every test discovers for itself; the next one (in any file) sees the real registry."""
    registry.clear_cache()
    yield
    registry.clear_cache()


@pytest.fixture
def plugins(tmp_path, monkeypatch):
    """The throwaway distributions on sys.path; afterwards the real registry again."""
    site = tmp_path / "site"
    make_dist(site, "fakeplug-ok", "0.1", {"wave": "fakeplug_ok:Wave"}, {"fakeplug_ok": WAVE})
    make_dist(site, "fakeplug-broken", "0.2", {"explode": "fakeplug_broken:Explode", "boom": "fakeplug_boom:Boom"},
              {"fakeplug_broken": 'raise ImportError("needs the frobnicator driver")\n',
               "fakeplug_boom": "1 / 0\n"})
    make_dist(site, "fakeplug-bad", "1.0",
              {"notprim": "fakeplug_bad:NotAPrimitive", "wrongname": "fakeplug_bad:Mismatch",
               "Shout": "fakeplug_bad:Mismatch", "nohelp": "fakeplug_bad:NoHelp"},
              {"fakeplug_bad": _prim("Mismatch", "other") + _prim("NoHelp", "nohelp").replace(
                  'HELP = "wave the gripper at nobody in particular"', 'HELP = ""')
               + "\nclass NotAPrimitive:\n    NAME = 'notprim'\n"})
    # clashes with the built-in retract and with fakeplug-ok's wave (fakeplug-ok sorts first)
    make_dist(site, "fakeplug-zz", "0.3", {"retract": "fakeplug_zz:Retract", "wave": "fakeplug_zz:Wave"},
              {"fakeplug_zz": _prim("Retract", "retract") + _prim("Wave", "wave")})
    # two third parties on one name; the later one in sorted order sits earlier on sys.path
    make_dist(tmp_path / "a", "fakeplug-aa", "0.1", {"hop": "fakeplug_aa:Hop"}, {"fakeplug_aa": _prim("Hop", "hop")})
    make_dist(tmp_path / "b", "fakeplug-late", "0.1", {"hop": "fakeplug_late:Hop"},
              {"fakeplug_late": _prim("Hop", "hop")})
    for p in (site, tmp_path / "a", tmp_path / "b"):
        monkeypatch.syspath_prepend(str(p))
    yield tmp_path
    for mod in FAKE_MODULES:
        sys.modules.pop(mod, None)


def _broken(reg) -> dict[str, str]:
    return {e.name: e.error for e in reg.broken}


def test_phase_one_reads_metadata_only(plugins):
    entries, _ = registry.find_plugins()
    ok = [e for e in entries if e.name == "wave" and e.dist == "fakeplug-ok"]
    assert len(ok) == 1 and ok[0].value == "fakeplug_ok:Wave" and ok[0].version == "0.1"
    assert ok[0].cls is None and "fakeplug_ok" not in sys.modules       # nothing imported yet
    assert [e.name for e in entries] == sorted(e.name for e in entries)


def test_valid_plugin_is_registered_with_its_distribution(plugins):
    reg = registry.discover(refresh=True)
    cls = reg.primitives["wave"]
    check_class(cls)
    assert cls.__module__ == "fakeplug_ok"
    e = reg.entry("wave")
    assert (e.dist, e.version, e.provider) == ("fakeplug-ok", "0.1", "fakeplug-ok==0.1")
    assert reg.get("wave") is cls


def test_broken_plugins_are_listed_with_reasons_and_the_rest_still_load(plugins):
    reg = registry.discover(refresh=True)
    broken = _broken(reg)
    assert broken["explode"] == "ImportError: needs the frobnicator driver"
    assert broken["boom"].startswith("ZeroDivisionError: division by zero")
    assert "is not a subclass of instruct2act.primitives.base.Primitive" in broken["notprim"]
    assert broken["wrongname"] == "PrimitiveError: entry point name 'wrongname' differs from Mismatch.NAME 'other'"
    assert "'Shout' must match [a-z][a-z0-9_]*" in broken["Shout"]
    assert "has no one-line HELP" in broken["nohelp"]
    assert all("\n" not in r for r in broken.values())
    assert {e.dist for e in reg.broken if e.name in ("explode", "boom")} == {"fakeplug-broken"}
    assert not set(broken) & set(reg.primitives)
    assert {"wave", "hop"} <= set(reg.primitives)


def test_clash_between_third_parties_keeps_the_first_in_distribution_order(plugins):
    # fakeplug-late is earlier on sys.path, so this checks the sorting, not discovery order
    assert sys.path.index(str(plugins / "b")) < sys.path.index(str(plugins / "a"))
    reg = registry.discover(refresh=True)
    assert reg.primitives["hop"].__module__ == "fakeplug_aa"
    assert reg.primitives["wave"].__module__ == "fakeplug_ok"
    hop = [c for c in reg.clashes if c.startswith("'hop'")]
    assert hop == ["'hop' is provided by fakeplug-aa==0.1 and by fakeplug-late==0.1: "
                   "kept fakeplug-aa's fakeplug_aa:Hop, ignored fakeplug_late:Hop"]
    assert any(c.startswith("'wave'") and "ignored fakeplug_zz:Wave" in c for c in reg.clashes)
    assert "fakeplug_late" not in sys.modules and "fakeplug_zz" not in sys.modules   # losers never run


def test_clash_with_a_builtin_keeps_the_builtin(plugins):
    entries, _ = registry.find_plugins()
    builtin = [e for e in entries if e.name == "retract" and e.dist == "instruct2act"]
    assert len(builtin) == 1     # the project's pyproject declares it, whether builtin.py loads or not
    reg = registry.discover(refresh=True)
    kept = reg.entry("retract")
    assert kept.dist == "instruct2act" and kept.value == "instruct2act.primitives.builtin:Retract"
    assert [c for c in reg.clashes if c.startswith("'retract'")] == [
        f"'retract' is provided by instruct2act=={kept.version} and by fakeplug-zz==0.3: "
        "kept instruct2act's instruct2act.primitives.builtin:Retract, ignored fakeplug_zz:Retract"]
    if kept.error is None:
        assert reg.primitives["retract"].__module__ == "instruct2act.primitives.builtin"
    else:                        # a broken built-in is reported, never replaced by the plugin
        assert "retract" in _broken(reg) and "retract" not in reg.primitives


def test_a_broken_builtin_is_reported_not_replaced(plugins, monkeypatch):
    monkeypatch.setitem(sys.modules, "instruct2act.primitives.builtin", None)   # its import now fails
    reg = registry.discover(refresh=True)
    assert _broken(reg)["retract"].startswith(("ImportError: ", "ModuleNotFoundError: "))
    assert reg.entry("retract").dist == "instruct2act" and "retract" not in reg.primitives
    assert "wave" in reg.primitives                                              # the rest still work
    with pytest.raises(PrimitiveError, match=r"primitive 'retract' from instruct2act==\S+ did not load"):
        reg.build("retract()")


def test_build_from_a_step(plugins):
    reg = registry.discover(refresh=True)
    wave = reg.build("wave()")
    assert isinstance(wave, reg.primitives["wave"]) and wave.name == "wave()" and wave.values == ()


@pytest.mark.parametrize("step", ["wave(", "wave", "Wave()", "wave(can,tray)", "wave(Can)", "wave(can, )",
                                  "move(can tray)", ""])
def test_build_rejects_malformed_steps(plugins, step):
    reg = registry.discover(refresh=True)
    with pytest.raises(PrimitiveError, match=rf"malformed step {re.escape(repr(step))} \(expected name\(arg, arg"):
        reg.build(step)


def test_build_unknown_broken_and_wrong_arity(plugins):
    reg = registry.discover(refresh=True)
    with pytest.raises(PrimitiveError, match=r"unknown primitive 'fly' \(registered: .*\bhop, .*wave"):
        reg.build("fly(can)")
    with pytest.raises(PrimitiveError, match=r"primitive 'explode' from fakeplug-broken==0.2 did not load: "
                                             r"ImportError: needs the frobnicator driver"):
        reg.build("explode()")
    with pytest.raises(PrimitiveError, match=r"wave\(can\): wave takes 0 argument\(s\) \(none\), got 1"):
        reg.build("wave(can)")


def test_build_accepts_missing_arguments_and_caches(plugins):
    reg = registry.discover(refresh=True)
    assert registry.discover() is reg
    assert reg.build("hop()").name == "hop()"
    if "move" in reg.primitives:                     # the built-in's arity, through the same path
        assert reg.build("move(can, ?)").values == ("can", "?")


def test_cli_lists_primitives_broken_and_clashes(plugins, capsys):
    assert cli.main(["primitives"]) == 0
    out = capsys.readouterr().out
    table, rest = out.split("\nnot loaded:\n")
    broken, clashes = rest.split("\nclashes:\n")
    row = next(line for line in table.splitlines() if line.startswith("wave "))
    assert "fakeplug-ok==0.1" in row and "wave the gripper at nobody in particular" in row
    assert "explode (fakeplug-broken==0.2): ImportError: needs the frobnicator driver" in broken
    for name in ("boom", "notprim", "wrongname", "Shout", "nohelp"):
        assert f"  {name} (" in broken
    assert "'hop' is provided by fakeplug-aa==0.1 and by fakeplug-late==0.1" in clashes
    assert "explode" not in table


def test_cli_json(plugins, capsys):
    assert cli.main(["primitives", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert set(doc) == {"primitives", "broken", "clashes"}
    wave = next(p for p in doc["primitives"] if p["name"] == "wave")
    assert wave == {"name": "wave", "args": [], "pre": [], "post": [],
                    "help": "wave the gripper at nobody in particular",
                    "distribution": "fakeplug-ok", "version": "0.1"}
    assert {"name": "explode", "distribution": "fakeplug-broken",
            "reason": "ImportError: needs the frobnicator driver"} in doc["broken"]
    assert any(c.startswith("'hop'") for c in doc["clashes"])
    for p in doc["primitives"]:
        assert set(p) == {"name", "args", "pre", "post", "help", "distribution", "version"}
        assert all(set(a) == {"name", "kind"} for a in p["args"])


def test_real_registry_after_the_throwaway_ones_are_gone():
    # runs without the fixture: what is actually installed (the built-ins' declarations at least)
    reg = registry.discover(refresh=True)
    assert not any(e.dist.startswith("fakeplug") for e in reg.entries)
    declared = {e.name for e in reg.entries if e.dist == "instruct2act"}
    assert {"locate", "reach", "grasp", "lift", "move", "place", "release", "retract"} <= declared


def test_listing_loads_neither_pybullet_nor_torch():
    code = ("import sys; from instruct2act.executive import cli; assert cli.main(['primitives']) == 0; "
            "heavy = sorted(m for m in ('pybullet', 'torch', 'ultralytics', 'transformers') if m in sys.modules); "
            "print('HEAVY', heavy)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert "HEAVY []" in out
