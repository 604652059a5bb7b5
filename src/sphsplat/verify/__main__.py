"""``python -m sphsplat.verify [--quick] [--only NAME ...] [--runs-dir runs]``

Runs the verification problems at their resolution levels and writes
``runs/verify/<timestamp>/`` (and ``latest``) with ``verify.json`` (every result, and the
observed convergence order of each problem) and ``report.md`` with a log-log plot.
Exit code 0 only if every result is within its tolerance.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from ..studies.common import markdown_table, study_dir
from .capillary import PROBLEMS as CAPILLARY_PROBLEMS
from .problems import PROBLEMS

PROBLEMS = {**PROBLEMS, **CAPILLARY_PROBLEMS}


def observed_orders(results: list[dict]) -> dict[str, dict]:
    """Least-squares slope of log(error) against log(resolution), per problem name."""
    by_name: dict[str, list[tuple[float, float]]] = {}
    for r in results:
        if r["error"] is not None and r["error"] > 0:
            by_name.setdefault(r["name"], []).append((r["resolution"], r["error"]))
    out = {}
    for name, pts in by_name.items():
        if len({p[0] for p in pts}) < 2:
            continue
        xs = [math.log(p[0]) for p in pts]
        ys = [math.log(p[1]) for p in pts]
        mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
        slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
        out[name] = {"order": -slope, "levels": [p[0] for p in pts], "errors": [p[1] for p in pts]}
    return out


def plot(results: list[dict], path: Path) -> None:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6, 4.2), dpi=150)
    ax = fig.add_subplot(111)
    names = sorted({r["name"] for r in results if not r["name"].startswith("kernel")})
    for name in names:
        pts = sorted((r["resolution"], r["error"]) for r in results if r["name"] == name and r["error"])
        if pts:
            ax.loglog(*zip(*pts), "o-", label=name)
            ax.axhline(next(r["tolerance"] for r in results if r["name"] == name), ls=":", lw=0.8)
    ax.set_xlabel("particles across (Poiseuille: channel; drop: radius)")
    ax.set_ylabel("relative error")
    ax.grid(True, which="both", alpha=0.3)
    if names:
        ax.legend()
    fig.tight_layout()
    fig.savefig(path)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="one coarse level per problem (for make test)")
    ap.add_argument("--only", nargs="*", choices=sorted(PROBLEMS), help="run only these problems")
    ap.add_argument("--runs-dir", default="runs")
    args = ap.parse_args(argv)
    root = Path(args.runs_dir)
    out = study_dir(root, "verify")
    scratch = out / "runs"
    results = []
    for name, (fn, levels, quick_levels, judged_at) in PROBLEMS.items():
        if args.only and name not in args.only:
            continue
        for level in (quick_levels if args.quick else levels):
            for r in fn(level, scratch):
                d = r.as_dict()
                # a bound stated at one resolution judges that level; the others only feed the order
                d["judged"] = judged_at is None or level == judged_at
                if not d["judged"]:
                    d["passed"] = None
                results.append(d)
                verdict = "pass" if d["passed"] else ("FAIL" if d["judged"] else "(order only)")
                print(f"{r.name:34s} level {r.resolution:<6g} error {r.error if r.error is None else f'{r.error:.3e}'}"
                      f"  tol {r.tolerance:g}  {verdict}", flush=True)
    orders = observed_orders(results)
    (out / "verify.json").write_text(json.dumps({"results": results, "orders": orders}, indent=2))
    plot(results, out / "convergence.png")
    rows = [[r["name"], r["resolution"], r["error"], r["tolerance"],
             "pass" if r["passed"] else ("FAIL" if r["judged"] else "order only"),
             r["wall_time_s"], r["detail"]] for r in results]
    report = ["# Verification", "", markdown_table(["problem", "level", "error", "tolerance", "result",
                                                    "wall time (s)", "what"], rows), "",
              "## Observed orders", "",
              markdown_table(["problem", "order", "levels", "errors"],
                             [[k, v["order"], v["levels"], [f"{e:.3g}" for e in v["errors"]]]
                              for k, v in orders.items()]),
              "", "![convergence](convergence.png)", ""]
    (out / "report.md").write_text("\n".join(report))
    judged = [r for r in results if r["judged"]]
    failed = [r["name"] for r in judged if not r["passed"]]
    print(f"verification folder: {out}")
    print(f"within tolerance: {len(judged) - len(failed)} of {len(judged)} judged results"
          + (f" (outside: {', '.join(failed)})" if failed else ""))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
