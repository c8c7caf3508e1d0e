"""Option values of any length and content: exit 0 or a one-line exit 2, never a traceback, never
partial output (a hypothesis fuzz through the real entry point), and the cases a user hits."""

from __future__ import annotations

import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from synergy_kin.cli import main

LIST_OPTIONS = ("--human-q0", "--robot-q0", "--zdot", "--human-points", "--robot-points")
NUMBER_OPTIONS = ("--k-sc", "--dt", "--duration")
NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(min_value=-3.0, max_value=3.0),
    st.integers(min_value=-10, max_value=10),
)
WORDS = st.text(alphabet=st.characters(blacklist_categories=["Cs"], blacklist_characters="\0"))


def _number_text(x: float) -> str:
    return repr(float(x)) if isinstance(x, float) else str(x)


LIST_VALUES = st.one_of(
    st.lists(NUMBERS, max_size=40).map(lambda xs: ",".join(_number_text(x) for x in xs)),
    st.lists(st.sampled_from(["", " ", ",", "nan", "inf", "1e400", "x", "tip"]), max_size=8).map(
        ",".join
    ),
    WORDS,
    st.integers(min_value=200, max_value=5000).map(lambda n: "0.1," * n),  # long lists
    st.sampled_from(["thumb_tip,index_tip", "f1_tip,f2_tip,f3_tip", "f1_tip,nope"]),
)
NUMBER_VALUES = st.one_of(NUMBERS.map(_number_text), WORDS, st.sampled_from(["", "1e-9", "-0"]))


def _run(capsys, tmp_path, option: str, value: str) -> tuple[int, str, str]:
    out = tmp_path / "out"
    argv = ["map", "--robot", "modular", "--out", str(out), "--quiet", f"{option}={value}"]
    if option != "--duration":
        argv += ["--duration", "0.02"]
    code = main(argv)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def _check(code: int, err: str, tmp_path) -> None:
    out = tmp_path / "out"
    assert code in (0, 2), err
    assert "Traceback" not in err
    if code == 2:
        lines = [ln for ln in err.splitlines() if "error" in ln]
        assert len(lines) == 1, err
        assert not out.exists()  # nothing half-written
    else:
        assert {p.name for p in out.iterdir()} >= {"mapping.json", "trajectory.npz"}
    # no temporary sibling left behind either way
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".out.")]


@settings(
    max_examples=120,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(
    case=st.one_of(
        st.tuples(st.sampled_from(LIST_OPTIONS), LIST_VALUES),
        st.tuples(st.sampled_from(NUMBER_OPTIONS), NUMBER_VALUES),
    )
)
def test_fuzzed_option_values_exit_0_or_2_in_one_line(capsys, tmp_path, case):
    option, value = case
    code, _, err = _run(capsys, tmp_path, option, value)
    _check(code, err, tmp_path)
    if code == 0:  # leave the next example a clean directory
        import shutil

        shutil.rmtree(tmp_path / "out")


@pytest.mark.parametrize(
    ("option", "value", "says"),
    [
        ("--zdot", "", "holds no numbers"),
        ("--zdot", ",,", "holds no numbers"),
        ("--zdot", "1,two", "'two' is not a number"),
        ("--zdot", "1,nan", "NaN or inf"),
        ("--human-q0", "0.1," * 3000, "human start"),  # > 255 chars: not a file name, a list
        ("--robot-q0", "inf,0,0,0,0,0,0,0,0", "NaN or inf"),
        ("--human-points", ",", "names nothing"),
        ("--robot-points", "f1_tip,nope", "no frame 'nope'"),
        ("--dt", "nan", "--dt"),
        ("--duration", "-1", "--duration"),
        ("--k-sc", "inf", "--k-sc"),
    ],
)
def test_bad_values_name_the_option_and_the_fix(capsys, tmp_path, option, value, says):
    code, _, err = _run(capsys, tmp_path, option, value)
    _check(code, err, tmp_path)
    assert code == 2 and says in err


def test_a_full_precision_posture_is_read_as_a_list(capsys, tmp_path):
    """20 joints at repr() precision (> 255 characters) is a list, not a file name."""
    import synergy_kin as sk

    human = sk.load_hand("paradigmatic")
    q = 0.5 * (human.lower + human.upper) + 1e-3 * math.pi
    value = ",".join(repr(float(v)) for v in q)
    assert len(value) > 255
    code, _, err = _run(capsys, tmp_path, "--human-q0", value)
    assert code == 0, err
    import json

    got = json.loads((tmp_path / "out" / "mapping.json").read_text())["human"]["q0"]
    assert got == [float(v) for v in q]
