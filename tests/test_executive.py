"""The executive: mission files, the compiled tree's logic, ask-user, and missions run end to end.

Tree logic uses scripted leaves and a stand-in clock (no physics: the logic alone); the
missions at the end run in PyBullet with the shipped YOLO detector and the real parser.
"""
import io
import json
import os
import sys
from pathlib import Path

import py_trees
import pytest
from py_trees.common import Status

from instruct2act.executive import cli
from instruct2act.executive.compile import Answers, compile_plan, compile_tree, default_checks, split_templates
from instruct2act.executive.mission import MissionError, load
from instruct2act.primitives.base import Arg, Primitive

MISSIONS = Path(__file__).resolve().parents[1] / "missions"


def _write(tmp_path, text, name="m.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return p


@pytest.mark.parametrize("text, message", [
    ("world: {scene: tabletop}\nplan: [\"reach(can)\"\n", r"line \d+: not valid YAML"),
    ("", "the mission file is empty"),
    ("- just\n- a list\n", "a mission is a mapping"),
    ("world: {seed: 0}\nplan: [\"retract()\"]\ncolour: red\n", r"line 3: unknown key 'colour'"),
    ("plan: [\"retract()\"]\n", "missing key 'world'"),
    ("world: {seed: 0}\nplan: [\"retract()\"]\ninstruction: \"pick up the can\"\n", "exactly one of instruction, plan or tree"),
    ("world: {seed: 0}\nplan:\n  - \"reach(can)\"\n  - \"fly(can)\"\n", r"line 4: unknown primitive 'fly'"),
    ("world: {seed: 0}\nplan: [\"reach can\"]\n", "malformed step 'reach can'"),
    ("world: {seed: 0}\nplan: [\"reach(unicorn)\"]\n", "unknown object 'unicorn'"),
    ("world: {seed: 0}\nplan: [\"move(can)\"]\n", "move takes 2 argument"),
    ("world: {seed: 0, objects: {can: null}}\nplan: [\"reach(can)\"]\n", "unknown object 'can'"),
    ("world: {seed: 0, weather: rain}\nplan: [\"retract()\"]\n", "world.weather: unknown key"),
    ("world: {seed: 0}\nplan: [\"retract()\"]\nanswers: {colour: red}\n", "unknown answer slot 'colour'"),
    ("world: {seed: 0}\ntree: {loop: [\"retract()\"]}\n", "unknown tree node 'loop'"),
    ("world: {seed: 0}\ntree: {retry: {times: 0, child: \"retract()\"}}\n", "retry.times must be a positive number"),
    ("world: {seed: 0}\nexpect: [\"shiny(can)\"]\nplan: [\"retract()\"]\n", "unknown check 'shiny"),
])
def test_a_bad_mission_is_one_line_and_exit_2(tmp_path, capsys, text, message):
    p = _write(tmp_path, text)
    with pytest.raises(MissionError, match=message):
        load(p)
    assert cli.main(["run", str(p), "--log", str(tmp_path / "log")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(p) in err and "Traceback" not in err


def test_every_shipped_mission_loads():
    files = sorted(MISSIONS.glob("*.yaml"))
    assert len(files) >= 11
    for f in files:
        m = load(f)
        assert (m.instruction, m.plan, m.tree).count(None) == 2, f


# -- tree logic with scripted leaves (no physics) ------------------------------------

class _Clock:
    t = 0.0

    def hold(self):
        pass


TICKED: list[str] = []      # every scripted leaf's step, in the order they started


def _scripted(name, nargs, script):
    """A leaf class whose update() plays ``script`` (a list of statuses) once per instance."""
    class Leaf(Primitive):
        NAME = name
        ARGS = tuple(Arg(c, "object") for c in "od"[:nargs])
        HELP = "scripted"
        plays = []

        def initialise(self):
            self.k = 0
            type(self).plays.append(self.step)
            TICKED.append(self.step)

        def update(self):
            s = script[min(self.k, len(script) - 1)] if not callable(script) else script(self)
            self.k += 1
            if s == Status.FAILURE:
                self.feedback_message = f"{self.step}: scripted failure"
            return s
    return Leaf


class _Registry:
    """The registry's interface over scripted leaves."""

    def __init__(self, classes):
        self.primitives = {c.NAME: c for c in classes}

    def build(self, step):
        from instruct2act.executive.mission import parse_step
        name, args = parse_step(step, "")
        return self.primitives[name](*args)


def _tick(root, n=200):
    for node in root.iterate():
        node.setup(io=_Clock())
    for _ in range(n):
        root.tick_once()
        if root.status != Status.RUNNING:
            break
    return root.status


def _fake(grasp_script=(Status.SUCCESS,)):
    R, S = Status.RUNNING, Status.SUCCESS
    grasp = grasp_script if callable(grasp_script) else list(grasp_script)
    return _Registry([_scripted("locate", 1, [S]), _scripted("reach", 1, [R, S]), _scripted("grasp", 1, grasp),
                      _scripted("lift", 1, [R, S]), _scripted("move", 2, [S]), _scripted("place", 2, [S]),
                      _scripted("release", 1, [S]), _scripted("retract", 0, [R, R, S])])


PICK_PLACE = ["reach(can)", "grasp(can)", "lift(can)", "move(can, tray)", "place(can, tray)", "release(can)", "retract()"]


def test_a_template_locates_source_and_goal_before_the_grasp_and_succeeds():
    reg = _fake()
    TICKED.clear()
    root = compile_plan(PICK_PLACE, reg, Answers({}, interactive=False), ["can", "tray"])
    assert _tick(root) == Status.SUCCESS
    assert TICKED == ["locate(tray)", "locate(can)"] + PICK_PLACE


def test_a_missed_grasp_re_locates_and_tries_again_then_halts_with_the_reason():
    F, S = Status.FAILURE, Status.SUCCESS
    attempts = iter([F, S])
    reg = _fake(grasp_script=lambda leaf: next(attempts) if leaf.k == 0 else S)
    assert _tick(compile_plan(PICK_PLACE, reg, Answers({}, interactive=False), ["can", "tray"])) == Status.SUCCESS
    assert reg.primitives["locate"].plays == ["locate(tray)", "locate(can)", "locate(can)"]
    reg = _fake(grasp_script=[F])
    root = compile_plan(PICK_PLACE, reg, Answers({}, interactive=False), ["can", "tray"])
    assert _tick(root) == Status.FAILURE
    assert len(reg.primitives["grasp"].plays) == 2                  # bounded: two tries in all
    assert "lift(can)" not in reg.primitives["lift"].plays
    assert py_trees.blackboard.Blackboard.storage["/halted"] == "grasp(can): scripted failure"


def test_ask_user_fills_a_missing_object_from_an_answer_or_halts_naming_the_slot():
    plan = [s.replace("can", "?") for s in PICK_PLACE]
    reg = _fake()
    assert _tick(compile_plan(plan, reg, Answers({"object": "can"}, interactive=False), ["can", "tray"])) == Status.SUCCESS
    assert "grasp(can)" in reg.primitives["grasp"].plays
    reg = _fake()
    assert _tick(compile_plan(plan, reg, Answers({}, interactive=False), ["can", "tray"])) == Status.FAILURE
    assert py_trees.blackboard.Blackboard.storage["/halted"] == "no answer for the object of reach(?)"
    assert reg.primitives["reach"].plays == []                     # nothing moved


def test_ask_user_at_the_prompt_and_its_timeout():
    out = io.StringIO()
    a = Answers({}, interactive=True, stdin=io.StringIO("Apple\n"), stdout=out)
    assert a.get("object", "Which object should I pick up?", ["apple", "can"]) == "apple"
    assert "Which object should I pick up? [apple, can]" in out.getvalue()
    r, w = os.pipe()
    with os.fdopen(r) as silent:
        a = Answers({}, interactive=True, stdin=silent, stdout=io.StringIO(), timeout_s=0.1)
        assert a.get("object", "?", ["can"]) is None
    os.close(w)


def test_templates_and_their_default_checks():
    chain = ["reach(sponge)", "grasp(sponge)", "wipe(table)", "release(sponge)", "retract()"] + PICK_PLACE
    assert [len(t) for t in split_templates(chain)] == [5, 7]
    assert default_checks(chain) == ["wiped(table) >= 0.9", "on(can, tray)", "upright(can)"]
    assert default_checks(["reach(can)", "grasp(can)", "lift(can)"]) == ["held(can)", "lifted(can) >= 0.05"]
    # the apple is one sphere: it has no up to stand on, so placing it asks only where it is
    apple = ["reach(apple)", "grasp(apple)", "lift(apple)", "move(apple, plate)", "place(apple, plate)",
             "release(apple)", "retract()"]
    assert default_checks(apple) == ["on(apple, plate)"]


def test_an_explicit_tree_uses_py_trees_composites(tmp_path):
    m = load(MISSIONS / "tree.yaml")
    reg = _fake()
    root = compile_tree(m.tree, reg, Answers({}, interactive=False), ["can", "tray", "box"])
    kinds = {type(n).__name__ for n in root.iterate()}
    assert {"Sequence", "Selector", "Retry", "SimTimeout"} <= kinds
    assert _tick(root) == Status.SUCCESS
    assert reg.primitives["move"].plays == ["move(can, tray)"]      # the selector's first branch held


# -- missions end to end (PyBullet, YOLO, the trained parser) --------------------------

def _run(tmp_path, mission, *extra):
    log = tmp_path / "log"
    code = cli.main(["run", str(mission), "--no-live", "--log", str(log), *extra])
    return code, json.loads((log / "summary.json").read_text()), log


def test_a_plan_mission_succeeds_and_logs_every_tick(tmp_path):
    code, s, log = _run(tmp_path, MISSIONS / "plan.yaml")
    assert code == 0 and s["success"] and s["halted"] is None
    assert s["checks"] == {"on(can, tray)": True, "upright(can)": True}
    lines = (log / "episode.jsonl").read_text().splitlines()
    from instruct2act.worlds.world import World

    # one line a tick (a 60 Hz control period); sim_s is rounded to 10 ms
    assert abs(len(lines) - (s["sim_s"] / World.control_dt + 1)) <= 1.5
    assert any("grasp(can): SUCCESS" in e for line in lines for e in json.loads(line)["events"])


def test_replay_of_a_recorded_run(tmp_path, capsys):
    log = tmp_path / "run"
    assert cli.main(["run", str(MISSIONS / "missing_object.yaml"), "--no-live", "--log", str(log)]) == 1
    capsys.readouterr()
    assert cli.main(["replay", str(log)]) == 0
    out = capsys.readouterr().out
    assert "ask object for reach(?): FAILURE (no answer for the object of reach(?))" in out and "halted" in out
    assert cli.main(["replay", str(log), "--failure"]) == 0
    assert "FAILURE  ask object for reach(?)" in capsys.readouterr().out
    assert cli.main(["replay", str(tmp_path / "nothing")]) == 2
    assert "not a run log" in capsys.readouterr().err


def test_an_instruction_mission_succeeds(tmp_path):
    code, s, _ = _run(tmp_path, MISSIONS / "pick_give.yaml")
    assert code == 0 and s["success"], s
    assert s["plan"][-3:] == ["give(can, person)", "release(can)", "retract()"] and s["parse_s"] > 0


def test_a_missing_object_halts_naming_the_slot_and_an_answer_completes_it(tmp_path):
    code, s, _ = _run(tmp_path, MISSIONS / "missing_object.yaml")
    assert code == 1 and not s["success"] and s["halted"] == "no answer for the object of reach(?)"
    code, s, _ = _run(tmp_path, MISSIONS / "missing_object.yaml", "--answer", "object=can")
    assert code == 0 and s["success"]


def test_an_object_removed_from_the_scene_halts_with_not_found(tmp_path):
    p = _write(tmp_path, "world: {scene: tabletop, seed: 0, objects: {can: null}}\n"
                         "instruction: \"put the can on the tray\"\n")
    code, s, _ = _run(tmp_path, p)
    assert code == 1 and s["halted"].startswith("locate(can): can not found in the wrist camera view after scanning")


def test_record_writes_a_video_of_the_run(tmp_path):
    import cv2

    video = tmp_path / "run.mp4"
    code, s, _ = _run(tmp_path, MISSIONS / "missing_object.yaml", "--answer", "object=can", "--record", str(video))
    assert code == 0 and s["success"]
    cap = cv2.VideoCapture(str(video))
    n = int(cap.get(cv2.CAP_PROP_FRAME_COUNT))
    assert abs(n - 15 * s["sim_s"]) < 3 and cap.get(cv2.CAP_PROP_FRAME_WIDTH) == 480


def test_ctrl_c_halts_and_writes_the_logs(tmp_path, monkeypatch):
    from instruct2act.worlds.world import World

    step = World.step
    calls = {"n": 0}

    def interrupted(self, n=1):
        calls["n"] += 1
        if calls["n"] == 600:
            raise KeyboardInterrupt
        return step(self, n)
    monkeypatch.setattr(World, "step", interrupted)
    code, s, log = _run(tmp_path, MISSIONS / "plan.yaml")
    assert code == 130 and s["halted"] == "interrupted" and not s["success"]
    assert (log / "episode.jsonl").stat().st_size > 0


def test_the_live_view_redraws_in_place_with_status_colours_and_folds_finished_templates():
    from instruct2act.executive.live import LiveView, tree_lines

    reg = _fake()
    root = compile_plan(PICK_PLACE + PICK_PLACE, reg, Answers({}, interactive=False), ["can", "tray"])
    for node in root.iterate():
        node.setup(io=_Clock())
    out = io.StringIO()
    view = LiveView(stream=out, fps=1e9)
    frames = []
    for _ in range(200):
        root.tick_once()
        view.update(root, 1.0, 2.0)
        frames.append(out.getvalue())
        out.seek(0)
        out.truncate()
        if root.status != Status.RUNNING:
            break
    assert root.status == Status.SUCCESS
    assert frames[0].count("\x1b[2J") == 1 and all("\x1b[2J" not in f for f in frames[1:])
    assert all(f.rstrip().endswith("\x1b[J") or f.endswith("\x1b[J") for f in frames)
    mid = next(f for f in frames if "step: retract()" in f)        # the first template's retract, running
    assert "\x1b[33m" in mid and "\x1b[32m" in mid                     # running yellow, finished green
    plain = tree_lines(root, colour=False)
    assert plain[0].endswith("[✓]") and len(plain) == 1 + 2          # the finished templates folded to a line
    assert all(" …" in x for x in plain[1:])
    short = tree_lines(root, colour=False, max_lines=2)
    assert len(short) == 2


def test_the_live_view_clips_to_the_terminal_without_cutting_colour_codes():
    from instruct2act.executive.live import _clip

    s = "\x1b[31mabcdef\x1b[0m"
    assert _clip(s, 3) == "\x1b[31mabc\x1b[0m"


def test_run_on_a_terminal_draws_the_live_tree(tmp_path):
    import os
    import pty
    import subprocess

    master, slave = pty.openpty()
    proc = subprocess.Popen([sys.executable, "-m", "instruct2act.executive.cli", "run",
                             str(MISSIONS / "missing_object.yaml"), "--log", str(tmp_path / "log")],
                            stdin=subprocess.DEVNULL, stdout=slave, stderr=slave, close_fds=True)
    os.close(slave)
    chunks = []
    while True:
        try:
            data = os.read(master, 65536)
        except OSError:
            break
        if not data:
            break
        chunks.append(data)
    proc.wait(timeout=120)
    os.close(master)
    text = b"".join(chunks).decode("utf-8", "replace")
    assert proc.returncode == 1
    assert "\x1b[H" in text and "simulated" in text and "\x1b[31m" in text      # redrawn, the failure in red
    assert "no answer for the object of reach(?)" in text


def test_gui_without_a_display_is_a_one_line_error(tmp_path, monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    assert cli.main(["run", str(MISSIONS / "plan.yaml"), "--gui", "--log", str(tmp_path / "l")]) == 2
    err = capsys.readouterr().err
    assert "--gui needs a display" in err and "Traceback" not in err
