"""The viewer's web server: the page, its bundle and the JSON API on 127.0.0.1.

The standard library's threading HTTP server, with HTTP/1.1 keep-alive so that a slider
move costs one request on an open connection. It serves a fixed set of files (no path
from a request ever reaches the file system) and :mod:`diffkin.viewer.api`. Only requests
whose Host is this machine's loopback name are answered, which keeps web pages elsewhere
from reading the API through DNS rebinding. Errors are JSON,
``{"error": {"code": ..., "message": ...}}`` (spec/CONVENTIONS.md §9 and §13).
"""

from __future__ import annotations

import http.server
import json
import pathlib
import socket
import sys
import threading
import time
import urllib.parse
from collections.abc import Callable
from typing import Any

import diffkin as dk

from . import api

PAGE = pathlib.Path(__file__).resolve().parent / "page"
"""The page's own files (index.html, viewer.css) and its bundle (bundle/, made by scripts/setup)."""
BUNDLE = PAGE / "bundle"
FILES = {
    "/": (PAGE / "index.html", "text/html; charset=utf-8"),
    "/static/viewer.css": (PAGE / "viewer.css", "text/css; charset=utf-8"),
    "/static/viewer.js": (BUNDLE / "viewer.js", "text/javascript; charset=utf-8"),
    "/static/THIRD_PARTY_LICENSES.txt": (BUNDLE / "THIRD_PARTY_LICENSES.txt", "text/plain; charset=utf-8"),
}
"""Every file served, by URL path."""
LOOPBACK_NAMES = ("127.0.0.1", "localhost", "[::1]")
HTTP_CODES = {
    400: "bad_request",
    403: "forbidden_host",
    404: "not_found",
    405: "method_not_allowed",
    414: "bad_request",
    431: "bad_request",
    500: "internal_error",
    501: "method_not_allowed",
    505: "bad_request",
}
"""The error code of each HTTP error that is not about diffkin's input (spec/CONVENTIONS.md §13)."""
STATUS_OF_CODE = {"io_error": 404}
"""HTTP status of a diffkin error code; 400 for the others."""


def page_missing() -> str | None:
    """Why the page cannot be served (a bundle file is missing), or None."""
    missing = [str(path) for path, _ in FILES.values() if not path.exists()]
    if not missing:
        return None
    return (
        f"the viewer's page is not built ({', '.join(missing)} missing): run scripts/setup python in a "
        "clone of diffkin, which bundles it with Node.js and npm (docs/viewer.md)"
    )


class ViewerServer(http.server.ThreadingHTTPServer):
    """An HTTP server on 127.0.0.1 answering for ``robots`` (an :class:`api.Robots`)."""

    daemon_threads = True

    def __init__(self, robots: api.Robots, port: int = 0, log: Callable[[str], None] | None = None) -> None:
        self.robots = robots
        self.log = log
        self._connections: set[socket.socket] = set()
        self._lock = threading.Lock()
        super().__init__(("127.0.0.1", port), Handler)

    @property
    def port(self) -> int:
        return int(self.server_address[1])

    def process_request(self, request: Any, client_address: Any) -> None:
        with self._lock:
            self._connections.add(request)
        super().process_request(request, client_address)

    def shutdown_request(self, request: Any) -> None:
        with self._lock:
            self._connections.discard(request)
        super().shutdown_request(request)

    def handle_error(self, request: Any, client_address: Any) -> None:
        """A connection that failed: quiet when the client went away (a closed tab, stop()),
        one line on standard error otherwise, never a traceback."""
        error = sys.exc_info()[1]
        if not isinstance(error, (ConnectionError, TimeoutError)):
            print(f"diffkin view: {client_address[0]}: {type(error).__name__}: {error}", file=sys.stderr)

    def server_close(self) -> None:
        """Closes the port and every kept-alive connection, so that nothing is served after."""
        super().server_close()
        with self._lock:
            connections, self._connections = list(self._connections), set()
        for connection in connections:
            try:
                connection.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass  # the client has closed it already


class Handler(http.server.BaseHTTPRequestHandler):
    """Routes GET requests to the files and the API; every error is a JSON body."""

    server: ViewerServer
    protocol_version = "HTTP/1.1"
    disable_nagle_algorithm = True  # headers and body leave at once, without waiting for the client's ACK
    server_version = f"diffkin-viewer/{dk.__version__}"
    error_content_type = "application/json"

    def do_GET(self) -> None:  # noqa: N802 (the name http.server calls)
        url = urllib.parse.urlsplit(self.path)
        if not self._host_allowed():
            self.send_error(
                403,
                f"Host {self.headers.get('Host')!r}: this server answers only requests "
                f"for 127.0.0.1:{self.server.port} or localhost:{self.server.port}",
            )
            return
        routes = {"/api/robots": self._robots, "/api/robot": self._robot, "/api/state": self._state}
        if url.path in routes:
            self._answer_api(url.path, routes[url.path], urllib.parse.parse_qs(url.query, keep_blank_values=True))
        elif url.path in FILES:
            self._send_file(*FILES[url.path])
        else:
            self.send_error(
                404,
                f"{url.path}: no such page or API call; the API is GET /api/robots, "
                "/api/robot and /api/state (docs/viewer.md)",
            )

    def _refuse(self) -> None:
        self.close_connection = self.command == "HEAD"  # a HEAD answer has no body to keep the connection in step
        self.send_error(405, f"{self.command} {urllib.parse.urlsplit(self.path).path}: only GET is served")

    do_POST = do_PUT = do_DELETE = do_PATCH = do_HEAD = do_OPTIONS = _refuse  # noqa: N815

    def _host_allowed(self) -> bool:
        host = self.headers.get("Host", "")
        return host in {f"{name}:{self.server.port}" for name in LOOPBACK_NAMES}

    # API ------------------------------------------------------------------------------

    def _robots(self, query: dict[str, list[str]]) -> dict[str, Any]:
        api.check_parameters("api/robots", query, ())
        return self.server.robots.listing()

    def _robot(self, query: dict[str, list[str]]) -> dict[str, Any]:
        values = api.check_parameters("api/robot", query, ("robot",))
        return api.robot_info(*self.server.robots.get(values.get("robot")))

    def _state(self, query: dict[str, list[str]]) -> dict[str, Any]:
        values = api.check_parameters("api/state", query, ("robot", "q", "order"))
        key, robot = self.server.robots.get(values.get("robot"))
        q = api.parse_q(values["q"], robot) if "q" in values else api.default_q(robot)
        return api.state(key, robot, q, api.parse_order(values.get("order", "wv")))

    def _answer_api(
        self, path: str, answer: Callable[[dict[str, list[str]]], dict[str, Any]], query: dict[str, list[str]]
    ) -> None:
        start = time.perf_counter()
        try:
            record = answer(query)
        except dk.DiffkinError as error:
            self._send_json(STATUS_OF_CODE.get(error.code, 400), {"error": {"code": error.code, "message": str(error)}})
            return
        except Exception as error:  # a defect of diffkin, not of the request: say so, keep serving
            self._report(f"internal error answering GET {self.path}: {type(error).__name__}: {error}")
            self.send_error(500, f"{path}: {type(error).__name__}: {error}")
            return
        elapsed_ms = 1e3 * (time.perf_counter() - start)
        self._send_json(200, record, {"Server-Timing": f"diffkin;dur={elapsed_ms:.3f}"})

    # Responses ------------------------------------------------------------------------

    def _send_json(self, status: int, record: dict[str, Any], headers: dict[str, str] | None = None) -> None:
        body = json.dumps(record, allow_nan=False, separators=(",", ":")).encode()
        self._send(status, body, "application/json", {"Cache-Control": "no-store", **(headers or {})})

    def _send_file(self, path: pathlib.Path, content_type: str) -> None:
        try:
            body = path.read_bytes()
        except OSError:
            self.send_error(404, page_missing() or f"{path.name}: cannot be read")
            return
        self._send(200, body, content_type, {"Cache-Control": "no-cache"})

    def _send(self, status: int, body: bytes, content_type: str, headers: dict[str, str]) -> None:
        self.send_response(status)
        self.send_header("Content-Type", content_type)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("X-Content-Type-Options", "nosniff")
        for name, value in headers.items():
            self.send_header(name, value)
        self.end_headers()
        self.wfile.write(body)

    def send_error(self, code: int, message: str | None = None, explain: str | None = None) -> None:
        """Every HTTP error (also those of http.server: a malformed request, a method it
        does not know) as a JSON error with a code of spec/CONVENTIONS.md §13."""
        self.close_connection = self.close_connection or code >= 500 or code in (400, 414, 431, 505)
        text = message or self.responses.get(code, ("error",))[0]
        record = {"error": {"code": HTTP_CODES.get(code, "bad_request"), "message": text}}
        headers = {"Allow": "GET"} if code in (405, 501) else {}
        if self.request_version == "HTTP/0.9":
            self.request_version = "HTTP/1.0"  # a request too malformed to have a version still gets headers
        self._send_json(code, record, headers)

    def log_message(self, format: str, *args: Any) -> None:  # noqa: A002 (the signature of http.server)
        if self.server.log is not None:
            self.server.log(f"{self.address_string()} {format % args}")

    def _report(self, line: str) -> None:
        print(f"diffkin view: {line}", file=sys.stderr)
