"""An ``argparse.ArgumentParser`` that suggests the option meant when one is mistyped."""

from __future__ import annotations

import argparse
import difflib
from collections.abc import Sequence
from typing import Any


class SuggestingParser(argparse.ArgumentParser):
    """Like ``ArgumentParser``, but an unknown ``--option`` gets a "did you mean" from the
    options of the verb it was given to (``navstack run MAP --planer rrt`` suggests
    ``--planner``). Sub-parsers made with ``add_subparsers().add_parser`` are of this class too.
    """

    def parse_args(  # type: ignore[override]
        self, args: Sequence[str] | None = None, namespace: argparse.Namespace | None = None
    ) -> argparse.Namespace:
        """Parse ``args``; unknown arguments end the program with a usage error (exit 2)
        that names the closest known option of the chosen verb."""
        ns, extras = self.parse_known_args(args, namespace)
        if extras:
            parser = self._verb_parser(ns)
            hints = []
            for token in extras:
                if token.startswith("--"):
                    name = token.split("=", 1)[0]
                    close = difflib.get_close_matches(name, parser._option_string_actions, n=1)
                    if close:
                        hints.append(f"{name}: did you mean {close[0]}?")
            message = f"unrecognized arguments: {' '.join(extras)}"
            if hints:
                message += " (" + "; ".join(hints) + ")"
            parser.error(message)
        return ns

    def _verb_parser(self, ns: argparse.Namespace) -> argparse.ArgumentParser:
        """The sub-parser of the verb in ``ns`` (this parser if there is none)."""
        for action in self._actions:
            if isinstance(action, argparse._SubParsersAction):
                verb: Any = getattr(ns, action.dest, None)
                chosen = action.choices.get(verb) if verb is not None else None
                if isinstance(chosen, argparse.ArgumentParser):
                    return chosen
        return self
