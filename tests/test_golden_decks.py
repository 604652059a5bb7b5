"""Each shipped case renders exactly its golden deck (tests/golden/<case>.lmp).

A difference is either a regression or an intended change: in the second case regenerate the
golden decks with `make golden` and commit them with the change that explains the diff.
"""

import difflib

import pytest

import golden_decks


def test_every_case_has_a_golden_deck():
    have = sorted(p.stem for p in golden_decks.GOLDEN_DIR.glob("*.lmp"))
    assert have == golden_decks.cases(), "golden decks out of step with inputs/*.yaml: run `make golden`"


@pytest.mark.parametrize("case", golden_decks.cases())
def test_deck_matches_golden(case):
    golden = golden_decks.golden_path(case)
    assert golden.exists(), f"no golden deck {golden}: run `make golden`"
    want, got = golden.read_text(), golden_decks.render(case)
    if got != want:
        diff = "".join(
            difflib.unified_diff(
                want.splitlines(True),
                got.splitlines(True),
                f"{golden} (golden)",
                f"inputs/{case}.yaml (rendered now)",
                n=2,
            )
        )
        pytest.fail(
            f"the deck of {case} differs from its golden deck; if intended, run `make golden`:\n{diff}", pytrace=False
        )


def test_golden_decks_do_not_name_the_machine():
    for case in golden_decks.cases():
        text = golden_decks.golden_path(case).read_text()
        assert str(golden_decks.PLUGIN_PLACEHOLDER) in text or "plugin" not in text, case
        assert str(golden_decks.GOLDEN_DIR.parent.parent) not in text, case
