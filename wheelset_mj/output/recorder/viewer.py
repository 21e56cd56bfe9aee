"""Serving a recording to the web viewer, bound to 127.0.0.1 only.

An in-process gRPC server (``rr.GrpcServerSink(bind_ip="127.0.0.1")``, added to the
recording's sinks by the recorder) and the viewer's HTTP server: the ``rerun`` binary shipped
with rerun-sdk, started with ``--serve-web --bind 127.0.0.1`` (the Python
``rr.serve_web_viewer`` binds 0.0.0.0 in 0.41 and is not used). The process is this module's
own: it is stopped by its handle (``stop_process``), never by name.
"""

from __future__ import annotations

import socket
import subprocess
import time
from collections.abc import Callable
from pathlib import Path
from urllib.parse import quote

LOCALHOST = "127.0.0.1"


def free_port() -> int:
    """A TCP port free on 127.0.0.1 now."""
    with socket.socket() as s:
        s.bind((LOCALHOST, 0))
        return int(s.getsockname()[1])


def stop_process(proc: subprocess.Popen[bytes]) -> None:
    """Terminate a process this module started (by its own handle), kill it if it lingers."""
    if proc.poll() is not None:
        return
    proc.terminate()
    try:
        proc.wait(timeout=5.0)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait(timeout=5.0)


def rerun_binary() -> Path:
    """The viewer binary shipped with rerun-sdk (package ``rerun_cli``)."""
    import rerun_cli  # the package that ships the viewer binary with rerun-sdk

    return Path(rerun_cli.__file__).parent / "rerun"


def grpc_url(port: int) -> str:
    """The address of the in-process gRPC server on ``port``, as the viewer opens it."""
    return f"rerun+http://{LOCALHOST}:{port}/proxy"


def start_web_viewer(grpc: str, web_port: int = 0) -> tuple[subprocess.Popen[bytes], str]:
    """Start the web viewer's HTTP server on 127.0.0.1:``web_port`` (0: a free port) showing
    the gRPC stream ``grpc``; returns the process and the URL to open in a browser."""
    web = web_port or free_port()
    proc = subprocess.Popen(
        [
            str(rerun_binary()),
            "--serve-web",
            "--bind",
            LOCALHOST,
            "--web-viewer-port",
            str(web),
            grpc,
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    return proc, f"http://{LOCALHOST}:{web}/?url={quote(grpc, safe='')}"


def serve_until_stopped(
    process: subprocess.Popen[bytes] | None, close: Callable[[], None], poll: float = 0.5
) -> None:
    """Keep serving while the viewer ``process`` runs, until Ctrl-C (a stop signal ends the
    serving, as documented, and is consumed), then ``close()``."""
    from wheelset_mj.sim import signals

    try:
        while process is not None and process.poll() is None:
            time.sleep(poll)
    except KeyboardInterrupt:
        signals.consume()
    finally:
        close()
