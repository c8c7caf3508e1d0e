"""Every error and warning type is public; the command line's usage errors have their own."""

from __future__ import annotations

import synergy_kin as sk
from synergy_kin import errors


def test_every_error_and_warning_type_is_re_exported():
    for name in errors.__all__:
        assert getattr(sk, name) is getattr(errors, name), name
        assert name in sk.__all__


def test_usage_errors_are_their_own_type():
    from synergy_kin.cli.values import floats, xacro_args

    for call in (lambda: floats("1,x", "--zdot"), lambda: xacro_args(["no-equals"])):
        try:
            call()
        except errors.UsageError as exc:
            assert not isinstance(exc, errors.MappingError)
        else:  # pragma: no cover
            raise AssertionError("no UsageError")
