"""Opening Zenoh sessions as a launched run needs them (issue 28's pitfalls).

Peer mode on loopback, multicast scouting off, one explicit ``tcp/127.0.0.1:PORT``
endpoint to listen on and the world's to connect to (gossip then links the peers to
each other). Open no session before `fork()`; undeclare everything, then close.
"""

from __future__ import annotations

import contextlib
import json
import socket
from typing import Any

import zenoh


class SessionError(RuntimeError):
    """A session that cannot be opened (a port in use, a bad endpoint)."""


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


def port_in_use(port: int) -> bool:
    """Whether something listens on 127.0.0.1:`port` already."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        try:
            probe.bind(("127.0.0.1", port))
        except OSError:
            return True
    return False


def peer_config(listen: int | None, connect: list[int]) -> zenoh.Config:
    """A peer's configuration: loopback endpoints only, no multicast scouting."""
    config = zenoh.Config()
    config.insert_json5("mode", '"peer"')
    config.insert_json5("scouting/multicast/enabled", "false")
    listen_on = [] if listen is None else [f"tcp/127.0.0.1:{listen}"]
    config.insert_json5("listen/endpoints", json.dumps(listen_on))
    config.insert_json5("connect/endpoints", json.dumps([f"tcp/127.0.0.1:{p}" for p in connect]))
    return config


def open_peer(listen: int | None, connect: list[int]) -> zenoh.Session:
    """Open a peer session; SessionError naming the port when it cannot."""
    if listen is not None and port_in_use(listen):
        raise SessionError(f"port {listen} on 127.0.0.1 is in use")
    try:
        return zenoh.open(peer_config(listen, connect))
    except zenoh.ZError as error:
        raise SessionError(f"cannot open a Zenoh session: {error}") from None


def close_all(session: zenoh.Session | None, declared: list[Any]) -> None:
    """Undeclare `declared` (newest first), then close `session`; errors are ignored,
    since this runs on the way out."""
    for entity in reversed(declared):
        with contextlib.suppress(zenoh.ZError):
            entity.undeclare()
    declared.clear()
    if session is not None:
        with contextlib.suppress(zenoh.ZError):
            session.close()
