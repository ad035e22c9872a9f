"""The one error type that the command line turns into a one-line message and a non-zero exit."""


class UsageError(ValueError):
    """Bad input from the user: an unknown name, a value out of range, an unreadable file."""


def check_all(checks) -> None:
    """Raise the first failed check's message: `checks` are (condition, message) pairs, the
    settings dataclasses' list of what a valid value is."""
    for ok, message in checks:
        if not ok:
            raise UsageError(message)
