"""The `instruct2act` command: dispatch, help of every sub-command, errors as one line."""
import subprocess
import sys

import pytest

from instruct2act.executive import cli


def _leaves(group, prefix=()):
    for name, entry in group.items():
        if isinstance(entry, dict):
            yield from _leaves(entry, prefix + (name,))
        else:
            yield prefix + (name,)


@pytest.mark.parametrize("path", list(_leaves(cli.COMMANDS)), ids=" ".join)
def test_every_command_has_help(path, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(list(path) + ["--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert "usage:" in out and " ".join(path) in out


def test_unknown_command_is_exit_2(capsys):
    assert cli.main(["fly"]) == 2
    err = capsys.readouterr().err
    assert "unknown command 'fly'" in err and "parse" in err


def test_group_without_command_lists_its_commands(capsys):
    assert cli.main(["bench"]) == 2
    assert "datrn" in capsys.readouterr().out


def test_console_script_is_installed():
    out = subprocess.run([sys.executable, "-m", "instruct2act.executive.cli", "--help"],
                         capture_output=True, text=True, check=True).stdout
    assert "commands:" in out
