"""Streaming a run's log to Foxglove over WebSocket while it goes on (`--live`)."""

from __future__ import annotations

from contextlib import contextmanager

from selfrep_cli.errors import UserError
from selfrep_cli.terminal import console


@contextmanager
def live_server(log, host: str, port: int, enabled: bool, name: str):
    """With `enabled`, stream the log's channels to Foxglove over WebSocket (foxglove-sdk's
    server on the log's own context) for as long as the block runs."""
    if not enabled:
        yield None
        return
    import foxglove

    try:
        server = foxglove.start_server(name=name, host=host, port=port, context=log.context)
    except Exception as exc:  # the port is taken, or the host is not this machine's
        raise UserError(f"--live could not serve on {host}:{port}: {exc}") from None
    console.print(f"live: in Foxglove, Open connection → ws://{host}:{server.port}")
    try:
        yield server
    finally:
        server.stop()
