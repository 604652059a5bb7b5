"""Property-based fuzzing of the driver's input handling (Hypothesis): hundreds of generated hostile
values thrown at every field of a case (through ``--set``), generated hostile case files at
``render`` and generated hostile case.json files at ``analyze``.  Each must end with exit 2 (3 for
a run folder whose contents cannot be analysed), one line on stderr, nothing on stdout, no
traceback (an exception escaping cli.main fails the test) and nothing created."""

import io
import json
import math
import tempfile
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sphsplat import cli, config
from sphsplat.resources import inputs_dir
from test_postproc_analyze import make_run

CASE1 = str(inputs_dir() / "case1.yaml")
CASE3 = str(inputs_dir() / "case3.yaml")  # has a thermal section
#: the generated cases, at least this many in all (the test says how many ran)
MIN_CASES = 500

ENUMS = {
    "sph.style": config.STYLES,
    "sph.kernel": config.KERNELS,
    "sph.eos": config.EOS,
    "sph.viscosity": config.VISCOSITIES,
    "sph.density": config.DENSITIES,
    "substrate.kind": ("smooth", "rough"),
    "wall.slip": ("free", "no-slip"),
    "numbers.reference_length": config.REFERENCE_LENGTHS,
    "thermal.mode": ("front", "enthalpy"),
    "thermal.substrate": ("fixed", "conducting"),
    "substrate.profile": config.PROFILES,
}
BOOLS = ["droplet.oxide_layer", "droplet.collision", "time.adapt_dt", "time.force_dt", "thermal.stop_when_solid"]
NUMERIC = [
    f for f in config.PLAUSIBLE if not f.startswith(("more_droplets.", "substrate.")) and f != "time.snapshot_ms"
]
#: fields that also take null or 'auto' (never generated here)
SPECIAL = {"sph.sound_speed_m_s": "auto", "time.dt_s": "auto", "wall.D_m2_s2": "auto"}

hostile_text = st.one_of(
    st.text(max_size=40),
    st.sampled_from(
        [
            "\nshell touch X",
            "cubic\nshell touch X",
            "${x}",
            "$(v_a)",
            "a & b &",
            '"q" # c',
            "x" * 1000,
            "\x00",
            "../../x",
            "/etc/passwd",
            "\u2028include x",
            "1:30",
            "1_000",
        ]
    ),
)
junk = st.one_of(
    hostile_text,
    st.lists(st.integers(), max_size=5),
    st.dictionaries(st.text(max_size=5), st.integers(), max_size=3),
    st.booleans(),
)


def numeric_bad(field):
    lo, hi, _ = config.PLAUSIBLE[field]
    above = st.floats(min_value=math.nextafter(hi, math.inf), max_value=1e308)
    below = st.floats(min_value=-1e308, max_value=math.nextafter(lo, -math.inf))
    return st.one_of(
        above,
        below,
        st.sampled_from([math.nan, math.inf, -math.inf]),
        st.integers(min_value=int(hi) + 1, max_value=10**30),
        st.integers(min_value=10**40, max_value=10**400),
        junk.filter(lambda v: v != SPECIAL.get(field) and not isinstance(v, (int, float)) or isinstance(v, bool)),
    )


def yaml_value(v) -> str:
    if isinstance(v, float):
        return ".nan" if math.isnan(v) else (".inf" if v > 0 else "-.inf") if math.isinf(v) else repr(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    return json.dumps(v)


def field_case():
    """(case file, field, value text): a value the field cannot take."""
    num = st.sampled_from(NUMERIC).flatmap(lambda f: numeric_bad(f).map(lambda v: (f, yaml_value(v))))
    enum = st.sampled_from(sorted(ENUMS)).flatmap(
        lambda f: junk.filter(lambda v, f=f: v not in ENUMS[f]).map(lambda v, f=f: (f, yaml_value(v)))
    )
    flag = st.sampled_from(BOOLS).flatmap(
        lambda f: st.one_of(junk.filter(lambda v: not isinstance(v, bool)), st.integers(), st.floats()).map(
            lambda v, f=f: (f, yaml_value(v))
        )
    )
    text = st.sampled_from(["description", "thermal.material"]).flatmap(
        lambda f: st.one_of(
            st.integers(),
            st.lists(st.text(max_size=3), max_size=3),
            st.text(min_size=config.TEXT_MAX + 1, max_size=config.TEXT_MAX + 50),
        ).map(lambda v, f=f: (f, yaml_value(v)))
    )
    name = st.one_of(
        hostile_text.filter(lambda s: not config.NAME_RE.match(s) or len(s) > config.NAME_MAX),
        st.text(alphabet="abc", min_size=config.NAME_MAX + 1, max_size=200),
        st.integers(),
        st.sampled_from(["..", ".", "-x", "a/b", "a b"]),
    ).map(lambda v: ("name", yaml_value(v)))
    dim = st.one_of(st.integers().filter(lambda v: v not in (2, 3)), st.floats(), junk, st.just(2.0)).map(
        lambda v: ("dimension", yaml_value(v))
    )
    unknown = (
        st.from_regex(r"\A[a-z_]{1,10}(\.[a-z_]{1,10}){0,2}\Z")
        .filter(lambda k: k.split(".")[0] not in config.DEFAULTS and k.split(".")[0] != "name")
        .map(lambda k: (k, "1"))
    )
    return st.one_of(num, num, num, enum, flag, text, name, dim, unknown).map(
        lambda fv: (CASE3 if fv[0].startswith("thermal.") else CASE1, *fv)
    )


def run_cli(argv):
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        try:
            rc = cli.main(argv)
        except SystemExit as exc:  # argparse refusing an argument (exit 2, one line)
            rc = exc.code
    return rc, out.getvalue(), err.getvalue()


def assert_one_line_refusal(rc, out, err, codes=(cli.EXIT_INPUT,)):
    lines = err.strip().splitlines()
    assert rc in codes, (rc, err)
    assert len(lines) == 1 and "Traceback" not in err, err
    assert len(lines[0]) < 600 and out == ""


def tree(path: Path) -> list:
    return sorted(str(p) for p in path.rglob("*"))


FUZZ = settings(
    max_examples=600, deadline=None, database=None, derandomize=True, suppress_health_check=list(HealthCheck)
)


def test_fuzz_fields_files_and_run_folders():
    count = {"fields": 0, "files": 0, "folders": 0}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        runs = tmp / "runs"

        @FUZZ
        @given(field_case())
        def fields(fv):
            case_file, field, value = fv
            rc, out, err = run_cli(["render", case_file, "--runs-dir", str(runs), "--set", f"{field}={value}"])
            assert_one_line_refusal(rc, out, err)
            assert not runs.exists()
            assert not (tmp / "X").exists() and not Path("X").exists()
            count["fields"] += 1

        @settings(FUZZ, max_examples=150)
        @given(
            st.one_of(
                st.binary(max_size=2000),
                st.text(max_size=2000).map(lambda t: t.encode("utf-8")),
                st.recursive(
                    st.one_of(st.none(), st.booleans(), st.integers(), st.text(max_size=8)),
                    lambda kids: st.one_of(
                        st.lists(kids, max_size=4), st.dictionaries(st.text(max_size=8), kids, max_size=4)
                    ),
                    max_leaves=30,
                ).map(lambda v: json.dumps(v).encode()),
            )
        )
        def files(data):
            f = tmp / "in.yaml"
            f.write_bytes(data)
            rc, out, err = run_cli(["render", str(f), "--runs-dir", str(runs)])
            assert_one_line_refusal(rc, out, err)
            assert not runs.exists()
            count["files"] += 1

        run = make_run(tmp)
        (run / "status").write_text("ok\n")

        @settings(FUZZ, max_examples=100)
        @given(
            st.one_of(
                st.binary(max_size=500),
                st.dictionaries(
                    st.sampled_from(
                        ["name", "dimension", "spacing_m", "types", "dt_s", "rho0_kg_m3", "masses_kg", "droplet"]
                    ),
                    junk,
                    max_size=6,
                ).map(lambda v: json.dumps(v).encode()),
            )
        )
        def folders(data):
            (run / "case.json").write_bytes(data)
            before = tree(tmp)
            rc, out, err = run_cli(["analyze", str(run), "--runs-dir", str(runs)])
            assert_one_line_refusal(rc, out, err, codes=(cli.EXIT_INPUT, cli.EXIT_RUN))
            assert tree(tmp) == before
            count["folders"] += 1

        fields()
        files()
        folders()
    assert sum(count.values()) >= MIN_CASES, count
    print(f"fuzz cases: {count}")
