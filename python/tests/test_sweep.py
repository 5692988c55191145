"""dk.sweep and diffkin sweep: samples, quantities, reductions, stores, Dask.

Expected values come from outside the sweep: the planar 2R arm's closed forms, the single
(one-configuration) calls, numpy's SVD of the Jacobians, scipy's Sobol' generator, numpy's
own grouping of the positions into voxels; a sweep on Dask is compared with the in-process
one (docs/sweeps.md says which parts are bit for bit).
"""

from __future__ import annotations

import logging
import os
import pathlib
import signal
import subprocess
import sys
import tomllib

import diffkin as dk
import numpy as np
import pytest
from diffkin import sweeps

distributed = pytest.importorskip("distributed")
zarr = pytest.importorskip("zarr")
from scipy.stats import qmc  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parents[2]
DIFFKIN = pathlib.Path(sys.executable).with_name("diffkin")
L1, L2 = 1.0, 0.8


@pytest.fixture(scope="module")
def panda() -> dk.Robot:
    return dk.load("panda")


@pytest.fixture(scope="module")
def client():
    """A LocalCluster of two worker processes of one thread each, as the issue asks."""
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=logging.ERROR
        ) as cluster,
        distributed.Client(cluster) as c,
    ):
        yield c


def arrays_of(result: sweeps.SweepResult) -> dict[str, np.ndarray]:
    return {name: np.asarray(result[name][:]) for name in result.keys()}


def assert_same_store(a: sweeps.SweepResult, b: sweeps.SweepResult) -> None:
    """Every per-configuration array and the voxels bit for bit; the stats' mean to 1e-15
    (docs/sweeps.md: the same tree gives the same bits, which this does not rely on)."""
    assert a.keys() == b.keys() and a.count == b.count and b.complete
    for name, value in arrays_of(a).items():
        other = np.asarray(b[name][:])
        assert value.dtype == other.dtype and np.array_equal(value, other, equal_nan=True), name
    if a.voxels is not None:
        for field in ("count", "best", "best_index", "origin"):
            assert np.array_equal(getattr(a.voxels, field), getattr(b.voxels, field), equal_nan=True), field
    for measure, stats in a.stats.items():
        other = b.stats[measure]
        assert (stats.count, stats.min, stats.max, stats.index_min, stats.index_max) == (
            other.count,
            other.min,
            other.max,
            other.index_min,
            other.index_max,
        )
        assert other.mean == pytest.approx(stats.mean, rel=1e-15, abs=0)


# ----------------------------------------------------------------------------------------
# Samples


def test_a_grid_of_the_planar_arm_gives_the_closed_forms() -> None:
    arm = dk.load("planar2r")
    q2 = np.linspace(-3.0, 3.0, 31)
    result = dk.sweep(
        arm,
        sweeps.Grid({0: np.linspace(-1.0, 1.0, 11), 1: q2}),
        "q,position,yoshikawa,singular",
        chunk=64,
        progress=False,
    )
    Q = result["q"]
    assert Q.shape == (11 * 31, 2)
    np.testing.assert_array_equal(Q[:31, 1], q2)  # the last joint varies fastest
    np.testing.assert_array_equal(Q[::31, 0], np.linspace(-1.0, 1.0, 11))
    x = L1 * np.cos(Q[:, 0]) + L2 * np.cos(Q[:, 0] + Q[:, 1])
    y = L1 * np.sin(Q[:, 0]) + L2 * np.sin(Q[:, 0] + Q[:, 1])
    np.testing.assert_allclose(result["position"], np.column_stack([x, y, 0 * x]), atol=1e-14)
    np.testing.assert_allclose(result["yoshikawa"], L1 * L2 * np.abs(np.sin(Q[:, 1])), atol=1e-14)
    # Planar rows (x, y): singular exactly where sin q2 = 0, which the grid hits at q2 = 0.
    np.testing.assert_array_equal(result["singular"], np.abs(np.sin(Q[:, 1])) < 1e-9)


def test_uniform_samples_are_the_same_whatever_the_chunk(panda: dk.Robot) -> None:
    samples = sweeps.Uniform(10_000, seed=7).bind(panda)
    Q = samples.rows(0, samples.count)
    for start, stop in ((0, 1), (3, 4099), (5001, 10_000)):
        np.testing.assert_array_equal(samples.rows(start, stop), Q[start:stop])
    box = dk.analysis.sampling_limits(panda)
    assert np.all(Q >= box[:, 0]) and np.all(Q < box[:, 1])
    assert not np.array_equal(sweeps.Uniform(10, seed=8).bind(panda).rows(0, 10), Q[:10])
    # Uniform in the box: each joint's mean within 5 standard errors of the middle.
    width = box[:, 1] - box[:, 0]
    assert np.all(np.abs(Q.mean(axis=0) - box.mean(axis=1)) < 5 * width / np.sqrt(12 * len(Q)))


def test_sobol_samples_are_scipys_sequence_chunk_by_chunk(panda: dk.Robot) -> None:
    limits = np.tile([-1.0, 2.0], (panda.dof, 1))
    samples = sweeps.Sobol(2**14, seed=3, limits=limits).bind(panda)
    reference = qmc.Sobol(panda.dof, scramble=True, bits=32, rng=np.random.default_rng([3, 0])).random(2**14)
    np.testing.assert_allclose(samples.rows(0, 2**14), -1.0 + 3.0 * reference, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(samples.rows(4096, 8192), samples.rows(0, 2**14)[4096:8192])
    np.testing.assert_array_equal(samples.at([0, 9000, 16383]), samples.rows(0, 2**14)[[0, 9000, 16383]])


def test_a_users_array_and_a_memory_map(panda: dk.Robot, tmp_path: pathlib.Path) -> None:
    Q = np.random.default_rng(1).uniform(-2, 2, (300, panda.dof))
    np.save(tmp_path / "q.npy", Q)
    for given in (Q, np.load(tmp_path / "q.npy", mmap_mode="r")):
        result = dk.sweep(panda, given, "q,pose", chunk=128, progress=False)
        np.testing.assert_array_equal(result["q"], Q)
        np.testing.assert_allclose(result["pose"], [panda.fk(q) for q in Q], atol=1e-14)


# ----------------------------------------------------------------------------------------
# Quantities and reductions


def test_quantities_equal_the_single_calls_and_numpys_svd(panda: dk.Robot) -> None:
    names = ["q", "pose", "position", "J_space", "J_body_vw", "J_hybrid", *dk.analysis.MEASURES, "singular", "rank"]
    result = dk.sweep(panda, "uniform:700", names, seed=2, chunk=256, progress=False)
    Q = result["q"]
    for i in range(0, 700, 37):
        q = Q[i]
        np.testing.assert_allclose(result["pose"][i], panda.fk(q), atol=1e-14)
        np.testing.assert_array_equal(result["position"][i], result["pose"][i][:3, 3])
        np.testing.assert_allclose(result["J_space"][i], panda.jacobian(q, "space"), atol=1e-13)
        np.testing.assert_allclose(result["J_body_vw"][i], panda.jacobian(q, "body", "vw"), atol=1e-13)
        J_v = panda.jacobian(q, "hybrid")[3:]  # the default part: translational rows
        np.testing.assert_allclose(result["J_hybrid"][i][3:], J_v, atol=1e-13)
        s = np.linalg.svd(J_v, compute_uv=False)
        assert result["yoshikawa"][i] == pytest.approx(np.prod(s), rel=1e-10)
        assert result["condition"][i] == pytest.approx(s[0] / s[-1], rel=1e-10)
        assert result["inverse_condition"][i] == pytest.approx(s[-1] / s[0], rel=1e-10)
        assert result["min_singular_value"][i] == pytest.approx(s[-1], rel=1e-10)
        assert result["isotropy"][i] == pytest.approx(np.prod(s) ** (2 / 3) / np.mean(s**2), rel=1e-10)
    np.testing.assert_allclose(result["yoshikawa"], dk.manipulability(panda, Q), rtol=1e-12)
    assert result["rank"].dtype == np.uint8 and np.all(result["rank"] == 3) and not result["singular"].any()


def test_singularity_flags_at_the_pumas_wrist() -> None:
    puma = dk.load("puma560")
    q5 = np.array([0.0, 1e-3, 0.5])  # q5 = 0 aligns the wrist axes 4 and 6
    result = dk.sweep(
        puma,
        sweeps.Grid({4: q5}, q=[0.1, -0.5, 0.8, 0.2, 0.0, 0.3]),
        "singular,rank,min_singular_value",
        part="full",
        length=1.0,
        progress=False,
    )
    np.testing.assert_array_equal(result["singular"], [True, False, False])
    np.testing.assert_array_equal(result["rank"], [5, 6, 6])
    assert result["min_singular_value"][0] < 1e-12


def test_voxels_and_stats_equal_numpys_grouping(panda: dk.Robot) -> None:
    result = dk.sweep(
        panda,
        "sobol:20000",
        "position,yoshikawa,condition,voxels,voxels:condition,stats",
        voxel_size=0.05,
        chunk=4096,
        progress=False,
    )
    P, m, c = result["position"], result["yoshikawa"], result["condition"]
    cells = np.floor(P / 0.05).astype(np.int64)
    unique, inverse, counts = np.unique(cells, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.reshape(-1)
    voxels = result.voxels
    assert voxels.measure == "yoshikawa" and voxels.size == 0.05
    at = tuple((unique - np.round(voxels.origin / 0.05).astype(np.int64)).T)
    np.testing.assert_array_equal(voxels.count[at], counts)
    assert voxels.count.sum() == 20000 and np.count_nonzero(voxels.count) == len(unique)
    best = np.full(len(unique), -np.inf)
    np.maximum.at(best, inverse, m)
    np.testing.assert_array_equal(voxels.best[at], best)
    np.testing.assert_array_equal(m[voxels.best_index[at]], best)  # the sample named has the best value
    worst = np.full(len(unique), np.inf)
    np.minimum.at(worst, inverse, c)
    np.testing.assert_array_equal(result.reductions["voxels:condition"].best[at], worst)
    assert voxels.volume == pytest.approx(len(unique) * 0.05**3)
    stats = result.stats["yoshikawa"]
    assert (stats.count, stats.min, stats.max) == (20000, m.min(), m.max())
    assert stats.mean == pytest.approx(np.mean(m), rel=1e-13)
    assert m[stats.index_max] == m.max()
    np.testing.assert_array_equal(stats.q_max, sweeps.Sobol(20000).bind(panda).at([stats.index_max])[0])


def test_the_chunk_size_changes_no_value(panda: dk.Robot) -> None:
    small = dk.sweep(panda, "sobol:5000", "position,yoshikawa,voxels,stats", chunk=512, progress=False)
    large = dk.sweep(panda, "sobol:5000", "position,yoshikawa,voxels,stats", chunk=4096, progress=False)
    assert_same_store(small, large)  # the stats' sum is added in another order: 1e-15


# ----------------------------------------------------------------------------------------
# Stores


def test_zarr_and_parquet_stores_read_back(panda: dk.Robot, tmp_path: pathlib.Path) -> None:
    names = "q,position,J_hybrid,yoshikawa,singular,voxels,stats"
    here = dk.sweep(panda, "sobol:3000", names, chunk=1024, progress=False)
    for suffix in ("zarr", "parquet"):
        path = tmp_path / f"s.{suffix}"
        written = dk.sweep(panda, "sobol:3000", names, store=path, chunk=1024, progress=False)
        assert written.format == suffix
        assert_same_store(here, written)
        again = dk.open_sweep(path)
        assert_same_store(here, again)
        assert again.robot == panda and isinstance(again.samples, sweeps.Sobol)
        with pytest.raises(dk.DiffkinError) as refused:
            dk.sweep(panda, "sobol:3000", names, store=path, progress=False)
        assert refused.value.code == "store_exists"
    (tmp_path / "mine.zarr").mkdir()
    (tmp_path / "mine.zarr" / "notes.txt").write_text("not a sweep")
    with pytest.raises(dk.DiffkinError, match="not a diffkin sweep") as refused:
        dk.sweep(panda, "sobol:10", "q", store=tmp_path / "mine.zarr", overwrite=True, progress=False)
    assert (tmp_path / "mine.zarr" / "notes.txt").exists()
    with pytest.raises(dk.DiffkinError) as refused:
        dk.open_sweep(tmp_path / "mine.zarr")
    assert refused.value.code == "not_a_sweep"


# ----------------------------------------------------------------------------------------
# Bad input: refused before any work


class UnpicklableRobot(dk.Robot):
    """A robot that cannot leave its process (as one holding a handle to hardware)."""

    def __reduce__(self):  # type: ignore[override]
        raise TypeError("holds a handle to the controller")


def test_bad_input_is_refused_before_any_work(panda: dk.Robot, tmp_path: pathlib.Path, client) -> None:
    store = tmp_path / "s.zarr"
    cases = [
        (dict(quantities="position,dexterity"), "unknown_quantity", "unknown quantity 'dexterity'"),
        (dict(quantities="voxels:speed"), "unknown_quantity", "'voxels:speed'"),
        (dict(samples="halton:100"), "unknown_samples", "'halton:100'"),
        (dict(samples="sobol:1.5"), "out_of_range", "whole number"),
        (dict(samples=np.zeros((4, 3))), "q_shape", "(N, 7)"),
        (dict(samples="sobol:1e15", quantities="J_hybrid"), "no_space", "do not fit"),
        (dict(measure="dexterity"), "unknown_measure", "dexterity"),
        (dict(client=client, store=None), "no_store", "store"),
    ]
    for kwargs, code, words in cases:
        arguments = dict(samples="sobol:1000", quantities="position", store=store, progress=False) | kwargs
        with pytest.raises(dk.DiffkinError) as refused:
            dk.sweep(panda, arguments.pop("samples"), arguments.pop("quantities"), **arguments)
        assert refused.value.code == code and words in str(refused.value), kwargs
        assert not store.exists(), kwargs
    robot = UnpicklableRobot.__new__(UnpicklableRobot)
    robot.__setstate__(panda.__getstate__())
    before = len(client.who_has())
    with pytest.raises(dk.DiffkinError, match="does not pickle") as refused:
        dk.sweep(robot, "sobol:1000", "position", store=store, client=client, progress=False)
    assert refused.value.code == "not_picklable" and not store.exists()
    assert len(client.who_has()) == before  # nothing was submitted
    assert dk.sweep(robot, "sobol:100", "position", progress=False).count == 100  # in-process it may


# ----------------------------------------------------------------------------------------
# Dask


def test_two_workers_sweep_a_million_configurations_as_in_process(
    panda: dk.Robot, tmp_path: pathlib.Path, client
) -> None:
    names = "position,yoshikawa,singular,voxels,stats"
    here = dk.sweep(panda, "sobol:1e6", names, store=tmp_path / "here.zarr", progress=False)
    seen: list[int] = []
    there = dk.sweep(
        panda,
        "sobol:1e6",
        names,
        store=tmp_path / "dask.zarr",
        client=client,
        progress=lambda done, total: seen.append(done),
    )
    assert there.workers == 2 and there.count == 10**6
    assert seen[-1] == 10**6 and len(seen) == -(-(10**6) // sweeps.CHUNK)  # the progress of every chunk
    assert_same_store(here, there)
    assert there.stats["yoshikawa"].mean == here.stats["yoshikawa"].mean  # the same tree: the same bits


def test_a_worker_killed_mid_sweep_leaves_a_complete_identical_store(
    panda: dk.Robot, tmp_path: pathlib.Path, client
) -> None:
    names = "position,yoshikawa,voxels,stats"
    here = dk.sweep(panda, "uniform:400000", names, chunk=8192, store=tmp_path / "here.zarr", progress=False)
    pids = client.run(os.getpid)
    victim = sorted(pids)[0]
    killed: list[int] = []

    def kill_once(done: int, total: int) -> None:
        if not killed and done >= total // 4:
            os.kill(pids[victim], signal.SIGKILL)
            killed.append(done)

    there = dk.sweep(
        panda, "uniform:400000", names, chunk=8192, store=tmp_path / "dask.zarr", client=client, progress=kill_once
    )
    assert killed and killed[0] < 400000
    assert victim not in client.run(os.getpid)  # the worker was lost (its nanny started another)
    assert there.complete and dk.open_sweep(tmp_path / "dask.zarr").complete
    assert_same_store(here, there)
    client.wait_for_workers(2, timeout=60)


# ----------------------------------------------------------------------------------------
# The command


def diffkin(*args: str, cwd: pathlib.Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(DIFFKIN), *args], capture_output=True, text=True, timeout=180, cwd=cwd)


def test_the_command_writes_a_store_on_a_local_cluster_and_draws_it(panda: dk.Robot, tmp_path: pathlib.Path) -> None:
    store, atlas = tmp_path / "panda.zarr", tmp_path / "atlas.png"
    run = diffkin(
        "sweep",
        "panda",
        "--samples",
        "sobol:16384",
        "--quantities",
        "position,manipulability,voxels",
        "--chunk",
        "4096",
        "-o",
        str(store),
        "--workers",
        "2",
    )
    assert run.returncode == 0, run.stderr
    here = dk.sweep(panda, "sobol:16384", "position,manipulability,voxels", chunk=4096, progress=False)
    assert_same_store(here, dk.open_sweep(store))
    run = diffkin("sweep", str(store), "--plot", str(atlas))
    assert run.returncode == 0, run.stderr
    assert atlas.read_bytes().startswith(b"\x89PNG") and atlas.stat().st_size > 20000


def test_the_two_joint_heat_map_is_a_view_of_a_store(tmp_path: pathlib.Path) -> None:
    store, heat = tmp_path / "arm.zarr", tmp_path / "heat.png"
    run = diffkin("sweep", "planar2r", "--steps", "21", "-o", str(store))
    assert run.returncode == 0, run.stderr
    result = dk.open_sweep(store)
    np.testing.assert_allclose(result["yoshikawa"][:], L1 * L2 * np.abs(np.sin(result["q"][:, 1])), atol=1e-14)
    assert diffkin("sweep", str(store), "--plot", str(heat)).returncode == 0
    assert heat.read_bytes().startswith(b"\x89PNG")


@pytest.mark.parametrize(
    "args, words",
    [
        (("--quantities", "position,dexterity"), "unknown quantity 'dexterity'"),
        (("--samples", "sobol:1e15", "--quantities", "J_hybrid"), "do not fit"),
        (("--samples", "sobol:1e3", "--quantities", "voxels", "-o", "-"), "CSV"),
        (("--scheduler", "tcp://127.0.0.1:1", "--workers", "2"), "not both"),
    ],
)
def test_the_command_refuses_bad_input_without_a_traceback(
    args: tuple[str, ...], words: str, tmp_path: pathlib.Path
) -> None:
    output = ("-o", str(tmp_path / "s.zarr")) if "-o" not in args else ()
    run = diffkin("sweep", "panda", *args, *output)
    assert run.returncode in (1, 2) and "Traceback" not in run.stderr
    assert words in run.stderr and not (tmp_path / "s.zarr").exists()


def test_without_the_extra_the_error_names_it(tmp_path: pathlib.Path) -> None:
    code = (
        "import sys\nsys.modules['distributed'] = None\nsys.modules['zarr'] = None\n"
        "from diffkin._command import main\n"
        "sys.exit(main(['sweep', 'planar2r', '--steps', '3', '-o', 's.zarr']))\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert run.returncode == 1 and "Traceback" not in run.stderr
    assert run.stderr == (
        "diffkin: error: a sweep's Zarr store needs zarr, which is not installed: pip install 'diffkin[sweep]'\n"
    )


def test_the_extra_and_the_development_requirements_agree() -> None:
    extra = tomllib.loads((REPO / "python" / "pyproject.toml").read_text())["project"]["optional-dependencies"]["sweep"]
    lines = {line.strip() for line in (REPO / "python" / "requirements-dev.txt").read_text().splitlines()}
    assert all(requirement in lines for requirement in extra), (extra, lines)
