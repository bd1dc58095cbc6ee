"""
The one error of home files, and the helper that says where in the file it lies.

One error type for every format means callers catch one thing (a ``ValueError``), and every
message has the same shape: the file, the place (key and file line, list item, layout line
and column, or pixel), the bad value and what is accepted.
"""

from typing import Optional


class HomeFormatError(ValueError):
    """A home file that cannot be loaded: the message names file, place, value and fix."""

    def __init__(self, source: str, message: str):
        super().__init__(f'{source}: {message}')
        self.source = source
        self.detail = message


class Errors:
    """Raise HomeFormatError with the file line of a key when it is known."""

    def __init__(self, source: str, lines: dict):
        self.source = source
        self.lines = lines

    def fail(self, key: Optional[str], message: str, index: Optional[int] = None):
        """Raise ``message`` after ``key[index] (line N): `` (only the parts known)."""
        where = ''
        if key is not None:
            line = self.lines.get((key, index) if index is not None else key)
            item = f'[{index}]' if index is not None else ''
            where = f'{key}{item}' + (f' (line {line})' if line else '') + ': '
        raise HomeFormatError(self.source, where + message)


def short(value) -> str:
    """Return ``repr(value)``, cut to 40 characters for a message."""
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + '...'
