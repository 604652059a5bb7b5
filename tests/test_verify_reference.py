"""The verification reference file (tests/reference/verify.yaml) is complete and is what judges.

No LAMMPS: these check the file against the problem registry, the judging rules, and the
kernel-moment information, from exact lattice sums in numpy.
"""

import json
import math

import numpy as np
import pytest

from sphsplat.verify import problems, reference
from sphsplat.verify.__main__ import main as verify_main


def test_every_judged_row_has_a_tolerance_and_a_source(verify_reference):
    rows = {row: name for name, p in problems.PROBLEMS.items() for row in p.judged_rows}
    missing = sorted(set(rows) - set(verify_reference.tolerances))
    assert not missing, f"rows without an entry under tolerances: in {verify_reference.path}: {missing}"
    stale = sorted(set(verify_reference.tolerances) - set(rows))
    assert not stale, f"entries of {verify_reference.path} that no registered problem judges: {stale}"
    for row, name in rows.items():
        tol = verify_reference.tolerances[row]
        assert tol.tolerance > 0 and math.isfinite(tol.tolerance), row
        assert len(tol.source) > 40 and len(tol.measure) > 10, f"{row}: say where the tolerance comes from"
        # a tolerance stated at a level the problem never runs would never judge anything
        assert tol.judged_at is None or tol.judged_at in problems.PROBLEMS[name].levels, (row, tol.judged_at)
    assert verify_reference.target("kernel_lattice_moments") > 0


def test_judge_uses_the_file(verify_reference):
    row = {"name": "poiseuille", "error": 0.019, "information": False}
    tol = verify_reference.tolerance("poiseuille")
    assert reference.judge(row, tol.judged_at, verify_reference)["passed"] is True
    assert reference.judge({**row, "error": 1.01 * tol.tolerance}, tol.judged_at, verify_reference)["passed"] is False
    assert reference.judge({**row, "error": None}, tol.judged_at, verify_reference)["passed"] is False
    assert reference.judge({**row, "error": math.nan}, tol.judged_at, verify_reference)["passed"] is False
    coarse = reference.judge({**row, "error": 0.5}, 10, verify_reference)
    assert coarse["judged"] is False and coarse["passed"] is None  # feeds the order only
    unknown = reference.judge({"name": "new_problem", "error": 0.0, "information": False}, 10, verify_reference)
    assert unknown["judged"] and unknown["passed"] is False  # no tolerance entry: fails
    info = reference.judge(
        {"name": "kernel_integral_2d_cubic", "error": 1.0, "information": True}, 1.3, verify_reference
    )
    assert info["judged"] is False and info["passed"] is None


@pytest.mark.parametrize(
    "text, field",
    [
        ("tolerances:\n  x: {tolerance: -1, judged_at: null, measure: m, source: s}\n", "tolerances.x.tolerance"),
        ("tolerances:\n  x: {tolerance: 0.1, judged_at: 0, measure: m, source: s}\n", "tolerances.x.judged_at"),
        ("tolerances:\n  x: {tolerance: 0.1, judged_at: null, measure: m}\n", "tolerances.x.source"),
        ("tolerances:\n  x: {tolerance: 0.1, judged_at: null, measure: m, source: s, tol: 2}\n", "unknown keys"),
        ("information: {}\n", "'tolerances'"),
    ],
)
def test_malformed_reference_is_refused(tmp_path, text, field):
    p = tmp_path / "verify.yaml"
    p.write_text(text)
    with pytest.raises(reference.ReferenceError, match=field.replace(".", r"\.")):
        reference.load(p)


def test_verify_exits_2_before_running_when_a_row_has_no_tolerance(tmp_path, verify_reference, capsys):
    text = verify_reference.path.read_text().replace("  elliptical_drop:\n", "  elliptical_drop_renamed:\n")
    p = tmp_path / "verify.yaml"
    p.write_text(text)
    runs = tmp_path / "runs"
    assert verify_main(["--quick", "--only", "elliptical_drop", "--runs-dir", str(runs), "--reference", str(p)]) == 2
    assert "tolerances.elliptical_drop" in capsys.readouterr().err
    assert not runs.exists()
    assert verify_main(["--only", "elliptical_drop", "--reference", str(tmp_path / "none.yaml")]) == 2


def _errors(kernel, dim, lattice, h):
    w, M = problems.kernel_reference(kernel, dim, h, problems.lattice_offsets(lattice, 2 * h + 1e-9))
    return abs(w - 1.0), float(np.max(np.abs(M - np.eye(dim))))


def test_kernel_moment_reach_is_where_both_sums_stay_within_the_target(verify_reference):
    """The information table: at the cases' h = 1.3 dx no kernel keeps both lattice sums within
    the target on the check's lattice; from the reported h/dx on (sampled here at other points
    than the scan's) both are within it, and one scan step below, one is not."""
    target = verify_reference.target("kernel_lattice_moments")
    rows = problems.kernel_target_reach(target)
    assert len(rows) == 2 * len(problems.KERNELS)
    for r in rows:
        assert max(r["integral_error"], r["gradient_moment_error"]) > target, r
        h0 = r["both_within_from_h_over_dx"]
        assert h0 is not None and 1.3 < h0 < 4.0, r
        for h in (h0, 0.5 * (h0 + 4.0) + 0.003, 4.0):
            assert max(_errors(r["kernel"], r["dimension"], r["lattice"], h)) <= target, (r, h)
        assert max(_errors(r["kernel"], r["dimension"], r["lattice"], round(h0 - 0.01, 2))) > target, r


def test_no_simple_lattice_meets_the_target_at_the_cases_h(verify_reference):
    """What the reference file's information entry says: at h = 1.3 dx no kernel keeps both
    sums within the target on any of the simple lattices (square, hex; sc, fcc, bcc)."""
    target = verify_reference.target("kernel_lattice_moments")
    for dim, kinds in problems.OTHER_LATTICES.items():
        for kernel in problems.KERNELS:
            for kind in kinds:
                assert max(_errors(kernel, dim, kind, problems.KERNEL_H_OVER_DX)) > target, (dim, kernel, kind)


@pytest.mark.parametrize("tolerance, code", [(0.5, 1), (2.0, 0)])
def test_verify_exit_code_is_the_judged_rows_verdict(tmp_path, monkeypatch, tolerance, code):
    """A judged row outside its tolerance makes the exit code 1; information rows never count."""
    import sphsplat.verify.__main__ as vm

    def run(level, runs_root):
        return [
            problems._measured("fake", level, 1.0, 0.0, "a judged row"),
            problems._measured("fake_fact", level, 1e9, 0.0, "a fact", information=True),
        ]

    monkeypatch.setattr(vm, "PROBLEMS", {"fake": problems.Problem(run, (5, 10), (5,), ("fake",))})
    p = tmp_path / "verify.yaml"
    p.write_text(f"tolerances:\n  fake: {{tolerance: {tolerance}, judged_at: 10, measure: m, source: s}}\n")
    assert vm.main(["--only", "fake", "--runs-dir", str(tmp_path / "runs"), "--reference", str(p)]) == code
    rows = {
        (r["name"], r["resolution"]): r
        for r in json.loads((tmp_path / "runs" / "verify" / "latest" / "verify.json").read_text())["results"]
    }
    assert rows[("fake", 5)]["judged"] is False and rows[("fake", 10)]["passed"] is (code == 0)
    assert rows[("fake_fact", 10)]["judged"] is False and rows[("fake_fact", 10)]["tolerance"] is None
