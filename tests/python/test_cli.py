"""The command line: readable help, and a bad --out found before anything is computed."""

import re
import subprocess
import sys

import pytest

from dem_shapes import cli
from dem_shapes.scenes import SCENES


def _help(*args):
    out = subprocess.run(
        [sys.executable, "-m", "dem_shapes", *args, "--help"],
        capture_output=True,
        text=True,
        check=True,
    )
    return out.stdout


def test_top_level_help_is_plain_text():
    text = _help()
    assert "``" not in text and ":func:" not in text
    assert not re.search(r"^\s*\.\. ", text, re.MULTILINE)  # no reStructuredText directive
    for command in ("run NAME", "combine", "bench cost|accuracy"):
        assert command in text
    assert "Soltanbeigi" in text


def test_run_help_describes_every_scene():
    text = _help("run")
    for name in SCENES:
        line = next((ln for ln in text.splitlines() if ln.strip().startswith(name + " ")), "")
        assert len(line.split()) > 5, (name, line)  # the name and what the scene measures
    assert "--quick" in text and "--resume" in text and "variant" in text
    assert max(len(ln) for ln in text.splitlines()) <= 80  # wrapped for a terminal


@pytest.mark.parametrize("kind", ["a file", "under a file"])
def test_bad_out_is_refused_before_the_scene_runs(tmp_path, monkeypatch, capsys, kind):
    ran = []
    monkeypatch.setitem(SCENES, "impact", lambda **kw: ran.append(kw))
    blocker = tmp_path / "taken"
    blocker.write_text("")
    out = blocker if kind == "a file" else blocker / "results"
    assert cli.main(["run", "impact", "--quick", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("dem-shapes: error: --out = ")
    assert str(out) in err
    assert ("not a directory" in err) if kind == "a file" else ("cannot create" in err)
    assert ran == []  # nothing was computed


def test_out_check_names_the_option_and_creates_the_directory(tmp_path):
    with pytest.raises(cli.InvalidParameterError) as e:
        cli.check_out_dir(__file__)
    assert e.value.parameter == "--out"
    made = cli.check_out_dir(tmp_path / "a" / "b")
    assert made.is_dir() and list(made.iterdir()) == []  # the probe file is gone again


def test_unwritable_out_is_refused(tmp_path, monkeypatch):
    import tempfile

    def refuse(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(tempfile, "NamedTemporaryFile", refuse)
    with pytest.raises(cli.InvalidParameterError, match="not writable.*Permission denied"):
        cli.check_out_dir(tmp_path)
