"""Conventions of the source tree: product text speaks of the product, Make targets that name no
file are phony, and `make clean` removes only build products and caches."""

import re
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
#: product text: the package (code, templates, shipped cases, plugin sources), the docs, the Makefile
PRODUCT = [
    p
    for p in (REPO / "src" / "sphsplat").rglob("*")
    if p.is_file() and p.suffix in (".py", ".j2", ".yaml", ".cpp", ".h", ".txt", ".md") and "__pycache__" not in p.parts
]
PRODUCT += sorted((REPO / "docs").rglob("*.md")) + [REPO / "Makefile", REPO / "tests" / "reference" / "verify.yaml"]
TRACKER = re.compile(r"\bissues?\s*#?\d+|\bthe issue\b|\bissue's\b", re.I)


def test_product_text_names_no_tracker_entries():
    hits = [
        f"{p.relative_to(REPO)}:{i}: {line.strip()}"
        for p in PRODUCT
        for i, line in enumerate(p.read_text(errors="replace").splitlines(), 1)
        if TRACKER.search(line)
    ]
    assert not hits, "product text should describe the product, not its issue tracker:\n" + "\n".join(hits)


def _make_targets() -> tuple[set[str], set[str]]:
    text = (REPO / "Makefile").read_text().replace("\\\n", " ")
    # lists of names (CASES); a variable that computes a path ($(STAMP)) stays a file name
    variables = {k: v for k, v in re.findall(r"^([A-Z_]+)\s*:?=\s*(.*)$", text, re.M) if "$(" not in v and "/" not in v}
    targets = set()
    for m in re.finditer(r"^([^\s#:=][^:=\n]*):(?!=)", text, re.M):
        for t in m.group(1).split():
            targets.update(variables.get(t[2:-1], t).split())
    phony = set()
    for m in re.finditer(r"^\.PHONY:(.*)$", text, re.M):
        for t in m.group(1).split():
            phony.update(variables.get(t[2:-1], t).split())
    return targets - {".PHONY"}, phony


def test_every_make_target_that_names_no_file_is_phony():
    targets, phony = _make_targets()
    files = {t for t in targets if t.startswith("$(") or "/" in t or "." in t}  # $(STAMP), a file
    assert {"test", "test-fast", "lint", "golden", "verify", "clean"} <= targets
    assert targets - files - phony == set(), "add these to .PHONY"
    assert phony - targets == set(), "phony names without a rule"


@pytest.mark.skipif(shutil.which("make") is None, reason="no make")
def test_make_clean_removes_only_build_products_and_caches():
    out = subprocess.run(["make", "-n", "clean"], cwd=REPO, capture_output=True, text=True, check=True).stdout
    removed = [w for line in out.splitlines() if line.startswith("rm ") for w in line.split()[2:]]
    allowed = {"build", "dist", "src/*.egg-info", ".venv/share/sphsplat/plugin", ".pytest_cache", ".ruff_cache"}
    assert removed and set(removed) <= allowed, removed
    # (the commands, not make's "Entering directory" lines: a checkout's path may contain "runs")
    commands = "\n".join(line for line in out.splitlines() if not line.startswith("make"))
    assert "runs" not in commands and "-name __pycache__" in commands
