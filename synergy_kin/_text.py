"""Wording shared by the messages of every stage (one definition each)."""

from __future__ import annotations

__all__ = ["counted"]


def counted(n: int, noun: str, plural: str | None = None) -> str:
    """``n`` and ``noun``, in the plural unless ``n`` is 1: ``"1 finger"``, ``"2 fingers"``,
    ``"0 fingers"``.

    Parameters
    ----------
    n
        The count.
    noun
        The noun in the singular.
    plural
        Its plural, where it is not ``noun + "s"`` (``"entries"``).

    Returns
    -------
    str
    """
    return f"{n} {noun if n == 1 else (plural or noun + 's')}"
