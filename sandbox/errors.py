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
