"""The viewer's server and JSON API (spec/CONVENTIONS.md §13), over HTTP on 127.0.0.1, and
``diffkin view``. The page itself is tested in a browser by python/browser_tests."""

from __future__ import annotations

import http.client
import json
import os
import signal
import socket
import subprocess
import sys
import time
import urllib.parse

import diffkin as dk
import numpy as np
import pytest
from diffkin import viewer
from diffkin.viewer import api

L1, L2 = 1.0, 0.8
"""The planar 2R's link lengths (models/planar2r.json)."""


def strict_json(text: str) -> object:
    """JSON that a browser's JSON.parse accepts: no NaN or Infinity tokens."""

    def reject(token: str) -> None:
        raise AssertionError(f"{token} is not JSON")

    return json.loads(text, parse_constant=reject)


class Client:
    """GET requests to a viewer on one kept-alive connection."""

    def __init__(self, port: int) -> None:
        self.port = port
        self.connection = http.client.HTTPConnection("127.0.0.1", port, timeout=10)

    def request(
        self, method: str, path: str, params: dict[str, str] | None = None, headers: dict[str, str] | None = None
    ) -> tuple[int, dict[str, str], object]:
        url = path + ("?" + urllib.parse.urlencode(params) if params else "")
        self.connection.request(method, url, headers=headers or {})
        response = self.connection.getresponse()
        body = response.read().decode()
        kind = response.getheader("Content-Type", "")
        return response.status, dict(response.getheaders()), strict_json(body) if "json" in kind else body

    def get(self, path: str, **params: str) -> tuple[int, object]:
        status, _, body = self.request("GET", path, params)
        return status, body

    def state(self, **params: str) -> dict:
        status, body = self.get("/api/state", **params)
        assert status == 200, body
        return body


def q_text(q) -> str:
    return ",".join(repr(float(x)) for x in q)


@pytest.fixture(scope="module")
def served():
    """A viewer of the PUMA 560 (and the built-in models) on a free port."""
    with viewer.Viewer(dk.load("puma560"), key="puma560") as running:
        yield running


@pytest.fixture()
def client(served):
    client = Client(served.port)
    yield client
    client.connection.close()


# ----------------------------------------------------------------------------------------
# The numbers are diffkin's


@pytest.mark.parametrize("name", ["puma560", "panda", "ur5", "stanford", "planar3r"])
@pytest.mark.parametrize("order", ["wv", "vw"])
def test_state_carries_diffkins_numbers(client, name, order):
    robot = dk.load(name)
    q = np.random.default_rng(len(name)).uniform(-2, 2, robot.dof)
    state = client.state(robot=name, q=q_text(q), order=order)
    np.testing.assert_array_equal(state["q"], q)
    np.testing.assert_allclose(state["T"], robot.fk(q), rtol=0, atol=1e-12)
    np.testing.assert_allclose(state["frames"], robot.frames(q), rtol=0, atol=1e-12)
    for frame in ("space", "body", "hybrid"):
        np.testing.assert_allclose(state[f"J_{frame}"], robot.jacobian(q, frame, order), rtol=0, atol=1e-9)
    assert state["rows"] == list(api.TWIST_ROWS[order])
    assert state["order"] == order and state["robot"] == name


def test_row_order_swaps_the_halves(client):
    q = "0.1,-0.4,0.9,0.3,-0.7,0.2"
    wv, vw = client.state(q=q, order="wv"), client.state(q=q, order="vw")
    for frame in ("J_space", "J_body", "J_hybrid"):
        np.testing.assert_array_equal(
            np.array(vw[frame]), np.vstack([np.array(wv[frame])[3:], np.array(wv[frame])[:3]])
        )


def planar2r_position_jacobian(q1: float, q2: float) -> np.ndarray:
    """d(x, y)/dq of the planar 2R in closed form."""
    s1, c1, s12, c12 = np.sin(q1), np.cos(q1), np.sin(q1 + q2), np.cos(q1 + q2)
    return np.array([[-L1 * s1 - L2 * s12, -L2 * s12], [L1 * c1 + L2 * c12, L2 * c12]])


def test_planar_arm_in_closed_form(client):
    q1, q2 = 0.5, -0.3
    state = client.state(robot="planar2r", q=f"{q1},{q2}")
    # Screw axes: world z through the base and through the elbow.
    points = np.array([screw["point"] for screw in state["screws"]])
    np.testing.assert_allclose(points, [[0, 0, 0], [L1 * np.cos(q1), L1 * np.sin(q1), 0]], atol=1e-12)
    np.testing.assert_allclose([screw["direction"] for screw in state["screws"]], [[0, 0, 1]] * 2, atol=1e-12)
    assert [screw["pitch"] for screw in state["screws"]] == [0.0, 0.0]
    # Ellipses: the singular values of the position Jacobian and their inverses, in the plane.
    J = planar2r_position_jacobian(q1, q2)
    s = np.linalg.svd(J, compute_uv=False)
    velocity, force = state["ellipsoids"]["velocity"], state["ellipsoids"]["force"]
    np.testing.assert_allclose(velocity["lengths"], [s[0], s[1], 0.0], atol=1e-12)
    np.testing.assert_allclose(force["lengths"], [1 / s[0], 1 / s[1], 0.0], atol=1e-12)
    axes = np.array(velocity["axes"])
    np.testing.assert_allclose(axes[:2, :2] @ np.diag(np.square(s)) @ axes[:2, :2].T, J @ J.T, atol=1e-12)
    np.testing.assert_allclose(axes[:, 2], [0, 0, 1])
    np.testing.assert_allclose(
        velocity["center"],
        [L1 * np.cos(q1) + L2 * np.cos(q1 + q2), L1 * np.sin(q1) + L2 * np.sin(q1 + q2), 0],
        atol=1e-12,
    )
    # Yoshikawa's measure of a 2R: |det J| = l1 l2 |sin q2|.
    assert state["manipulability"]["yoshikawa"] == pytest.approx(L1 * L2 * abs(np.sin(q2)), abs=1e-12)
    assert state["manipulability"]["condition"] == pytest.approx(s[0] / s[1], rel=1e-12)
    assert state["manipulability"]["rows"] == [dk.LINEAR, dk.LINEAR + 1]


def test_ellipsoid_is_the_translational_jacobians(client):
    """sum_i l_i^2 a_i a_i^T = J_v J_v^T for the velocity ellipsoid, (J_v J_v^T)^-1 for the force one."""
    robot, q = dk.load("puma560"), np.array([0.2, -0.6, 1.1, 0.4, 0.9, -0.3])
    state = client.state(q=q_text(q))
    J_v = robot.jacobian(q, "hybrid")[dk.LINEAR : dk.LINEAR + 3]
    for kind, expected in (("velocity", J_v @ J_v.T), ("force", np.linalg.inv(J_v @ J_v.T))):
        ellipsoid = state["ellipsoids"][kind]
        axes, lengths = np.array(ellipsoid["axes"]), np.array(ellipsoid["lengths"])
        np.testing.assert_allclose(axes @ np.diag(lengths**2) @ axes.T, expected, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(ellipsoid["center"], robot.fk(q)[:3, 3], atol=1e-12)


def test_screw_axes_are_the_space_jacobians_columns(client):
    """Each axis (point p, direction w, pitch h) gives back its column (w, p x w + h w)."""
    robot, q = dk.load("stanford"), np.array([0.3, -0.2, 0.25, 0.5, -0.4, 0.7])
    state = client.state(robot="stanford", q=q_text(q))
    J_space = robot.jacobian(q, "space")
    for i, screw in enumerate(state["screws"]):
        w, p = np.array(screw["direction"]), np.array(screw["point"])
        if screw["type"] == "prismatic":
            assert screw["pitch"] is None
            np.testing.assert_allclose(J_space[:, i], np.concatenate([np.zeros(3), w]), atol=1e-12)
        else:
            np.testing.assert_allclose(
                J_space[:, i], np.concatenate([w, np.cross(p, w) + screw["pitch"] * w]), atol=1e-12
            )


def test_singularity_warning_names_the_joints(client):
    # PUMA 560 wrist: joints 4 and 6 line up at q5 = 0 (one lost direction).
    wrist = client.state(q="0.3,-0.5,0.8,0.4,0.0,0.2")["singularity"]
    assert wrist["near"] and wrist["rank"] == 5 and wrist["full_rank"] == 6
    assert wrist["joints_involved"] == [3, 5] and wrist["joint_names_involved"] == ["joint4", "joint6"]
    np.testing.assert_allclose(np.abs(wrist["joint_motions"]), [[0, 0, 0, 2**-0.5, 0, 2**-0.5]], atol=1e-9)
    # 3 degrees away: still near, full rank.
    near = client.state(q=f"0.3,-0.5,0.8,0.4,{np.deg2rad(3)},0.2")["singularity"]
    assert near["near"] and near["rank"] == 6 and near["joints_involved"] == [3, 5]
    assert near["ratio"] < api.NEAR_SINGULAR
    # 30 degrees away: no warning.
    far = client.state(q=f"0.3,-0.5,0.8,0.4,{np.deg2rad(30)},0.2")["singularity"]
    assert not far["near"] and far["joints_involved"] == [] and far["ratio"] > api.NEAR_SINGULAR
    # The planar 2R stretched out: both joints, the radial direction lost.
    stretched = client.state(robot="planar2r", q="0.4,0")["singularity"]
    assert stretched["near"] and stretched["rank"] == 1 and stretched["joints_involved"] == [0, 1]
    lost = np.array(stretched["lost_directions"][0])
    np.testing.assert_allclose(np.abs(lost[dk.LINEAR : dk.LINEAR + 2]), np.abs([np.cos(0.4), np.sin(0.4)]), atol=1e-9)


def test_infinite_values_are_null(client):
    state = client.state(robot="planar2r", q="0,0")  # stretched along x: a singular value of exactly 0
    assert state["manipulability"]["condition"] is None
    assert state["ellipsoids"]["force"]["lengths"][1] is None
    assert state["manipulability"]["yoshikawa"] == pytest.approx(0.0, abs=1e-15)


def test_robot_and_listing(client):
    status, listing = client.get("/api/robots")
    assert status == 200 and listing["default"] == "puma560"
    assert [entry["robot"] for entry in listing["robots"]] == ["puma560"] + [m for m in dk.models() if m != "puma560"]
    status, info = client.get("/api/robot", robot="ur5")
    robot = dk.load("ur5")
    assert status == 200 and info["dof"] == 6 and info["name"] == robot.name
    assert [joint["name"] for joint in info["joints"]] == robot.joint_names
    np.testing.assert_array_equal([joint["limits"] for joint in info["joints"]], robot.limits)
    status, panda = client.get("/api/robot", robot="panda")
    assert panda["joints"][0]["limits"] == [None, None]  # the model gives no limits
    assert panda["joints"][0]["range"] == [-np.pi, np.pi]
    assert client.get("/api/state", robot="ur5")[1]["q"] == [0.0] * 6  # no q: the default


def test_page_and_bundle_are_served(client):
    status, headers, page = client.request("GET", "/")
    assert status == 200 and headers["Content-Type"].startswith("text/html") and "/static/viewer.js" in page
    status, headers, script = client.request("GET", "/static/viewer.js")
    assert status == 200 and headers["Content-Type"].startswith("text/javascript") and len(script) > 100_000
    status, _, licenses = client.request("GET", "/static/THIRD_PARTY_LICENSES.txt")
    assert status == 200 and "three" in licenses and "MIT" in licenses and "Permission is hereby granted" in licenses


# ----------------------------------------------------------------------------------------
# Bad input: a JSON error with a stable code


@pytest.mark.parametrize(
    "params, status, code, words",
    [
        ({"q": "1,2"}, 400, "q_shape", "6 joints, got 2"),
        ({"q": ""}, 400, "q_shape", "got 0"),
        ({"q": "0,0,0,nan,0,0"}, 400, "non_finite", "q[3]"),
        ({"q": "0,0,0,0,0,-Infinity"}, 400, "non_finite", "q[5]"),
        ({"q": "0,0,0,0,1e400,0"}, 400, "non_finite", "overflows"),
        ({"q": "0,0,0,0,0,abc"}, 400, "wrong_type", "'abc'"),
        ({"q": "0,0,0,0,0,1_0"}, 400, "wrong_type", "q[5]"),
        ({"robot": "nosuch"}, 404, "io_error", "puma560, "),
        ({"order": "xy"}, 400, "unknown_order", "'xy'"),
        ({"frame": "space"}, 400, "unknown_field", "'frame'"),
    ],
)
def test_bad_state_requests(client, params, status, code, words):
    got_status, body = client.get("/api/state", **params)
    assert got_status == status
    assert body["error"]["code"] == code and words in body["error"]["message"]


def test_repeated_parameter(client):
    status, _, body = client.request("GET", "/api/state?q=0,0,0,0,0,0&q=1,1,1,1,1,1")
    assert status == 400 and body["error"]["code"] == "wrong_type" and "one value" in body["error"]["message"]


def test_http_errors_are_json(client, served):
    status, headers, body = client.request("POST", "/api/state")
    assert status == 405 and body["error"]["code"] == "method_not_allowed" and headers["Allow"] == "GET"
    client = Client(served.port)
    status, _, body = client.request("GET", "/api/nothing")
    assert status == 404 and body["error"]["code"] == "not_found"
    status, _, body = client.request("GET", "/api/robots", headers={"Host": f"attacker.example:{served.port}"})
    assert status == 403 and body["error"]["code"] == "forbidden_host"
    status, _, body = client.request("GET", "/api/robots", headers={"Host": f"localhost:{served.port}"})
    assert status == 200
    status, _, body = client.request("GET", "/api/robots?x=1")
    assert status == 400 and body["error"]["code"] == "unknown_field"


def test_malformed_request_line_gets_json(served):
    with socket.create_connection(("127.0.0.1", served.port), timeout=10) as raw:
        raw.sendall(b"GARBAGE\r\n\r\n")
        answer = b""
        while chunk := raw.recv(4096):
            answer += chunk
    head, _, body = answer.partition(b"\r\n\r\n")
    assert head.startswith(b"HTTP/1.0 400") or head.startswith(b"HTTP/1.1 400")
    assert strict_json(body.decode())["error"]["code"] == "bad_request"


def test_keeps_serving_after_errors(client):
    for _ in range(3):
        assert client.get("/api/state", q="1")[0] == 400
    assert client.state(q="0,0,0,0,0,0")["q"] == [0.0] * 6


# ----------------------------------------------------------------------------------------
# The Python entry points


def test_viewer_arguments():
    robot = dk.load("planar2r")
    with pytest.raises(dk.DiffkinError) as error:
        viewer.Viewer("planar2r")
    assert error.value.code == "wrong_type"
    with pytest.raises(dk.DiffkinError) as error:
        viewer.Viewer(robot, [0.1, 0.2, 0.3])
    assert error.value.code == "q_shape"
    with pytest.raises(dk.DiffkinError) as error:
        viewer.Viewer(robot, [0.1, np.nan])
    assert error.value.code == "non_finite"


def test_busy_port_is_a_clear_error(served):
    with pytest.raises(dk.DiffkinError) as error:
        viewer.Viewer(dk.load("planar2r"), port=served.port)
    assert error.value.code == "io_error" and f"127.0.0.1:{served.port}" in str(error.value)


def test_view_in_the_background_and_inline():
    robot = dk.load("planar2r")
    shown = dk.view(robot, [0.5, -0.3], open_browser=False, block=False)
    try:
        assert shown.url == f"http://127.0.0.1:{shown.port}/?robot=planar-2r&q=0.5,-0.3"
        assert Client(shown.port).state(robot="planar-2r", q="0.5,-0.3")["name"] == "planar 2R"
        html = shown._repr_html_()
        assert (
            html.startswith("<iframe ")
            and f'src="http://127.0.0.1:{shown.port}/?robot=planar-2r&amp;q=0.5,-0.3"' in html
        )
    finally:
        shown.stop()
    with pytest.raises(OSError):
        socket.create_connection(("127.0.0.1", shown.port), timeout=2)


# ----------------------------------------------------------------------------------------
# diffkin view


def start_view(*args: str, env: dict[str, str] | None = None) -> tuple[subprocess.Popen, str]:
    """Runs ``diffkin view ARGS`` and returns the process and the address it printed."""
    # Ctrl-C as a terminal sends it: a shell that starts a job in the background without job
    # control (CI's, nohup's) makes it ignore SIGINT, which its children would inherit.
    process = subprocess.Popen(
        [sys.executable, "-m", "diffkin", "view", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, **(env or {})},
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    line = process.stdout.readline()
    assert line.startswith("diffkin view: "), (line, process.stderr.read() if process.poll() is not None else "")
    return process, line.split(" at ")[1].split()[0]


def test_command_serves_until_ctrl_c():
    process, url = start_view("planar2r", "--q", "30,-20", "--deg", "--no-browser")
    try:
        address = urllib.parse.urlsplit(url)
        assert address.hostname == "127.0.0.1"
        assert urllib.parse.parse_qs(address.query)["robot"] == ["planar2r"]
        state = Client(address.port).state(q=urllib.parse.parse_qs(address.query)["q"][0])
        np.testing.assert_allclose(state["q"], np.deg2rad([30, -20]), atol=1e-15)
    finally:
        process.send_signal(signal.SIGINT)
        out, err = process.communicate(timeout=60)
    assert process.returncode == 0
    assert "Traceback" not in err and "stopped" in err


def test_command_opens_the_browser(tmp_path):
    opened = tmp_path / "opened.txt"
    browser = tmp_path / "browser"
    browser.write_text(f'#!/bin/sh\necho "$1" > {opened}\n')
    browser.chmod(0o755)
    process, url = start_view("ur5", "--port", "0", env={"BROWSER": str(browser)})
    try:
        for _ in range(100):
            if opened.exists() and opened.read_text().strip():
                break
            time.sleep(0.1)
        assert opened.read_text().strip() == url
    finally:
        process.send_signal(signal.SIGINT)
        process.communicate(timeout=60)
    assert process.returncode == 0


def test_command_urdf_between_links(tmp_path):
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(dk.to_urdf(dk.load("ur5")))
    process, url = start_view(str(urdf), "--base", "base_link", "--tip", "tool0", "--no-browser")
    try:
        port = urllib.parse.urlsplit(url).port
        listing = Client(port).get("/api/robots")[1]
        assert listing["default"] == "arm" and listing["robots"][0]["dof"] == 6
    finally:
        process.send_signal(signal.SIGINT)
        process.communicate(timeout=60)


@pytest.mark.parametrize(
    "args, code",
    [
        (["nosuch"], "io_error"),
        (["planar2r", "--q", "1,2,3"], "q_shape"),
    ],
)
def test_command_errors(args, code):
    result = subprocess.run(
        [sys.executable, "-m", "diffkin", "view", *args, "--no-browser"], capture_output=True, text=True, timeout=60
    )
    assert result.returncode == 1
    assert result.stderr.startswith(f"diffkin: error [{code}]: ") and "Traceback" not in result.stderr


def test_command_busy_port(served):
    result = subprocess.run(
        [sys.executable, "-m", "diffkin", "view", "planar2r", "--port", str(served.port), "--no-browser"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert result.returncode == 1
    assert f"diffkin: error [io_error]: 127.0.0.1:{served.port}: cannot serve there" in result.stderr


def test_import_diffkin_leaves_the_viewer_out():
    """dk.view is imported on first use: import diffkin stays without http.server and matplotlib."""
    code = (
        "import sys, diffkin as dk; assert 'diffkin.viewer' not in sys.modules, 'imported'; "
        "assert 'matplotlib' not in sys.modules; from diffkin.viewer import view; assert dk.view is view"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)


def test_missing_page_is_a_clear_error(monkeypatch, tmp_path):
    from diffkin.viewer import server

    monkeypatch.setitem(server.FILES, "/static/viewer.js", (tmp_path / "viewer.js", "text/javascript"))
    with pytest.raises(dk.DiffkinError) as error:
        viewer.Viewer(dk.load("planar2r"))
    assert error.value.code == "io_error" and "scripts/setup python" in str(error.value)
    assert str(tmp_path / "viewer.js") in str(error.value)


def test_stop_ends_kept_alive_connections():
    running = viewer.Viewer(dk.load("planar2r")).start()
    client = Client(running.port)
    assert client.get("/api/robots")[0] == 200
    running.stop()
    with pytest.raises((http.client.HTTPException, OSError)):
        client.get("/api/robots")
