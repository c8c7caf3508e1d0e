"""Benchmark one closure and its analysis (not a test: run it and read it).

Usage: python scripts/bench_grasp.py [--repeat R] [--hands NAME,...] [--objects SPEC,...]

For each hand (default paradigmatic with its default synergies, allegro_right with the
ellipsoid-mapped ones) and object (default ``sphere:0.03`` and ``box:0.04,0.04,0.04``) at the
default pose, closing along synergy 1: the median over R runs (after one warm-up) of
:func:`synergy_kin.close_hand`, of :func:`synergy_kin.ferrari_canny` and of
:func:`synergy_kin.analyse_closure`, the coal distance queries per closure and the time per
query (coal.distance on the hand's geometries against the object, at the closed posture).
The goal of issue 22: one closure and its analysis within 100 ms for a 16-joint hand.
"""

from __future__ import annotations

import argparse
import statistics
import time


def _median_ms(fn, repeat: int) -> tuple[float, object]:
    out = fn()  # warm-up
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return 1e3 * statistics.median(times), out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=10)
    parser.add_argument("--hands", default="paradigmatic,allegro_right")
    parser.add_argument("--objects", default="sphere:0.03,box:0.04;0.04;0.04")
    args = parser.parse_args()

    import synergy_kin as sk
    from synergy_kin.grasp import closing
    from synergy_kin.grasp.object_pose import default_object_pose
    from synergy_kin.grasp.objects import parse_object
    from synergy_kin.synergies import default_synergies

    human = sk.load_hand("paradigmatic")
    basis = default_synergies()
    for name in args.hands.split(","):
        hand = sk.load_hand(name)
        if name == "paradigmatic":
            S = basis.for_hand(hand).S[:, :1]
        else:
            S = sk.Mapper(human, hand, "ellipsoid", "pinv", basis, synergy_indices=[0])
            S = S.synergy_matrix()
        for spec in args.objects.split(","):
            obj, _ = default_object_pose(hand, parse_object(spec.replace(";", ",")), S, 1.0)

            def close(obj=obj, hand=hand, S=S):
                return sk.close_hand(hand, obj, S, 1.0)

            t_close, closure = _median_ms(close, args.repeat)
            c = closure.contacts
            t_eps, quality = _median_ms(
                lambda c=c, obj=obj: sk.ferrari_canny(c.points, c.normals, obj.center,
                                                      length=obj.radius), args.repeat,
            )  # fmt: skip
            try:
                t_an, _ = _median_ms(
                    lambda closure=closure, hand=hand, S=S: sk.analyse_closure(hand, closure, S),
                    args.repeat,
                )
                analysis = f"{t_an:6.2f} ms"
            except sk.GeometryError:
                analysis = "   n/a (fewer than 3 contacts)"
            scene = closing.ObjectScene(hand, obj)
            scene.place(closure.q)
            geometries = range(len(scene.objects))
            n, t = 0, time.perf_counter()
            while time.perf_counter() - t < 0.2:
                for g in geometries:
                    scene.distance(g)
                n += len(geometries)
            per_query = 1e6 * (time.perf_counter() - t) / n
            counter = _count_queries(hand, obj, S, closing)
            print(
                f"{name:14s} {spec:22s} close {t_close:6.2f} ms ({closure.steps} steps, "
                f"{counter} coal queries, {c.n} contacts) | epsilon {t_eps:5.2f} ms "
                f"(= {quality.epsilon:.4f}) | analysis {analysis} | "
                f"{per_query:.2f} us per coal query"
            )


def _count_queries(hand, obj, S, closing) -> int:
    """The coal distance queries of one closure (counted by the scene it builds)."""
    counts = []
    original = closing.ObjectScene

    class Counting(original):  # type: ignore[misc, valid-type]
        def __init__(self, *a, **k):
            super().__init__(*a, **k)
            counts.append(self)

    closing.ObjectScene = Counting
    try:
        closing.close_hand(hand, obj, S, 1.0)
    finally:
        closing.ObjectScene = original
    return sum(s.queries for s in counts)


if __name__ == "__main__":
    main()
