"""The one error type that the command line turns into a one-line message and a non-zero exit."""

import errno

# the errors of a disk that cannot take a write, whatever is written: one line, not a traceback
NO_ROOM = frozenset({errno.ENOSPC, errno.EDQUOT, errno.EFBIG, errno.EROFS, errno.EIO})


class UsageError(ValueError):
    """Bad input from the user: an unknown name, a value out of range, an unreadable file."""


def check_all(checks) -> None:
    """Raise the first failed check's message: `checks` are (condition, message) pairs, the
    settings dataclasses' list of what a valid value is."""
    for ok, message in checks:
        if not ok:
            raise UsageError(message)


def check_positive_int(name: str, value) -> int:
    """`value` as an int if it is a whole number >= 1 (not a bool, not 2.0), else a UsageError
    naming the argument: the Python API's counts (world_count, steps, threads) are checked as the
    command line checks its options."""
    import numbers

    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < 1:
        raise UsageError(f"{name} must be a positive integer, got {value!r}")
    return int(value)
