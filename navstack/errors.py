"""Exceptions that reach the user as one-line messages.

Every error meant for a user derives from :class:`NavstackError`; the CLI prints ``str(err)``
on one line and exits non-zero, never a traceback.
"""

from __future__ import annotations


class NavstackError(Exception):
    """Base class of every error whose message is meant for the user."""


class MapError(NavstackError):
    """A map file is missing, malformed or describes an impossible problem.

    Parameters
    ----------
    source : str
        The map file (or ``"<string>"`` for maps built in memory).
    field : str
        Dotted path of the offending field, e.g. ``"obstacles[2].radius"``; empty for the file.
    message : str
        What was expected and what was found.
    """

    def __init__(self, source: str, field: str, message: str) -> None:
        self.source = source
        self.field = field
        self.message = message
        where = f"{source}: {field}" if field else source
        super().__init__(f"{where}: {message}")


class ConfigError(NavstackError):
    """A configuration value is out of range or of the wrong kind."""


class UnknownNameError(NavstackError):
    """A name that is not in a registry; the message lists close matches and all known names."""
