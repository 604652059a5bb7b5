"""``sphsplat analyze`` on broken, stale, truncated and read-only run folders: exit 2 (not a run
folder) or 3 (a run that did not end ok, or contents that cannot be analysed) with one line and no
traceback; a failed analysis leaves nothing behind; only a run that ended ok reports ok; the
first record of a run is never rewritten."""

import io
import json
import os
from contextlib import redirect_stderr, redirect_stdout

import pytest

from sphsplat import cli, rundir
from test_postproc_analyze import make_run


def analyze(path, *extra):
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        rc = cli.main(["analyze", str(path), *extra])
    return rc, out.getvalue(), err.getvalue()


def snapshot(path):
    return {
        str(p.relative_to(path)): (os.readlink(p) if p.is_symlink() else p.is_dir() or p.read_bytes())
        for p in sorted(path.rglob("*"))
    }


def good_run(tmp_path, status="ok"):
    run = make_run(tmp_path)
    if status is not None:
        rundir.write_status(run, status)
    return run


def test_a_run_that_ended_ok_is_ok_and_its_first_record_stays(tmp_path):
    run = good_run(tmp_path)
    rc, out, err = analyze(run, "--runs-dir", str(tmp_path / "runs"))
    assert rc == 0, err
    first = (run / "metrics.json").read_bytes()
    assert json.loads(first)["status"] == "ok"
    rc, out, err = analyze(run, "--runs-dir", str(tmp_path / "runs"))
    assert rc == 0 and (run / "metrics.json").read_bytes() == first
    (again,) = run.glob("analysis-*")
    assert (again / "metrics.json").exists() and (again / "snapshots.png").exists()
    assert not (tmp_path / "runs").exists()


@pytest.mark.parametrize(
    "status, expected",
    [
        (None, "unknown (no status file)"),  # a missing status is not ok
        ("running\npid: 999999999\nhost: " + os.uname().nodename, "killed"),  # stale: its driver is gone
        ("failed: density", "failed: density"),
        ("interrupted", "interrupted"),
    ],
)
def test_a_run_that_did_not_end_ok_is_not_ok(tmp_path, status, expected):
    run = make_run(tmp_path)
    if status is not None:
        (run / "status").write_text(status + "\n")
    rc, out, err = analyze(run)
    assert rc == cli.EXIT_RUN and json.loads((run / "metrics.json").read_text())["status"] == expected
    assert len(err.strip().splitlines()) <= 2 and "Traceback" not in err


def test_run_info_cannot_overrule_the_status_file(tmp_path):
    run = good_run(tmp_path, status="interrupted")
    (run / "run_info.json").write_text(json.dumps({"status": "ok"}))
    rc, _, _ = analyze(run)
    assert rc == cli.EXIT_RUN


def test_a_cut_dump_is_not_ok(tmp_path):
    run = make_run(tmp_path, cut_tail=50)
    rundir.write_status(run, "ok")
    rc, out, err = analyze(run)
    m = json.loads((run / "metrics.json").read_text())
    assert rc == cli.EXIT_RUN and m["status"] == "failed: dump cut short" and "cut short" in m["diagnosis"]


def _folders(tmp_path):
    yield "missing", tmp_path / "nope", 2
    f = tmp_path / "afile"
    f.write_text("x")
    yield "a file", f, 2
    (tmp_path / "empty").mkdir()
    yield "empty", tmp_path / "empty", 2
    parent = tmp_path / "runs" / "case1"
    (parent / "20260101-000000").mkdir(parents=True)
    (parent / "20260101-000000" / "case.json").write_text("{}")
    (parent / "latest").symlink_to("20260101-000000")
    yield "the case's folder", parent, 2
    (tmp_path / "runs" / "case2").mkdir()
    (tmp_path / "runs" / "case2" / "latest").symlink_to("gone")
    yield "dangling latest", tmp_path / "runs" / "case2" / "latest", 2
    for name, content in (
        ("garbage json", b"{not json"),
        ("binary json", bytes(range(256))),
        ("json list", b"[1, 2]"),
        ("empty json", b""),
    ):
        d = tmp_path / name.replace(" ", "_")
        d.mkdir()
        (d / "case.json").write_bytes(content)
        yield name, d, 3
    for name, content in (
        ("garbage dump", b"ITEM: TIMESTEP\nnot-a-number\n"),
        ("binary dump", bytes(range(256)) * 8),
        ("garbage log", None),
    ):
        (tmp_path / name.replace(" ", "_")).mkdir()
        run = make_run(tmp_path / name.replace(" ", "_"))
        rundir.write_status(run, "ok")
        if content is None:
            (run / "log.lammps").write_bytes(bytes(range(256)) * 8)
            (run / "run_info.json").write_bytes(b"\xff\xfe")
            yield name, run, None  # analysed: what is there is used
            continue
        (run / "dump.lammpstrj").write_bytes(content)
        yield name, run, 3


def test_broken_folders_get_one_line_and_leave_nothing(tmp_path):
    seen = 0
    for name, path, want in _folders(tmp_path):
        seen += 1
        before = snapshot(tmp_path)
        rc, out, err = analyze(path)
        if want is None:
            assert rc in (0, cli.EXIT_RUN) and "Traceback" not in err, (name, err)
            continue
        assert rc == want, (name, rc, err)
        lines = err.strip().splitlines()
        assert len(lines) == 1 and "Traceback" not in err, (name, err)
        assert out == "" and snapshot(tmp_path) == before, name
    assert seen == 12


def test_a_read_only_run_is_analysed_elsewhere(tmp_path, monkeypatch):
    """A run folder this user cannot write (tests run as any user, so the check is stubbed) is
    analysed into RUNS/analyses/<timestamp>; the run folder is not touched."""
    run = good_run(tmp_path)
    before = snapshot(run)
    real = os.access
    monkeypatch.setattr(cli.os, "access", lambda p, mode: False if os.fspath(p) == os.fspath(run) else real(p, mode))
    rc, out, err = analyze(run, "--runs-dir", str(tmp_path / "runs"))
    assert rc == 0, err
    assert snapshot(run) == before
    (out_dir,) = (tmp_path / "runs" / "analyses").iterdir()
    assert json.loads((out_dir / "metrics.json").read_text())["status"] == "ok"


def test_the_module_entry_point_also_keeps_the_first_record(tmp_path):
    from sphsplat.postproc.analyze import main

    run = good_run(tmp_path)
    assert main([str(run)]) == 0 and main([str(run)]) == 0
    assert len(list(run.glob("analysis-*/metrics.json"))) == 1 and (run / "metrics.json").exists()
