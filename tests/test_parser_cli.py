"""`instruct2act parse`: JSON form, batches from a file, bad input, offline embedder errors."""
import json
import subprocess
import sys

import pytest

from instruct2act.executive import cli




def _parse(capsys, *argv):
    code = cli.main(["parse", *argv])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_json_form_of_one_instruction(capsys):
    code, out, _ = _parse(capsys, "Could you put the red can in the box, please?", "--json")
    assert code == 0
    r = json.loads(out)
    assert list(r)[:3] == ["instruction", "plan", "unsupported"]
    assert r["plan"] == ["reach(can)", "grasp(can)", "lift(can)", "move(can, box)", "place(can, box)",
                         "release(can)", "retract()"]
    assert r["unsupported"] is False and len(r["step_confidence"]) == 7 and isinstance(r["uncertain"], bool)
    assert r["members_agree"] is True  # one clear instruction: the ensemble's members agree


def test_file_keeps_order_and_answers_bad_lines(tmp_path, capsys):
    f = tmp_path / "in.txt"
    lines = ["wipe the table", "?!...", "sing me a song", "before you wipe the table, put the apple on the plate",
             "把杯子放在托盘上", "pick up " + "the red can and " * 120 + "the box"]
    f.write_text("\n".join(lines[:2]) + "\n\n" + "\n".join(lines[2:]) + "\n")
    code, out, _ = _parse(capsys, "--file", str(f), "--json")
    rows = [json.loads(line) for line in out.splitlines()]
    assert code == 0 and [r["instruction"] for r in rows] == lines
    assert rows[0]["plan"] == ["reach(sponge)", "grasp(sponge)", "wipe(table)", "release(sponge)", "retract()"]
    assert rows[3]["plan"][3] == "move(apple, plate)" and rows[3]["plan"][-3] == "wipe(table)"
    for i, why in [(1, "no words"), (2, None), (4, "not English"), (5, "too long")]:
        assert rows[i]["unsupported"] is True and rows[i]["plan"] == []
        if why:
            assert why in rows[i]["reason"]


def test_text_output(capsys):
    code, out, _ = _parse(capsys, "hand me the tumbler")
    assert code == 0
    assert out.startswith("reach(glass), grasp(glass), lift(glass), move(glass, person), give(glass, person)")


@pytest.mark.parametrize("argv, match", [
    ([""], "empty"), (["   "], "empty"), ([], "exactly one of TEXT or --file"),
    (["--file", "/nonexistent/x.txt"], "no such file"), (["hi", "--model", "nope"], "no parser weights"),
    (["hi", "--embedder", "bert-large-uncased"], "not available locally"),
    (["hi", "--embedder", "/tmp"], "no config.json"), (["hi", "--threads", "0"], "--threads must be at least 1"),
])
def test_bad_input_is_exit_2_with_one_line(capsys, argv, match):
    code, _, err = _parse(capsys, *argv)
    assert code == 2
    assert err.startswith("instruct2act: error:") and match in err and len(err.strip().splitlines()) == 1


def test_console_command_starts_without_pybullet_or_sympy():
    # sympy comes in through torch's symbolic shapes (a key-padding-mask check): 1.3 s of start-up
    code = ("import sys, io, contextlib; from instruct2act.executive import cli; "
            "buf = io.StringIO()\nwith contextlib.redirect_stdout(buf): c = cli.main(['parse', 'stir the mug'])\n"
            "assert c == 0 and 'stir(mug)' in buf.getvalue(), buf.getvalue()\n"
            "assert 'pybullet' not in sys.modules\n"
            "assert 'sympy' not in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


def test_parser_errors_share_one_base():
    from instruct2act.parser import embedder, errors, grammar, inference, precision, train

    for cls in (grammar.PlanError, train.DataError, inference.InputError, embedder.EmbedderError,
                precision.PrecisionError):
        assert issubclass(cls, errors.ParserError) and cls.exit_code == 2
    assert issubclass(errors.ParserError, ValueError) and issubclass(embedder.EmbedderError, RuntimeError)
