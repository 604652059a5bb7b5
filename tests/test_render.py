"""Rendered decks hold only what their scene needs."""

import json
import re

import pytest

from sphsplat import config, runner


def render(case_path, tmp_path, name, *overrides):
    c = config.load(case_path(name), list(overrides))
    run_dir = tmp_path / "run"
    run_dir.mkdir(parents=True)
    resolved = runner.prepare(c, str(case_path(name)), run_dir)
    return (run_dir / "deck.lmp").read_text(), resolved, run_dir


def commands(deck: str) -> list[str]:
    return [l for l in deck.splitlines() if l.strip() and not l.lstrip().startswith("#")]


def test_case1_deck_is_smooth_without_thermal_or_capture(case_path, tmp_path):
    deck, res, run_dir = render(case_path, tmp_path, "case1")
    cmds = "\n".join(commands(deck))
    assert "rough" not in cmds
    assert not re.search(r"heatconduction|fix\s+\S+\s+\S+\s+(capture|solidify|front|enthalpy)|temperature", cmds)
    assert "group           oxide type 2" in cmds
    assert "plugin          load" in cmds and "sph/wcsph" in cmds
    assert (run_dir / "particles.data").exists() and (run_dir / "case.json").exists()


def test_case2_deck_has_its_rough_substrate(case_path, tmp_path):
    deck, res, _ = render(case_path, tmp_path, "case2")
    cmds = "\n".join(commands(deck))
    assert "variable        rough_A equal 6.25e-05" in cmds
    assert "variable        rough_lambda equal 0.00025" in cmds
    assert re.search(r"variable\s+surface atom .*cos\(2\*PI\*x/v_rough_lambda\)", cmds)
    assert res["scene"]["measured_Ra_m"] == pytest.approx(6.25e-5, rel=0.02)


def test_no_oxide_no_oxide_type(case_path, tmp_path):
    deck, res, _ = render(case_path, tmp_path, "case1", "droplet.oxide_layer=false")
    assert "oxide" not in "\n".join(commands(deck))
    assert res["types"] == {"liquid": 1, "substrate": 2}
    assert "2 atom types" in (tmp_path / "run" / "particles.data").read_text()


def test_stock_deck_loads_no_plugin(case_path, tmp_path):
    deck, _, _ = render(case_path, tmp_path, "case1", "sph.style=stock", "wall.slip=free")
    cmds = "\n".join(commands(deck))
    assert "plugin" not in cmds and "sph/taitwater/morris" in cmds


def test_free_slip_deck_has_no_boundary_drag(case_path, tmp_path):
    deck, _, _ = render(case_path, tmp_path, "case1", "wall.slip=free")
    pair = [l for l in commands(deck) if l.startswith("pair_style")]
    assert len(pair) == 1 and "hybrid/overlay" not in pair[0] and " boundary " not in pair[0]
    deck_ns, _, _ = render(case_path, tmp_path / "ns", "case1", "wall.slip=no-slip")
    pair_ns = [l for l in commands(deck_ns) if l.startswith("pair_style")]
    assert "hybrid/overlay" in pair_ns[0] and " boundary 3 " in pair_ns[0]


def test_resolved_case_records_numbers_and_limits(case_path, tmp_path):
    _, _, run_dir = render(case_path, tmp_path, "case1")
    res = json.loads((run_dir / "case.json").read_text())
    assert res["derived"]["dt_binding"] in res["derived"]["dt_limits_s"]
    assert set(res["derived"]["numbers"]) >= {"Re_paper", "Fr_paper", "Re_D", "Fr_D", "Mach"}


def test_run_folders_are_never_replaced(tmp_path):
    a = runner.new_run_dir(tmp_path, "x")
    b = runner.new_run_dir(tmp_path, "x")
    assert a != b and a.exists() and b.exists()
    runner.point_latest(a)
    runner.point_latest(b)
    assert (tmp_path / "x" / "latest").resolve() == b.resolve()
