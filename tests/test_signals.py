"""An interruption swallowed on its way (inside a C callback, which ctypes drops; by an import
guarded with ``except BaseException``, as trimesh's are) arrives again, without a traceback:
the race that let a Ctrl-C or a SIGTERM during numba's cache loading go unheard."""

from __future__ import annotations

import signal
import subprocess
import sys
import textwrap

import pytest

from synergy_kin.cli import signals as cli_signals

# A child process each: signal handlers and the unraisable hook are the process's own.
_CHILD = textwrap.dedent(
    """
    import ctypes, signal, sys, time
    from synergy_kin.cli import signals as cli_signals

    cli_signals.quiet_swallowed()
    how, where = sys.argv[1], sys.argv[2]
    if how == "term":
        signal.signal(signal.SIGTERM, cli_signals.raising(cli_signals.SignalExit))
        signum = signal.SIGTERM
    else:
        signal.signal(signal.SIGINT, cli_signals.raising(lambda signum: KeyboardInterrupt()))
        signum = signal.SIGINT

    def interrupted_here():
        signal.raise_signal(signum)  # its handler raises here
        print("not interrupted", flush=True)

    def guarded():
        try:
            interrupted_here()
        except BaseException:  # as trimesh guards its optional imports
            pass

    try:
        if where == "callback":
            ctypes.CFUNCTYPE(None)(interrupted_here)()
        elif where == "guarded":
            guarded()
        else:  # caught by the code that stops
            try:
                interrupted_here()
            except (KeyboardInterrupt, SystemExit):
                cli_signals.acknowledge()
                print("stopped", flush=True)
        print("after it", flush=True)
        if where != "stopped" and sys.argv[3:4] == ["commit"]:
            # the command line's check before each commit (synergy_kin.cli.main)
            from synergy_kin.io.atomic import FileKind, checked_commits, write_atomic

            kind = FileKind("test file", "any", lambda path: True)
            with checked_commits(cli_signals.raise_pending):
                write_atomic(sys.argv[4], "written", kind)
            print("committed", flush=True)
        time.sleep(3)
        print("never interrupted again", flush=True)
    except KeyboardInterrupt:
        print("KeyboardInterrupt", flush=True)
    except SystemExit as exc:
        print("SystemExit", exc.code, flush=True)
    """
)

_HOW = [("int", "KeyboardInterrupt"), ("term", "SystemExit 143")]


def _child(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", _CHILD, *args], capture_output=True, text=True, timeout=60
    )


@pytest.mark.parametrize("where", ["callback", "guarded"])
@pytest.mark.parametrize(("how", "last"), _HOW)
def test_a_swallowed_interruption_arrives_again(how: str, last: str, where: str) -> None:
    run = _child(how, where)
    # the code after the swallowing place runs, and is interrupted in its sleep
    assert run.stdout.splitlines() == ["after it", last], run.stdout + run.stderr
    assert "Traceback" not in run.stderr and "ignored" not in run.stderr, run.stderr


@pytest.mark.parametrize(("how", "last"), _HOW)
def test_raise_pending_stops_a_commit_before_it_arrives_again(how, last, tmp_path) -> None:
    run = _child(how, "callback", "commit", str(tmp_path / "out.txt"))
    assert run.stdout.splitlines() == ["after it", last], run.stdout + run.stderr
    assert list(tmp_path.iterdir()) == []  # nothing written, no temporary left


@pytest.mark.parametrize(("how", "last"), _HOW)
def test_an_acknowledged_interruption_is_not_sent_again(how: str, last: str) -> None:
    run = _child(how, "stopped")
    assert run.stdout.splitlines() == ["stopped", "after it", "never interrupted again"], (
        run.stdout + run.stderr
    )


def test_other_unraisable_exceptions_still_reach_the_previous_hook() -> None:
    seen: list[BaseException | None] = []
    hook = cli_signals._hook(lambda unraisable: seen.append(unraisable.exc_value))

    class Unraisable:
        exc_value: BaseException = ValueError("not a signal")

    hook(Unraisable())
    Unraisable.exc_value = KeyboardInterrupt()
    hook(Unraisable())  # said nothing of: it is sent again
    assert len(seen) == 1 and isinstance(seen[0], ValueError)


def test_the_signal_of_an_exception() -> None:
    assert cli_signals.signal_of(KeyboardInterrupt()) == signal.SIGINT
    term = cli_signals.SignalExit(signal.SIGTERM)
    assert cli_signals.signal_of(term) == signal.SIGTERM and term.code == 143
    assert cli_signals.signal_of(SystemExit(0)) is None
    assert cli_signals.signal_of(ValueError()) is None
