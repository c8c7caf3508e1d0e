"""Same-run A/B of a benchmark script against another checkout (a helper of the bench scripts).

A script that supports ``--ab PYTHON`` runs itself with ``--json`` (plus its own arguments) as a
fresh process under this checkout's Python and under ``PYTHON`` (the venv of the other checkout,
e.g. today's main), in alternating rounds, the order swapped every round so that neither side
always runs first. Each child prints one JSON object of timings on its last line. The shared
machine's speed changes from process to process (seen here: the same step at 42 or 72 µs in two
runs a minute apart), so the table gives, per case, both sides' median over the rounds and their
best (the least disturbed run), and the ratio this / other of each.
"""

from __future__ import annotations

import json
import statistics
import subprocess
from pathlib import Path

SIDES = ("this", "other")


def alternate(
    script: Path, pythons: dict[str, str], child_args: list[str], rounds: int
) -> dict[str, list[dict[str, float]]]:
    """Run ``script --json child_args`` under each side's Python, ``rounds`` times each.

    Parameters
    ----------
    script
        The benchmark script (run by both sides: its child mode must use only the API both
        checkouts have).
    pythons
        ``{"this": ..., "other": ...}``, the two interpreters.
    child_args
        The arguments of the child runs, after ``--json``.
    rounds
        Rounds; each runs both sides once.

    Returns
    -------
    dict
        Per side, one ``{case: value}`` per round.
    """
    found: dict[str, list[dict[str, float]]] = {name: [] for name in SIDES}
    for k in range(rounds):
        for name in SIDES if k % 2 == 0 else SIDES[::-1]:
            command = [pythons[name], str(script), "--json", *child_args]
            done = subprocess.run(command, capture_output=True, text=True)
            if done.returncode != 0:
                raise SystemExit(f"the {name} side failed ({' '.join(command)}):\n{done.stderr}")
            found[name].append(json.loads(done.stdout.strip().splitlines()[-1]))
            print(f"round {k + 1}: {name} done", flush=True)
    return found


def report(found: dict[str, list[dict[str, float]]], unit: str) -> None:
    """Print per case both sides' median and best over the rounds and this / other of each
    (below 1: this checkout takes less)."""
    cases = list(found["this"][0])
    rounds = len(found["this"])
    print(f"\n{rounds} rounds per side, alternating; times in {unit}, lower is faster")
    print("| case | this median | other median | ratio | this best | other best | ratio |")
    print("|---|---|---|---|---|---|---|")
    for case in cases:
        this = [r[case] for r in found["this"]]
        other = [r[case] for r in found["other"]]
        med_t, med_o = statistics.median(this), statistics.median(other)
        best_t, best_o = min(this), min(other)
        print(f"| {case} | {med_t:.1f} | {med_o:.1f} | {med_t / med_o:.3f} "
              f"| {best_t:.1f} | {best_o:.1f} | {best_t / best_o:.3f} |")  # fmt: skip
