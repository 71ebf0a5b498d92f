"""alphashade.dask on a LocalCluster of worker processes (TCP on loopback): every golden data
set at all its radii in one call each (sharing the tiles), the regions exactly one machine's
polygons and the golden's counts; Parquet and CSV files read on the workers; a worker killed
mid-run (the cluster retries its task): the same result; a corrupt file: an error naming it
and nothing written; a tile over the point budget: refused."""

from __future__ import annotations

import json
import os

import numpy as np
import pandas as pd
import pytest

dd = pytest.importorskip("dask.dataframe")
distributed = pytest.importorskip("dask.distributed")

import alphashade  # noqa: E402
import alphashade.dask  # noqa: E402

from conftest import CASES, load_points  # noqa: E402


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    )
    with distributed.Client(cluster) as c:
        yield c
    cluster.close()


def frame(points: np.ndarray, parts: int = 3):
    return dd.from_pandas(pd.DataFrame(points, columns=["x", "y"]), npartitions=parts)


def one_machine_polygons(points: np.ndarray, radius: float, mode: str) -> list[tuple[np.ndarray, list[np.ndarray]]]:
    doc = json.loads(alphashade.AlphaShape(points, backend="cpu").shape(radius, mode=mode).to_json())
    return [(points[p["exterior"]], [points[h] for h in p["holes"]]) for p in doc["polygons"]]


def assert_rows_are(rows, points: np.ndarray, radius: float, mode: str, what: str) -> None:
    """Each row's polygon is one machine's: its exterior and its holes, vertex for vertex."""
    polygons = one_machine_polygons(points, radius, mode)
    assert len(rows) == len(polygons), what
    for geometry, (exterior, holes) in zip(rows.geometry, polygons):
        assert np.array_equal(np.asarray(geometry.exterior.coords)[:-1], exterior), what
        assert len(geometry.interiors) == len(holes), what
        for interior, hole in zip(geometry.interiors, holes):
            assert np.array_equal(np.asarray(interior.coords)[:-1], hole), what


DATASETS = sorted({c["dataset"] for c in CASES if c["input_points"] >= 3})


@pytest.mark.parametrize("dataset", DATASETS)
def test_every_golden_set_at_all_its_radii(dataset: str, client) -> None:
    points = load_points(dataset)
    span = float(np.ptp(points, axis=0).max())
    for mode in ("regularized", "general"):
        cases = [c for c in CASES if c["dataset"] == dataset and c["mode"] == mode]
        if not cases:
            continue
        radii = [c["R"] for c in cases]
        tile = max(span / 3.0, 1e-300)
        if np.ceil(span / tile) ** 2 > 900:
            tile = span
        result = alphashade.dask.alpha_shape(frame(points), radii, tile_size=tile, client=client, mode=mode)
        for c in cases:
            rows = result[result["radius"] == c["R"]]
            what = f"{c['case']} on dask"
            assert len(rows) == c["regions"], what
            assert int(rows["holes"].sum()) == c["counts"]["holes"], what
            assert abs(rows["area"].sum() - c["area"]) <= 1e-9 * max(c["area"], 1e-300), what
            assert_rows_are(rows, points, c["R"], mode, what)


def test_files_are_read_on_the_workers_and_a_corrupt_one_is_named(client, tmp_path) -> None:
    points = load_points("annulus_2e4")
    parts = np.array_split(points, 4)
    paths = []
    for k, part in enumerate(parts):
        table = pd.DataFrame(part, columns=["x", "y"])
        path = tmp_path / (f"part{k}.parquet" if k % 2 == 0 else f"part{k}.csv")
        if k % 2 == 0:
            table.to_parquet(path)
        else:
            table.to_csv(path, index=False)
        paths.append(str(path))
    result = alphashade.dask.alpha_shape(paths, 0.02, tile_size=0.4, client=client)
    assert_rows_are(result, points, 0.02, "regularized", "from files")
    out = tmp_path / "shape.parquet"
    assert alphashade.dask.alpha_shape(paths, 0.02, tile_size=0.4, client=client, out=str(out)) is None
    import geopandas

    written = geopandas.read_parquet(out)
    assert len(written) == len(result) and written.geometry.equals(result.geometry)

    bad = tmp_path / "bad.csv"
    bad.write_text("x,y\n0.1,0.2\n0.3,oops\n")
    target = tmp_path / "never.parquet"
    with pytest.raises(ValueError, match="bad.csv"):
        alphashade.dask.alpha_shape(paths + [str(bad)], 0.02, tile_size=0.4, client=client, out=str(target))
    assert not target.exists()


class CrashOnce(distributed.WorkerPlugin):
    """Kills its worker's process the first time any worker starts a tile kernel (a marker
    file says it happened)."""

    def __init__(self, marker: str) -> None:
        self.marker = marker

    def transition(self, key, start, finish, **kwargs) -> None:
        name = key[0] if isinstance(key, tuple) else key
        if finish == "executing" and "_kernel" in str(name) and not os.path.exists(self.marker):
            open(self.marker, "w").close()
            os._exit(1)


def test_a_worker_killed_mid_run_gives_the_same_shape(client, tmp_path) -> None:
    points = load_points("uniform_1e4")
    expected = alphashade.dask.alpha_shape(frame(points, 4), 0.01, tile_size=0.3, client=client)
    marker = tmp_path / "crashed"
    client.register_plugin(CrashOnce(str(marker)), name="crash-once")
    try:
        again = alphashade.dask.alpha_shape(frame(points, 4), 0.01, tile_size=0.3, client=client)
    finally:
        client.unregister_worker_plugin("crash-once")
    assert marker.exists(), "no worker was killed"
    assert again.geometry.equals(expected.geometry)
    assert_rows_are(again, points, 0.01, "regularized", "after a crash")


def test_a_tile_over_the_budget_is_refused(client) -> None:
    points = load_points("uniform_1e3")
    with pytest.raises(ValueError, match="budget"):
        alphashade.dask.alpha_shape(frame(points), 0.02, tile_size=0.5, client=client, max_tile_points=100)
    with pytest.raises(ValueError, match="column 'lon'"):
        alphashade.dask.alpha_shape(frame(points), 0.02, client=client, x="lon")


def test_lidar_and_headerless_text_are_read_on_the_workers(client, tmp_path) -> None:
    from conftest import DATA

    # LAS and LAZ by alphashade's own reader: the one-machine polygons of the same points.
    lidar = DATA / "lidar"
    points, crs = alphashade._alphashade.read_points(str(lidar / "letter_a_utm.laz"))
    assert crs is not None and len(points) == 3000
    for name in ("letter_a_utm.laz", "letter_a_utm.las"):
        result = alphashade.dask.alpha_shape([str(lidar / name)], 30.0, tile_size=250.0, client=client, crs=crs)
        assert_rows_are(result, points, 30.0, "regularized", name)
        assert result.crs is not None and result.crs.to_epsg() == 25832, name
    out = tmp_path / "letter.parquet"
    alphashade.dask.alpha_shape([str(lidar / "letter_a_utm.laz")], 30.0, client=client, crs=crs, out=str(out))
    import geopandas

    assert geopandas.read_parquet(out).crs.to_epsg() == 25832
    # An .xyz file without a header (x, y, z in white space) and a CSV with one.
    points = load_points("uniform_1e4")
    xyz = tmp_path / "scan.xyz"
    np.savetxt(xyz, np.column_stack([points, np.arange(len(points))]), fmt="%.17g")
    csv = tmp_path / "scan.csv"
    pd.DataFrame({"id": np.arange(len(points)), "x": points[:, 0], "y": points[:, 1]}).to_csv(csv, index=False)
    for path in (xyz, csv):
        result = alphashade.dask.alpha_shape([str(path)], 0.02, tile_size=0.3, client=client)
        assert_rows_are(result, points, 0.02, "regularized", path.name)
    with pytest.raises(ValueError, match="no header"):
        alphashade.dask.alpha_shape([str(xyz)], 0.02, client=client, x="lon", y="lat")


def test_mode_is_checked_before_anything_runs() -> None:
    # No client exists here: the mode is refused before one is looked for.
    with pytest.raises(ValueError, match="mode"):
        alphashade.dask.alpha_shape(frame(load_points("uniform_1e3")), 0.02, mode="regularised")


def test_the_kernel_keeps_the_triangles_on_the_worker() -> None:
    points = load_points("uniform_1e3")
    bounds = ((0.0, 0.0), (1.0, 1.0))
    halo = alphashade.tiles.margin(bounds, 0.5, 0.05)
    rows = alphashade.tiles.assignment(points, bounds, 0.5, halo)
    part = alphashade.dask._explode(pd.DataFrame(points, columns=["x", "y"]), 0, bounds, 0.5, halo)
    assert len(part) == len(rows) and part.memory_usage(index=False).sum() == 28 * len(rows)
    out = alphashade.dask._kernel(part, bounds, 0.5, halo, [0.05], "regularized", 10_000)
    assert sorted(cell for cell, _, _ in out) == [(0, 0), (0, 1), (1, 0), (1, 1)]
    assert sum(count for _, count, _ in out) == len(part)
    for _, _, pieces in out:
        assert pieces[0]["triangles"].shape == (0, 3)
        assert pieces[0]["counts"][2] > 0  # the triangles still counted, for Euler
    merged = alphashade.tiles.merge([pieces[0] for _, _, pieces in out])
    assert_rows_are(merged.to_geodataframe(), points, 0.05, "regularized", "merged without triangles")
