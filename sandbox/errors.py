"""The one error type that the command line turns into a one-line message and a non-zero exit."""


class UsageError(ValueError):
    """Bad input from the user: an unknown name, a value out of range, an unreadable file."""
