"""The tolerances verification results are judged by, read from a reference file.

The file (``tests/reference/verify.yaml`` in the source tree) lives beside the tests, not in the
code under test, so that loosening a tolerance is a visible change to a reviewed data file with
its source beside it.  Its layout::

    tolerances:
      <row name>:                 # the name of a result row (Result.name)
        tolerance: 0.02           # the row passes when its error is at most this
        judged_at: 40             # the level it is judged at; null: every level
        measure: ...              # what the error is
        source: ...               # where the exact answer and the tolerance come from
    information:
      <topic>:                    # reference values reported, not judged
        target: 1.0e-3
        source: ...

:func:`judge` turns a result into a verdict: a row with ``information`` set is reported only; a
row with a tolerance entry is judged at its level (coarser levels feed only the observed order);
a row without an entry fails, so a new problem cannot pass by having no tolerance.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import yaml

#: where ``python -m sphsplat.verify`` looks when no --reference is given (relative to the
#: working directory: the source tree), unless SPHSPLAT_VERIFY_REFERENCE names another file
DEFAULT_PATH = Path("tests") / "reference" / "verify.yaml"
ENV = "SPHSPLAT_VERIFY_REFERENCE"


class ReferenceError(ValueError):
    """The reference file is missing or malformed (one line naming the entry and what is wrong)."""


@dataclass(frozen=True)
class Tolerance:
    name: str
    tolerance: float
    judged_at: int | None
    measure: str
    source: str


@dataclass(frozen=True)
class Reference:
    path: Path
    tolerances: dict[str, Tolerance]
    information: dict[str, dict]

    def tolerance(self, name: str) -> Tolerance:
        if name not in self.tolerances:
            raise ReferenceError(f"{self.path}: no tolerance for row '{name}' (add tolerances.{name})")
        return self.tolerances[name]

    def target(self, topic: str) -> float:
        try:
            return float(self.information[topic]["target"])
        except (KeyError, TypeError, ValueError):
            raise ReferenceError(f"{self.path}: information.{topic}.target: expected a number") from None


def default_path() -> Path:
    return Path(os.environ.get(ENV) or DEFAULT_PATH)


def load(path: Path | str | None = None) -> Reference:
    path = Path(path) if path is not None else default_path()
    if not path.is_file():
        raise ReferenceError(
            f"verification reference file {path} not found: pass --reference PATH "
            f"or set {ENV} (the source tree has {DEFAULT_PATH})"
        )
    data = yaml.safe_load(path.read_text()) or {}
    if not isinstance(data, dict) or not isinstance(data.get("tolerances"), dict):
        raise ReferenceError(f"{path}: expected a mapping with a 'tolerances' mapping")
    tols = {}
    for name, entry in data["tolerances"].items():
        where = f"{path}: tolerances.{name}"
        if not isinstance(entry, dict):
            raise ReferenceError(f"{where}: expected a mapping with tolerance, judged_at, measure, source")
        tol = entry.get("tolerance")
        if isinstance(tol, bool) or not isinstance(tol, (int, float)) or not math.isfinite(tol) or tol <= 0:
            raise ReferenceError(f"{where}.tolerance = {tol!r}: expected a positive finite number")
        at = entry.get("judged_at")
        if at is not None and (isinstance(at, bool) or not isinstance(at, int) or at <= 0):
            raise ReferenceError(f"{where}.judged_at = {at!r}: expected a positive integer level or null")
        for key in ("measure", "source"):
            if not isinstance(entry.get(key), str) or not entry[key].strip():
                raise ReferenceError(f"{where}.{key}: expected a non-empty text")
        unknown = set(entry) - {"tolerance", "judged_at", "measure", "source"}
        if unknown:
            raise ReferenceError(f"{where}: unknown keys {sorted(unknown)}")
        tols[name] = Tolerance(name, float(tol), at, entry["measure"].strip(), " ".join(entry["source"].split()))
    info = data.get("information") or {}
    if not isinstance(info, dict):
        raise ReferenceError(f"{path}: information: expected a mapping")
    return Reference(path, tols, info)


def judge(row: dict, level: float, ref: Reference) -> dict:
    """Add ``tolerance``, ``judged``, ``passed`` and ``tolerance_source`` to a result row (a
    Result.as_dict()) measured at ``level``, and return it."""
    name = row["name"]
    if row.get("information"):
        return {**row, "tolerance": None, "judged": False, "passed": None, "tolerance_source": None}
    tol = ref.tolerances.get(name)
    if tol is None:
        return {
            **row,
            "tolerance": None,
            "judged": True,
            "passed": False,
            "tolerance_source": f"no entry tolerances.{name} in {ref.path}",
        }
    judged = tol.judged_at is None or level == tol.judged_at
    err = row.get("error")
    ok = err is not None and math.isfinite(err) and err <= tol.tolerance
    return {
        **row,
        "tolerance": tol.tolerance,
        "judged": judged,
        "passed": bool(ok) if judged else None,
        "tolerance_source": tol.source,
    }


def within(result, ref: Reference) -> bool:
    """Whether a Result's error is within its row's tolerance (at whatever level it ran)."""
    tol = ref.tolerance(result.name)
    return result.error is not None and math.isfinite(result.error) and result.error <= tol.tolerance
