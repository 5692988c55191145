"""The shape of the Python API: inputs, batches, conversions, frames()."""

from __future__ import annotations

import json

import diffkin as dk
import numpy as np
import pytest
from conftest import MODELS


@pytest.fixture
def puma() -> dk.Robot:
    return dk.load(MODELS / "puma560.json")


def test_sequences_and_arrays_give_the_same_result(puma: dk.Robot) -> None:
    q = [0.1, -0.4, 0.3, 1.0, -0.2, 0.5]
    np.testing.assert_array_equal(puma.jacobian(q), puma.jacobian(np.array(q)))
    np.testing.assert_array_equal(puma.jacobian(tuple(q)), puma.jacobian(np.array(q)))
    np.testing.assert_array_equal(puma.jacobian([0, 1, 0, 0, 2, 0]), puma.jacobian(np.array([0.0, 1.0, 0, 0, 2.0, 0])))
    np.testing.assert_array_equal(puma.fk(np.array(q)[::1]), puma.fk(q))
    assert puma.jacobian(q).dtype == np.float64


@pytest.mark.usefixtures("each_simd_level")
def test_batches_equal_single_evaluations(puma: dk.Robot) -> None:
    # 19 configurations: two packs and more, and a rest, at every level. The batch and the
    # single path may round differently (a fused multiply-add in one and not the other).
    rng = np.random.default_rng(0)
    Q = rng.uniform(-np.pi, np.pi, (19, 6))
    Q_strided = np.asfortranarray(Q)
    for frame in ("space", "body", "hybrid"):
        for order in ("wv", "vw"):
            batch = puma.jacobian(Q_strided, frame, order)
            assert batch.shape == (19, 6, 6)
            for k in range(19):
                np.testing.assert_allclose(batch[k], puma.jacobian(Q[k], frame, order), rtol=0, atol=1e-12)
    assert puma.fk(Q).shape == (19, 4, 4) and puma.frames(Q).shape == (19, 7, 4, 4)
    for k in range(19):
        np.testing.assert_allclose(puma.fk(Q)[k], puma.fk(Q[k]), rtol=0, atol=1e-12)
    np.testing.assert_array_equal(puma.frames(Q)[3], puma.frames(Q[3]))


@pytest.mark.usefixtures("each_simd_level")
def test_large_batches_equal_single_evaluations_to_1e_12() -> None:
    # 1000 configurations take the SIMD kernel on every core; the models cover DH, PoE with
    # prismatic and screw joints, and URDF.
    rng = np.random.default_rng(1)
    for name in ("puma560", "stanford", "panda", "ur10"):
        robot = dk.load(name)
        Q = rng.uniform(-3, 3, (1000, robot.dof))
        for frame in ("space", "body", "hybrid"):
            batch, poses = robot.jacobian(Q, frame), robot.fk(Q)
            for k in range(0, 1000, 37):
                np.testing.assert_allclose(batch[k], robot.jacobian(Q[k], frame), rtol=0, atol=1e-12)
                np.testing.assert_allclose(poses[k], robot.fk(Q[k]), rtol=0, atol=1e-12)


def test_out_receives_the_result_and_is_returned(puma: dk.Robot) -> None:
    rng = np.random.default_rng(3)
    Q = rng.uniform(-np.pi, np.pi, (37, 6))
    J_out, T_out = np.full((37, 6, 6), np.nan), np.full((37, 4, 4), np.nan)
    assert puma.jacobian(Q, "hybrid", out=J_out) is J_out
    assert puma.fk(Q, out=T_out) is T_out
    np.testing.assert_array_equal(J_out, puma.jacobian(Q, "hybrid"))
    np.testing.assert_array_equal(T_out, puma.fk(Q))
    one_J, one_T = np.full((6, 6), np.nan), np.full((4, 4), np.nan)
    assert puma.jacobian(Q[5], "body", "vw", out=one_J) is one_J and puma.fk(Q[5], out=one_T) is one_T
    np.testing.assert_array_equal(one_J, puma.jacobian(Q[5], "body", "vw"))
    np.testing.assert_array_equal(one_T, puma.fk(Q[5]))


@pytest.mark.parametrize(
    "out, code, message",
    [
        (np.zeros((5, 6, 5)), "wrong_shape", r"out: expected shape \(5, 6, 6\), got \(5, 6, 5\)"),
        (np.zeros((6, 6)), "wrong_shape", r"expected shape \(5, 6, 6\), got \(6, 6\)"),
        (np.zeros((5, 6, 6), dtype=np.float32), "wrong_type", "float32"),
        (np.zeros((6, 6, 5)).transpose(0, 2, 1), "wrong_type", "non-contiguous"),
        ([[0.0] * 6] * 6, "wrong_type", "got list"),
    ],
)
def test_bad_out(puma: dk.Robot, out, code: str, message: str) -> None:
    with pytest.raises(dk.DiffkinError, match=message) as error:
        puma.jacobian(np.zeros((5, 6)), out=out)
    assert error.value.code == code


def test_out_that_is_read_only_or_shares_q_is_refused(puma: dk.Robot) -> None:
    read_only = np.zeros((4, 4))
    read_only.flags.writeable = False
    with pytest.raises(dk.DiffkinError, match="read-only") as error:
        puma.fk(np.zeros(6), out=read_only)
    assert error.value.code == "wrong_type"
    # q as a view of the result's own memory: the batch would read joint values it has overwritten.
    memory = np.zeros(8 * 16)
    with pytest.raises(dk.DiffkinError, match="shares memory with it") as error:
        puma.fk(memory[:48].reshape(8, 6), out=memory.reshape(8, 4, 4))
    assert error.value.code == "wrong_type"
    np.testing.assert_array_equal(memory, 0.0)


def test_batches_work_in_a_forked_child(puma: dk.Robot) -> None:
    # The worker threads of the parent are not in a child made by fork(): there the batch
    # runs on the calling thread instead of waiting for them.
    import multiprocessing

    Q = np.random.default_rng(2).uniform(-np.pi, np.pi, (4000, 6))
    expected = puma.jacobian(Q)
    with multiprocessing.get_context("fork").Pool(1) as pool:
        in_child = pool.apply(_batch_in_child, (Q,))
    np.testing.assert_array_equal(in_child, expected)


def _batch_in_child(Q: np.ndarray) -> np.ndarray:
    return dk.load(MODELS / "puma560.json").jacobian(Q)


def test_order_vw_swaps_the_halves(puma: dk.Robot) -> None:
    q = np.linspace(-1, 1, 6)
    J_wv, J_vw = puma.jacobian(q, "hybrid", "wv"), puma.jacobian(q, "hybrid", "vw")
    np.testing.assert_array_equal(J_vw[:3], J_wv[dk.LINEAR : dk.LINEAR + 3])
    np.testing.assert_array_equal(J_vw[3:], J_wv[dk.ANGULAR : dk.ANGULAR + 3])


def test_frames_are_the_dh_frames(puma: dk.Robot) -> None:
    model = json.loads((MODELS / "puma560.json").read_text())
    q = np.array([0.3, -0.2, 0.5, 1.1, -0.7, 0.4])
    frames = puma.frames(q)
    assert frames.shape == (7, 4, 4)
    T = np.eye(4)
    for i, row in enumerate(model["dh"]["joints"]):
        theta, alpha = np.radians(row["theta"]) + q[i], np.radians(row["alpha"])
        ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
        A = np.array(
            [
                [ct, -st * ca, st * sa, row["a"] * ct],
                [st, ct * ca, -ct * sa, row["a"] * st],
                [0, sa, ca, row["d"]],
                [0, 0, 0, 1],
            ]
        )
        T = T @ A
        np.testing.assert_allclose(frames[i + 1], T, atol=1e-14)
    np.testing.assert_allclose(puma.fk(q), T, atol=1e-14)


def test_from_dh_accepts_rows_and_dicts() -> None:
    rows = [[1.0, 0.0, 0.0, 0.0], [0.8, 0.0, 0.0, 0.0]]
    dicts = [{"type": "revolute", "a": a, "alpha": al, "d": d, "theta": th} for a, al, d, th in rows]
    q = [0.5, -0.3]
    np.testing.assert_array_equal(dk.Robot.from_dh(rows).jacobian(q), dk.Robot.from_dh(dicts).jacobian(q))
    deg = dk.Robot.from_dh([[0, 90, 0.1, 30]], angle_unit="deg")
    rad = dk.Robot.from_dh([[0, np.pi / 2, 0.1, np.pi / 6]])
    np.testing.assert_allclose(deg.fk([0.2]), rad.fk([0.2]), atol=1e-15)


def test_to_poe_round_trip_keeps_base_and_tool(puma: dk.Robot) -> None:
    base = dk.se3.exp([0.1, 0.2, 0.3, 1.0, 2.0, 3.0])
    tool = dk.se3.exp([0.0, 0.5, 0.0, 0.0, 0.0, 0.2])
    model = json.loads((MODELS / "puma560.json").read_text())
    robot = dk.load_model({**model, "base": base.tolist(), "tool": tool.tolist()})
    q = np.linspace(-1, 1, 6)
    for form in ("space", "body"):
        poe = robot.to_poe(form)
        np.testing.assert_allclose(poe.base, base, atol=1e-15)
        np.testing.assert_allclose(poe.tool, tool, atol=1e-15)
        again = dk.Robot.from_poe(poe.screws(form), poe.home(), form=form, base=poe.base, tool=poe.tool)
        np.testing.assert_allclose(again.jacobian(q, "body"), robot.jacobian(q, "body"), atol=1e-12)
        assert poe.name == "PUMA 560"


def test_joint_types_and_pitch() -> None:
    robot = dk.Robot.from_poe([[0, 0, 1, 0, 0, 0.1], [0, 0, 0, 1, 0, 0], [1, 0, 0, 0, 0, 0]], np.eye(4))
    assert robot.joint_types == ["screw", "prismatic", "revolute"]
    assert robot.pitches == pytest.approx([0.1, 0.0, 0.0])
    assert robot.dof == 3 and "dof=3" in repr(robot)
