"""Nothing listens by default: the process pool opens no port; --dask local binds loopback
only, serves no HTTP (no dashboard, no health or metrics routes) and talks TLS with temporary
credentials, so a client without them is refused."""

from __future__ import annotations

import os
import socket
import ssl
from pathlib import Path

import pytest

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


def _descendants(pid: int) -> list[int]:
    out, todo = [], [pid]
    while todo:
        kids = _children(todo.pop())
        out += kids
        todo += kids
    return out


def _port(address: str) -> int:
    return int(address.split(":")[1], 16)


def _answers_http(port: int) -> bool:
    """Whether 127.0.0.1:port answers a plain HTTP request with an HTTP response."""
    try:
        with socket.create_connection(("127.0.0.1", port), timeout=3) as s:
            s.sendall(b"GET /health HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n")
            s.settimeout(3)
            return s.recv(16).startswith(b"HTTP/")
    except OSError:
        return False


def test_dask_local_binds_loopback_only_and_serves_no_http() -> None:
    with DaskBackend("local", 1) as backend:
        cluster = backend._cluster
        assert cluster.scheduler_address.startswith("tls://127.0.0.1:")
        assert all(w.startswith("tls://127.0.0.1:") for w in cluster.scheduler_info["workers"])
        pids = [os.getpid(), *_descendants(os.getpid())]
        assert len(pids) >= 3  # the nanny and its worker are up
        listening = _listening_inodes()
        ours = [listening[i] for i in _socket_inodes(pids) & set(listening)]
        assert ours, "the scheduler listens somewhere"
        for address in ours:
            host = address.split(":")[0]
            # 0100007F is 127.0.0.1 (little-endian hex); IPv6 loopback ends in 01000000
            assert host in ("0100007F", "00000000000000000000000001000000"), address
            assert not _answers_http(_port(address)), f"HTTP on port {_port(address)}"
        assert backend._client.submit(sum, [1, 2]).result() == 3  # it still works


def test_dask_local_refuses_a_client_without_its_credentials() -> None:
    distributed = pytest.importorskip("distributed")
    with DaskBackend("local", 1) as backend:
        address = backend._cluster.scheduler_address
        host, port = address.removeprefix("tls://").rsplit(":", 1)
        for attempt in (
            lambda: distributed.Client(address.replace("tls://", "tcp://"), timeout=3),
            lambda: distributed.Client(
                address, timeout=3, security=distributed.security.Security.temporary()
            ),
        ):
            with pytest.raises((OSError, TimeoutError, ValueError, TypeError)):
                client = attempt()
                client.close()
        # a TLS handshake without a client certificate is dropped
        ctx = ssl.create_default_context()
        ctx.check_hostname = False
        ctx.verify_mode = ssl.CERT_NONE
        with (
            pytest.raises((ssl.SSLError, OSError)),
            socket.create_connection((host, int(port)), timeout=3) as raw,
            ctx.wrap_socket(raw) as tls,
        ):
            tls.sendall(b"x" * 8)
            if not tls.recv(8):
                raise OSError("closed")
