"""The one YAML loader every navstack file loader uses.

``load_yaml(text)`` is ``yaml.safe_load`` (no object construction, no executed tags) that also
refuses a mapping with the same key twice: PyYAML keeps the last value silently, so a stray
second ``robot_radius: 3.0`` would change a run without a word. LibYAML's parser is used when
PyYAML has it (about ten times faster on large maps); the key check runs in Python on the
parsed nodes either way.
"""

from __future__ import annotations

from typing import Any

import yaml
from yaml.nodes import MappingNode, Node

__all__ = ["DuplicateKeyError", "load_yaml"]

_MERGE_TAG = "tag:yaml.org,2002:merge"
_SHOWN = 60


class DuplicateKeyError(yaml.YAMLError):
    """A YAML mapping holds one key twice.

    Parameters
    ----------
    key : object
        The repeated key, as constructed.
    first_line, second_line : int
        1-based lines of its first and second occurrence.
    """

    def __init__(self, key: object, first_line: int, second_line: int) -> None:
        self.key = key
        self.first_line = first_line
        self.second_line = second_line
        shown = repr(key)
        if len(shown) > _SHOWN:
            shown = shown[: _SHOWN - 3] + "..."
        super().__init__(
            f"duplicate key {shown} on lines {first_line} and {second_line} "
            "(YAML would keep the second silently)"
        )


def _check_unique(constructor: Any, node: Node) -> None:
    """Raise :class:`DuplicateKeyError` if mapping ``node`` names one key twice."""
    if not isinstance(node, MappingNode):
        return
    seen: dict[object, int] = {}
    for key_node, _value in node.value:
        if key_node.tag == _MERGE_TAG:
            continue
        key = constructor.construct_object(key_node, deep=True)
        try:
            first = seen.get(key)
        except TypeError:  # an unhashable key: SafeConstructor reports it itself
            continue
        line = key_node.start_mark.line + 1
        if first is not None:
            raise DuplicateKeyError(key, first, line)
        seen[key] = line


class _SafeLoader(yaml.SafeLoader):
    """``yaml.SafeLoader`` refusing duplicate keys."""

    def construct_mapping(self, node: MappingNode, deep: bool = False) -> dict[Any, Any]:
        _check_unique(self, node)
        return super().construct_mapping(node, deep=deep)


_fast_base: Any = getattr(yaml, "CSafeLoader", None)
_FastLoader: Any = None
if _fast_base is not None:

    class _CSafeLoader(_fast_base):  # type: ignore[misc]
        """LibYAML's ``CSafeLoader`` refusing duplicate keys."""

        def construct_mapping(self, node: MappingNode, deep: bool = False) -> dict[Any, Any]:
            _check_unique(self, node)
            return super().construct_mapping(node, deep=deep)  # type: ignore[no-any-return]

    _FastLoader = _CSafeLoader


def load_yaml(text: str, *, fast: bool = True) -> object:
    """Parse one YAML document safely, refusing duplicate keys.

    Parameters
    ----------
    text : str
        The document.
    fast : bool, optional
        Use LibYAML's parser when available (default). Its error messages are terser; a
        caller that wants the pure-Python parser's message re-parses with ``fast=False``.

    Returns
    -------
    object
        What ``yaml.safe_load`` would return.

    Raises
    ------
    DuplicateKeyError
        A mapping names one key twice (the message gives the key and both lines).
    yaml.YAMLError, ValueError, RecursionError
        Whatever the parser raises on malformed input.
    """
    loader = _FastLoader if (fast and _FastLoader is not None) else _SafeLoader
    return yaml.load(text, Loader=loader)
