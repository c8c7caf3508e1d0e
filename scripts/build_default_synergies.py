"""Regenerate synergy_kin/data/default_synergies.npz: the PCA of the simulated grasp corpus.

Usage: python scripts/build_default_synergies.py [--check] [--out PATH]

The corpus (scripts/posture_corpus.py) is a deterministic simulation of the paradigmatic hand
grasping spheres, cubes, bars and cylinders; the basis is its PCA (SynergyBasis.from_postures).
The archive holds the basis (S, mean, joint_names, explained_variance, explained_variance_ratio)
and the corpus it was learnt from: the postures, the objects as placed and the fingers in contact.
Its bytes depend only on the arrays (fixed archive timestamps).

With --check nothing is written: the exit code is 1 when the committed file's arrays differ from
the regenerated ones (beyond floating-point noise).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from posture_corpus import FINGERS, CorpusObject, generate_corpus

from synergy_kin.hands import load_hand
from synergy_kin.synergies import DEFAULT_SYNERGIES_PATH, SynergyBasis, npz_bytes

#: Regenerated arrays may differ from the committed ones by this much (other BLAS, other CPU).
TOLERANCE = 1e-8


def build(objects: Sequence[CorpusObject] | None = None) -> dict[str, np.ndarray]:
    """Simulate the corpus (default objects unless given), learn the basis; return the arrays."""
    hand = load_hand("paradigmatic")
    corpus = generate_corpus(hand, objects)
    basis = SynergyBasis.from_postures(corpus.postures, hand.joint_names)
    grasps = corpus.grasps
    size = np.zeros((len(grasps), 3))
    for i, g in enumerate(grasps):
        size[i, : len(g.object.size)] = g.object.size
    return {
        "S": np.asarray(basis.S),
        "mean": np.asarray(basis.mean),
        "joint_names": np.array(basis.joint_names, dtype=str),
        "explained_variance": np.asarray(basis.explained_variance),
        "explained_variance_ratio": np.asarray(basis.explained_variance_ratio),
        "postures": corpus.postures,
        "object_label": np.array(corpus.labels, dtype=str),
        "object_kind": np.array([g.object.kind for g in grasps], dtype=str),
        "object_size": size,
        "object_center": np.array([g.object.center for g in grasps], dtype=float),
        "object_rpy": np.array([g.object.rpy for g in grasps], dtype=float),
        "contacts": np.array([[f in g.contacts for f in FINGERS] for g in grasps], dtype=bool),
        "fingers": np.array(FINGERS, dtype=str),
        "dropped": np.array([f"{label}: {why}" for label, why in corpus.dropped], dtype=str),
    }


def differences(new: dict[str, np.ndarray], path: Path) -> list[str]:
    """Names of the arrays of ``new`` that the archive at ``path`` lacks or holds otherwise."""
    with np.load(path, allow_pickle=False) as old:
        stored = {k: old[k] for k in old.files}
    diff = sorted(set(stored) ^ set(new))
    for key in sorted(set(stored) & set(new)):
        a, b = stored[key], new[key]
        if a.shape != b.shape or a.dtype.kind != b.dtype.kind:
            diff.append(key)
        elif a.dtype.kind == "f":
            if not np.allclose(a, b, rtol=0.0, atol=TOLERANCE):
                diff.append(key)
        elif not np.array_equal(a, b):
            diff.append(key)
    return diff


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare only, write nothing")
    parser.add_argument("--out", type=Path, default=DEFAULT_SYNERGIES_PATH, help="output file")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    arrays = build()
    elapsed = time.perf_counter() - start
    ratio = arrays["explained_variance_ratio"]
    print(
        f"{len(arrays['postures'])} grasps ({len(arrays['dropped'])} objects dropped) in "
        f"{elapsed:.1f} s; explained variance ratio of 1, 2, 3 synergies: "
        f"{ratio[0]:.3f}, {ratio[:2].sum():.3f}, {ratio[:3].sum():.3f}"
    )
    if args.check:
        if not args.out.is_file():
            print(f"{args.out} is missing", file=sys.stderr)
            return 1
        diff = differences(arrays, args.out)
        if diff:
            print(f"{args.out} is stale: {', '.join(diff)} differ", file=sys.stderr)
            return 1
        print(f"{args.out} is up to date")
        return 0
    args.out.parent.mkdir(parents=True, exist_ok=True)
    tmp = args.out.with_name(f".{args.out.name}.tmp")
    tmp.write_bytes(npz_bytes(arrays))
    tmp.replace(args.out)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
