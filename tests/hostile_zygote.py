"""A warm ``navstack`` process that forks one child per command line (the hostile corpus).

Started once as ``python tests/hostile_zygote.py``; it imports :mod:`navstack.cli` (about
1.5 CPU-s, most of a case's cost as a fresh ``python -m navstack``) and then reads one JSON
request per line on stdin: ``{"cwd", "args", "stdout", "stderr", "timeout"}``. For each it
forks a child that changes to ``cwd``, sends file descriptors 1 and 2 to the two files, runs
``navstack.cli.main(args)`` as ``python -m navstack`` would (``SystemExit`` and an uncaught
exception's traceback included) and exits with its code. The reply, one JSON line on stdout,
is ``{"code": c}``: the exit code, ``-signal`` for a child killed by a signal (a crash), or
``null`` when it ran past ``timeout`` seconds (then it is killed). Requests are served one at
a time; run several of these processes for concurrency.
"""

from __future__ import annotations

import json
import os
import signal
import sys
import time
import traceback

import navstack.cli


def _child(req: dict[str, object]) -> None:
    """In the forked child: run the command line and exit with its code (never returns)."""
    code = 1
    try:
        os.chdir(str(req["cwd"]))
        for fd, name in ((1, "stdout"), (2, "stderr")):
            f = os.open(str(req[name]), os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
            os.dup2(f, fd)
            os.close(f)
        args = [str(a) for a in req["args"]]  # type: ignore[attr-defined]
        sys.argv = ["navstack", *args]
        try:
            code = navstack.cli.main(args)
        except SystemExit as exit_:
            if exit_.code is None or isinstance(exit_.code, int):
                code = exit_.code or 0
            else:
                print(exit_.code, file=sys.stderr)
                code = 1
        except BaseException:  # as the interpreter would: traceback, exit code 1
            traceback.print_exc()
            code = 1
    finally:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        finally:
            os._exit(int(code) % 256)


def _wait(pid: int, timeout: float) -> int | None:
    """The child's exit code (``-signal`` if killed by one), or None past ``timeout``."""
    end = time.monotonic() + timeout
    while True:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            return -os.WTERMSIG(status) if os.WIFSIGNALED(status) else os.WEXITSTATUS(status)
        if time.monotonic() > end:
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
            return None
        time.sleep(0.005)


def main() -> None:
    """Serve requests from stdin until it closes."""
    out = sys.stdout
    for line in sys.stdin:
        req = json.loads(line)
        out.flush()
        sys.stderr.flush()
        pid = os.fork()
        if pid == 0:
            _child(req)
        code = _wait(pid, float(req["timeout"]))
        out.write(json.dumps({"code": code}) + "\n")
        out.flush()


if __name__ == "__main__":
    main()
