"""SynGrasp's mapping example reproduced from the command line (raw base frames, full-precision
postures as comma lists)."""

from __future__ import annotations

import json

import numpy as np
from conftest import SYNGRASP, syngrasp_json

from synergy_kin.cli import main


def test_the_command_line_reproduces_syngrasps_mapping_example(tmp_path, capsys):
    case = syngrasp_json("mapping_example_modular.json")["case"]
    S = np.loadtxt(SYNGRASP / "santello_synergies.csv", delimiter=",", comments="#")
    argv = [
        "map", "--robot", "modular", "--method", "sphere", "--solver", "pinv",
        "--synergies", str(SYNGRASP / "santello_synergies.csv"),
        f"--human-q0={','.join(repr(float(v)) for v in case['q_human'])}",
        f"--robot-q0={','.join(repr(float(v)) for v in case['q_robot'])}",
        "--zdot", ",".join(["0"] * S.shape[1]), "--duration", "0.01",
        "--no-align-frames", "--quiet", "--out", str(tmp_path / "run"),
    ]  # fmt: skip
    assert main(argv) == 0, capsys.readouterr().err
    record = json.loads((tmp_path / "run" / "mapping.json").read_text())
    S_r, expected = np.array(record["S_r"]), np.array(case["S_r"])
    assert S_r.shape == expected.shape
    assert np.linalg.norm(S_r - expected) <= 1e-8 * np.linalg.norm(expected)
    assert record["inputs"]["align_frames"] is False
    # with the hands' common frames (the default) the map is a different one
    argv.remove("--no-align-frames")
    assert main([*argv[:-1], str(tmp_path / "aligned")]) == 0
    aligned = np.array(json.loads((tmp_path / "aligned" / "mapping.json").read_text())["S_r"])
    assert np.linalg.norm(aligned - expected) > 1e-3 * np.linalg.norm(expected)
