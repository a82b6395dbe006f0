"""Text from input files made safe to print.

Names and ids come from map and spec files; printed raw, a control character or an ANSI
escape sequence in one would act on the terminal (terminal injection), and a 10 MB name would
be echoed in full. :func:`printable` escapes every control character (``\\x1b`` for ESC,
``\\n`` for a newline, so a message stays on one line) and cuts the text to a length.
"""

from __future__ import annotations

import unicodedata

__all__ = ["MAX_ERROR_LENGTH", "MAX_PRINTED", "printable"]

MAX_PRINTED = 80
"""Default longest printed name, characters (longer ones end in ``...``)."""

MAX_ERROR_LENGTH = 1000
"""Longest one-line error message printed by the CLI, characters."""

_ESCAPES = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}


def _escape(ch: str) -> str:
    if ch in _ESCAPES:
        return _ESCAPES[ch]
    if unicodedata.category(ch) in ("Cc", "Cf", "Cs", "Co", "Cn", "Zl", "Zp"):
        code = ord(ch)
        return (
            f"\\x{code:02x}"
            if code < 0x100
            else f"\\u{code:04x}"
            if code < 0x10000
            else (f"\\U{code:08x}")
        )
    return ch


def printable(text: object, limit: int = MAX_PRINTED) -> str:
    """``text`` with control and format characters escaped, cut to ``limit`` characters.

    Parameters
    ----------
    text : object
        The text (anything else is converted with ``str``).
    limit : int
        Longest result, characters (>= 4); longer text keeps its start and ends in ``...``.

    Returns
    -------
    str
        A single line safe to print on a terminal.

    Examples
    --------
    >>> printable("a\\x1b[31mb")
    'a\\\\x1b[31mb'
    >>> printable("x" * 100, 10)
    'xxxxxxx...'
    """
    s = text if isinstance(text, str) else str(text)
    head = s[: limit * 4]  # enough to fill ``limit`` after escaping, without scanning 10 MB
    out = "".join(_escape(ch) for ch in head) if not head.isprintable() else head
    if len(out) > limit or len(s) > len(head):
        return out[: max(limit - 3, 1)] + "..."
    return out
