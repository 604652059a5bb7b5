"""Golden rendered decks: every shipped case file rendered to tests/golden/<case>.lmp.

``python tests/golden_decks.py`` (``make golden``) rewrites them; tests/test_golden_decks.py
renders each case again and compares it to its golden deck.  The deck names the plugin by
PLUGIN_PLACEHOLDER and the case file by its path relative to the source tree, so a golden deck
does not depend on the machine that rendered it.  Regenerate after an intended change to a
deck, and review the diff.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from sphsplat import config, rundir, runner
from sphsplat.resources import inputs_dir

GOLDEN_DIR = Path(__file__).resolve().parent / "golden"
PLUGIN_PLACEHOLDER = Path("@SPHSPLAT_PLUGIN@")


def cases() -> list[str]:
    return sorted(p.stem for p in inputs_dir().glob("*.yaml"))


def render(case: str) -> str:
    """The deck of inputs/<case>.yaml with its defaults, rendered into a scratch folder."""
    path = inputs_dir() / f"{case}.yaml"
    with tempfile.TemporaryDirectory(prefix=f"golden-{case}-") as d:
        run_dir = Path(d) / case
        run_dir.mkdir()
        runner.prepare(config.load(path, []), f"inputs/{case}.yaml", run_dir, PLUGIN_PLACEHOLDER)
        return (run_dir / rundir.FILES["deck"]).read_text()


def golden_path(case: str) -> Path:
    return GOLDEN_DIR / f"{case}.lmp"


def main() -> int:
    GOLDEN_DIR.mkdir(exist_ok=True)
    names = cases()
    for stale in sorted(set(p.stem for p in GOLDEN_DIR.glob("*.lmp")) - set(names)):
        golden_path(stale).unlink()
        print(f"removed {golden_path(stale)} (no inputs/{stale}.yaml)")
    for case in names:
        p = golden_path(case)
        deck = render(case)
        old = p.read_text() if p.exists() else None
        p.write_text(deck)
        print(f"{'unchanged' if old == deck else 'written  '} {p}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
