"""No case file, --set or --name can add a LAMMPS command to a deck: hostile strings (line breaks,
'&' continuations, '$' and '${}' variables, quotes, '#') in the free text and the paths that reach
a deck are rendered, and the deck is read the way LAMMPS reads its input (continuation lines
joined, comments dropped outside quotes, one command per line): it must hold exactly the commands
of the same deck rendered from plain strings."""

import io
import json
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest
import yaml

from sphsplat import cli, config, render, runner
from sphsplat.resources import inputs_dir

CASE1 = inputs_dir() / "case1.yaml"
COARSE = ["resolution.spacing_m=1.0e-4", "domain.half_width_m=4.0e-3"]

HOSTILE = [
    "text\nshell touch X",
    "text\r\nshell touch X",
    "text\rshell touch X",
    "text \u2028shell touch X\u2029include evil.lmp",
    "text &\nshell touch X",
    "text &",
    '${x} $x $(v_a) "quoted # not a comment" \'single\' """triple"""',
    '"\nshell touch X\n"',
    "'''\nvariable a string b\n'''",
    "# \nvariable a equal 1\npython f source here",
    "\x0bshell touch X\x0cinclude x\x1b[2J",
    "\\\nshell touch X",
    "a" * 5000 + "\nshell touch X",
]


def lammps_commands(deck: str) -> list[str]:
    """The commands LAMMPS reads from a deck: a line ending in '&' continues on the next, '#'
    outside quotes starts a comment, triple quotes span lines; blank lines are no command."""
    out, buf, in_triple = [], "", False
    for line in deck.split("\n"):
        buf = buf + line if buf else line
        if buf.count('"""') % 2 == 1:  # inside a triple-quoted argument: the line goes on
            buf += "\n"
            continue
        if buf.rstrip().endswith("&"):
            buf = buf.rstrip()[:-1]
            continue
        text, quote, i = [], None, 0
        while i < len(buf):
            ch = buf[i]
            if quote is None and buf.startswith('"""', i):
                j = buf.find('"""', i + 3)
                text.append(buf[i : j + 3])
                i = j + 3
                continue
            if quote is None and ch in "\"'":
                quote = ch
            elif quote == ch:
                quote = None
            elif quote is None and ch == "#":
                break
            text.append(ch)
            i += 1
        words = "".join(text).split()
        if words:
            out.append(" ".join(words))
        buf = ""
    assert not in_triple
    return out


def deck_for(description="plain", case_file="inputs/case1.yaml", name="case1"):
    case = config.load(CASE1, COARSE)
    case["description"] = description
    case["name"] = name  # past validation: the template escapes it too
    return runner.plan(case, case_file)["deck"]


@pytest.fixture(scope="module")
def plain():
    return lammps_commands(deck_for())


def test_the_reader_sees_the_templates_commands(plain):
    words = {c.split()[0] for c in plain}
    assert {"units", "atom_style", "read_data", "pair_style", "run"} <= words
    assert not words & {"shell", "include", "python"}


@pytest.mark.parametrize("text", HOSTILE, ids=range(len(HOSTILE)))
def test_hostile_description_adds_no_command(plain, text):
    assert lammps_commands(deck_for(description=text)) == plain


@pytest.mark.parametrize("text", HOSTILE, ids=range(len(HOSTILE)))
def test_hostile_case_path_and_name_add_no_command(plain, text):
    assert lammps_commands(deck_for(case_file=f"inputs/{text}.yaml", name=f"n{text}")) == plain


def test_comment_text_strips_lammps_syntax():
    out = render.comment_text("a\nb & $x ${y} \"q\" 'r' #c {z} `w` \\ \u2028 \x00 end")
    assert "\n" not in out and not set(out) & render.LAMMPS_SIGNIFICANT
    assert out.split() == ["a", "b", "x", "y", "q", "r", "c", "z", "w", "end"]
    assert len(render.comment_text("x" * 10000)) <= render.COMMENT_MAX


def _cli(argv):
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        rc = cli.main(argv)
    return rc, out.getvalue(), err.getvalue()


def test_through_the_command_line(tmp_path, plain):
    """A case file sent by someone else, kept at a hostile path, with a hostile description:
    rendered through ``sphsplat render``, the deck has the template's commands only; attempts
    to smuggle a command through a field that reaches the deck as a word are refused."""
    d = tmp_path / "a\nshell touch X &"
    d.mkdir()
    raw = yaml.safe_load(CASE1.read_text())
    raw["description"] = "splat\nshell touch X\ninclude evil.lmp\nvariable a equal 1\npython f source x"
    f = d / "case $x.yaml"
    f.write_text(yaml.safe_dump(raw))
    runs = tmp_path / "runs"
    rc, out, err = _cli(
        ["render", str(f), "--runs-dir", str(runs), "--name", "case1"] + sum((["--set", s] for s in COARSE), [])
    )
    assert rc == 0, err
    (deck,) = runs.glob("case1/*/deck.lmp")
    assert lammps_commands(deck.read_text()) == plain
    for field in (
        "sph.kernel",
        "sph.eos",
        "substrate.kind",
        "wall.slip",
        "numbers.reference_length",
        "sph.style",
        "thermal.mode",
    ):
        rc, out, err = _cli(
            [
                "render",
                str(CASE1),
                "--runs-dir",
                str(runs),
                "--set",
                f"{field}={json.dumps('cubic' + chr(10) + 'shell touch X')}",
            ]
        )
        assert rc == cli.EXIT_INPUT and field.split(".")[0] in err and len(err.strip().splitlines()) == 1
    for value in ("1.0\nshell touch X", "'1e-4 & shell touch X'", "${x}", "[1, 2]"):
        rc, out, err = _cli(["render", str(CASE1), "--runs-dir", str(runs), "--set", f"resolution.spacing_m={value}"])
        assert rc == cli.EXIT_INPUT and "resolution.spacing_m" in err
    assert not Path("X").exists() and not (tmp_path / "X").exists()
