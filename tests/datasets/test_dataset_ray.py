"""The Ray backend against a local Ray instance started here (2 CPUs): the same pairs, outputs
and summary as the local pool, bit for bit; skipped where Ray is not installed (the test extra
installs it)."""

from __future__ import annotations

import numpy as np
import pytest

import synergy_kin as sk
from synergy_kin.datasets.summary import read_summary
from synergy_kin.human import synthetic_recording

ray = pytest.importorskip("ray")

ROBOTS = ["modular", "allegro_right"]
#: The columns that say where and how fast a pair ran, not what it gave.
RUN_COLUMNS = {"seconds", "solve_seconds", "worker", "worker_peak_mb", "us_per_frame"}


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    d = tmp_path_factory.mktemp("dataset")
    for i, motion in enumerate(("synergies", "pinch", "power")):
        kp, ang = synthetic_recording(motion, seconds=1.5, fps=30, seed=i)
        np.save(d / f"kp_{motion}.npy", kp.frames)
        if i == 0:
            np.save(d / f"ang_{motion}.npy", ang.frames)
    np.save(d / "mm.npy", 1000 * kp.frames)  # a bad recording: fails alone
    return d


@pytest.fixture(scope="module")
def local_ray():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()


def _q(out, rows):
    found = {}
    for row in rows:
        if row["status"] != "failed":
            with np.load(out / row["output"] / "trajectory.npz") as npz:
                found[row["output"]] = npz["q_r"]
    return found


def _what(rows):
    return [{k: v for k, v in r.items() if k not in RUN_COLUMNS} for r in rows]


def test_ray_gives_the_pool_s_outputs_and_summary(data, local_ray, tmp_path):
    pool = sk.retarget_many(data, ROBOTS, tmp_path / "pool", fps=30, workers=2)
    on_ray = sk.retarget_many(data, ROBOTS, tmp_path / "ray", fps=30, ray=True)
    assert on_ray.pairs == pool.pairs == 10
    assert on_ray.count("ok") == pool.count("ok") == 8 and on_ray.count("failed") == 2
    pool_rows = read_summary(tmp_path / "pool" / "summary.csv")
    ray_rows = read_summary(tmp_path / "ray" / "summary.csv")
    assert _what(ray_rows) == _what(pool_rows)
    q_pool, q_ray = _q(tmp_path / "pool", pool_rows), _q(tmp_path / "ray", ray_rows)
    assert sorted(q_pool) == sorted(q_ray) and len(q_pool) == 8
    for name in q_pool:
        np.testing.assert_array_equal(q_ray[name], q_pool[name], err_msg=name)
    assert len({r["worker"] for r in ray_rows if r["status"] == "ok"}) == 2  # two actors
    # the Ray instance was this test's: left running; a rerun on it skips every finished pair
    again = sk.retarget_many(data, ROBOTS, tmp_path / "ray", fps=30, ray=True)
    assert again.count("skipped") == 8 and again.count("failed") == 2
    assert ray.is_initialized()
