"""CPU-time helpers the benchmarks share: a method timer and a per-call median."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any


@contextmanager
def timed(
    owner: object,
    name: str,
    spent: dict[str, float],
    calls: dict[str, int] | None = None,
    each: Callable[[tuple[Any, ...], Any, float], None] | None = None,
) -> Iterator[None]:
    """Accumulate the CPU time (s) of every ``owner.name`` call into ``spent[name]`` (and the
    number of calls into ``calls[name]`` if given) while active (the attribute is wrapped on
    ``owner``, a class or a module, and restored on exit); ``each(args, result, seconds)`` is
    called after every call that returns."""
    inner: Callable[..., Any] = getattr(owner, name)

    def wrapper(*args: Any, **kwargs: Any) -> Any:
        t0 = time.process_time()
        try:
            result = inner(*args, **kwargs)
        finally:
            seconds = time.process_time() - t0
            spent[name] = spent.get(name, 0.0) + seconds
            if calls is not None:
                calls[name] = calls.get(name, 0) + 1
        if each is not None:
            each(args, result, seconds)
        return result

    setattr(owner, name, wrapper)
    try:
        yield
    finally:
        setattr(owner, name, inner)


def per_call(fn: Callable[[int], object], n: int, repeats: int) -> float:
    """Median over ``repeats`` rounds of the CPU time per call of ``fn(k)``, k in range(n), s."""
    out = []
    for _ in range(repeats):
        t0 = time.process_time()
        for k in range(n):
            fn(k)
        out.append((time.process_time() - t0) / n)
    return statistics.median(out)
