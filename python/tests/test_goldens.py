"""Every golden case (CGAL and GUDHI, tests/golden) through the Python package: the JSON
document compared as the Rust tests compare it (tests/support/mod.rs), the geometry against
an oracle written here (shapely's union of the interior triangles), on the CPU and the GPU,
one α at a time and several in one batch."""

from __future__ import annotations

import json

import numpy as np
import pytest
import shapely

import alphashade

from conftest import CASES, load_points


def index_set(rows, arity: int) -> set[tuple[int, ...]]:
    out = set()
    for row in rows:
        t = tuple(sorted(row if isinstance(row, list) else [row]))
        assert len(t) == arity
        out.add(t)
    return out


def rel_close(a: float, b: float, rel: float = 1e-9) -> bool:
    return a == b or abs(a - b) <= rel * max(abs(a), abs(b))


def diffs(doc: dict, golden: dict) -> list[str]:
    """Every difference between our document and the golden case (empty: identical)."""
    d = []
    for key in ("input_points", "unique_points", "regions"):
        if doc[key] != golden[key]:
            d.append(f"{key} {doc[key]} vs {golden[key]}")
    if doc["holes"] != golden["counts"]["holes"]:
        d.append(f"holes {doc['holes']} vs {golden['counts']['holes']}")
    if golden["regions"] != len(doc["polygons"]):
        d.append(f"polygons {len(doc['polygons'])} vs regions {golden['regions']}")
    ours_dup = {tuple(g) for g in doc["duplicates"]}
    if ours_dup != {tuple(g) for g in golden["duplicates"]} or len(ours_dup) != len(doc["duplicates"]):
        d.append("duplicates differ")
    for name, arity in (
        ("triangles", 3),
        ("regular_edges", 2),
        ("singular_edges", 2),
        ("singular_vertices", 1),
    ):
        ours = index_set(doc[name], arity)
        gold = index_set(golden[name], arity)
        if ours != gold or len(ours) != len(doc[name]):
            d.append(f"{name}: missing {len(gold - ours)}, extra {len(ours - gold)}")
    for name in ("area", "perimeter"):
        if not rel_close(doc[name], golden[name]):
            d.append(f"{name} {doc[name]} vs {golden[name]}")
    if doc["betti"] != golden["betti"]:
        d.append(f"betti {doc['betti']} vs {golden['betti']}")
    holes = sum(len(p["holes"]) for p in doc["polygons"])
    if holes != golden["counts"]["holes"]:
        d.append(f"holes {holes} vs {golden['counts']['holes']}")
    return d


def oracle(points: np.ndarray, triangles: list) -> shapely.Geometry:
    """The shape as shapely's union of its triangles."""
    if not triangles:
        return shapely.MultiPolygon()
    return shapely.union_all(shapely.polygons(points[np.array(triangles)]))


@pytest.mark.parametrize("case", CASES, ids=[c["case"] for c in CASES])
def test_golden(case: dict, backends: list[str]) -> None:
    points = load_points(case["dataset"])
    documents = []
    for backend in backends:
        family = alphashade.AlphaShape(points, backend=backend)
        assert family.backend == backend
        shape = family.shape(case["R"], mode=case["mode"])
        doc = json.loads(shape.to_json())
        assert doc["backend"] == backend
        d = diffs(doc, case)
        assert not d, f"{case['case']} on {backend}: {'; '.join(d)}"
        # The shape's own arrays are the document's.
        assert shape.triangles.tolist() == doc["triangles"]
        assert shape.regular_edges.tolist() == doc["regular_edges"]
        assert shape.singular_edges.tolist() == doc["singular_edges"]
        assert shape.singular_vertices.tolist() == doc["singular_vertices"]
        assert (shape.regions, shape.holes, list(shape.betti)) == (
            doc["regions"],
            doc["holes"],
            doc["betti"],
        )
        geometry = shape.geometry
        assert geometry.is_valid, shapely.is_valid_reason(geometry)
        expected = oracle(points, doc["triangles"])
        assert abs(geometry.area - doc["area"]) <= 1e-9 * max(doc["area"], 1e-300)
        if doc["area"] > 0:
            assert geometry.symmetric_difference(expected).area <= 1e-9 * doc["area"]
        parts = 0 if geometry.is_empty else len(getattr(geometry, "geoms", [geometry]))
        assert parts == doc["regions"]
        for key in ("backend", "adapter"):
            doc.pop(key)
        documents.append(doc)
    assert all(d == documents[0] for d in documents), "the backends differ"


@pytest.mark.parametrize("dataset", sorted({c["dataset"] for c in CASES}))
def test_several_alphas_in_one_batch(dataset: str, backends: list[str]) -> None:
    points = load_points(dataset)
    cases = [c for c in CASES if c["dataset"] == dataset]
    for backend in backends:
        family = alphashade.AlphaShape(points, backend=backend)
        for mode in ("regularized", "general"):
            radii = sorted({c["R"] for c in cases if c["mode"] == mode})
            if not radii:
                continue
            # Five or more: the batch's shared steps; pad with the spectrum's values.
            spectrum = family.spectrum(mode)
            extra = list(spectrum[:: max(1, len(spectrum) // 4)][:5]) if len(spectrum) else []
            wanted = radii + extra
            together = family.shapes(wanted, mode=mode)
            assert [s.radius for s in together] == [float(r) for r in wanted]
            for r, shape in zip(wanted, together):
                alone = family.shape(r, mode=mode)
                assert shape.to_json() == alone.to_json(), f"{dataset} {mode} r={r}"
            for c in cases:
                if c["mode"] == mode:
                    shape = together[wanted.index(c["R"])]
                    d = diffs(json.loads(shape.to_json()), c)
                    assert not d, f"{c['case']} in a batch on {backend}: {'; '.join(d)}"
