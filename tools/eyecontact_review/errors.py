"""The one error the tool reports to its user rather than raising."""


class InputError(Exception):
    """Bad command line or bad input: the message is printed and the exit code is 2."""
