"""Nothing listens by default: the process pool opens no port; --dask local binds loopback only."""

from __future__ import annotations

import os
from pathlib import Path

from navstack.experiments.backends import DaskBackend, ProcessPoolBackend
from navstack.experiments.runner import worker_ready


def _listening_inodes() -> dict[str, str]:
    """Inode -> local address of every listening TCP socket on this machine (IPv4 and IPv6)."""
    out: dict[str, str] = {}
    for name in ("/proc/net/tcp", "/proc/net/tcp6"):
        path = Path(name)
        if not path.exists():
            continue
        for line in path.read_text().splitlines()[1:]:
            fields = line.split()
            if fields[3] == "0A":  # LISTEN
                out[fields[9]] = fields[1]
    return out


def _socket_inodes(pids: list[int]) -> set[str]:
    found: set[str] = set()
    for pid in pids:
        fd_dir = Path(f"/proc/{pid}/fd")
        try:
            links = [os.readlink(fd_dir / fd) for fd in os.listdir(fd_dir)]
        except OSError:
            continue
        found |= {link[8:-1] for link in links if link.startswith("socket:[")}
    return found


def _children(pid: int) -> list[int]:
    out = []
    for task in Path(f"/proc/{pid}/task").iterdir():
        children = task / "children"
        if children.exists():
            out += [int(c) for c in children.read_text().split()]
    return out


def test_the_process_pool_opens_no_listening_socket() -> None:
    with ProcessPoolBackend(2, worker_ready):
        pids = [os.getpid(), *_children(os.getpid())]
        assert len(pids) >= 3  # the two workers are up
        listening = _listening_inodes()
        ours = _socket_inodes(pids) & set(listening)
        assert ours == set(), {i: listening[i] for i in ours}


def test_dask_local_binds_loopback_only_and_has_no_dashboard() -> None:
    with DaskBackend("local", 1) as backend:
        cluster = backend._cluster
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        assert all(w.startswith("tcp://127.0.0.1:") for w in cluster.scheduler_info["workers"])
        assert cluster.dashboard_link in (None, "") or "127.0.0.1" in str(cluster.dashboard_link)
        pids = [os.getpid(), *_children(os.getpid())]
        listening = _listening_inodes()
        for inode in _socket_inodes(pids) & set(listening):
            host = listening[inode].split(":")[0]
            # 0100007F is 127.0.0.1 (little-endian hex); IPv6 loopback ends in 01000000
            assert host in ("0100007F", "00000000000000000000000001000000"), listening[inode]
