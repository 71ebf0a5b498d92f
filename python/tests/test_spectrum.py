"""The whole filtration through the Python package against the spectrum goldens (CGAL's
spectrum, GUDHI's persistence, the optimal radii), compared as tests/support/mod.rs does."""

from __future__ import annotations

import numpy as np
import pytest

import alphashade

from conftest import load_points, spectrum_cases

SPECTRA = spectrum_cases()


def merge_close(values: np.ndarray) -> np.ndarray:
    """Chain-merges neighbours within 1e-12 relative (one exact value can come out of a
    formula as neighbouring doubles)."""
    values = np.asarray(values, dtype=np.float64)
    if len(values) == 0:
        return values
    gaps = np.diff(values) > 1e-12 * np.maximum(np.abs(values[1:]), np.abs(values[:-1]))
    return values[np.concatenate(([True], gaps))]


def close(a: np.ndarray, b: np.ndarray) -> bool:
    if len(a) != len(b):
        return False
    with np.errstate(invalid="ignore"):  # inf - inf: the equality decides those
        return bool(np.all((a == b) | (np.abs(a - b) <= 1e-9 * np.maximum(np.abs(a), np.abs(b)))))


def lasting(pairs: np.ndarray) -> np.ndarray:
    """(birth, death) pairs off the diagonal (beyond 1e-9 relative), sorted."""
    birth, death = pairs[:, 0], pairs[:, 1]
    keep = np.isinf(death) | (death - birth > 1e-9 * np.maximum(np.abs(birth), np.abs(death)))
    kept = pairs[keep]
    return kept[np.lexsort((kept[:, 0], kept[:, 1]))]


@pytest.mark.parametrize("case", SPECTRA, ids=[c["dataset"] for c in SPECTRA])
def test_spectrum_persistence_optimal(case: dict) -> None:
    family = alphashade.AlphaShape(load_points(case["dataset"]), backend="cpu")
    for mode in ("regularized", "general"):
        ours = family.spectrum(mode)
        assert np.all(np.diff(ours) > 0)
        assert close(merge_close(ours), merge_close(case[mode]["values"])), mode
    pairs = family.persistence()
    for dim in (0, 1):
        gold = np.array(
            [[b, np.inf if d is None else d] for b, d in case["persistence"][str(dim)]],
            dtype=np.float64,
        ).reshape(-1, 2)
        ours = pairs[pairs[:, 0] == dim][:, 1:]
        a, b = lasting(ours), lasting(gold)
        assert len(a) == len(b), f"dimension {dim}: {len(a)} vs {len(b)} pairs"
        assert close(a[:, 0], b[:, 0]) and close(a[:, 1], b[:, 1]), f"dimension {dim}"
    best = family.optimal_alpha()
    for key in ("all_points", "one_region"):
        gold = case["optimal"][key]
        ours = getattr(best, key)
        assert (ours is None) == (gold is None), key
        if gold is not None:
            assert abs(ours - gold) <= 1e-9 * gold, f"{key}: {ours} vs {gold}"
    curve = family.betti_curve()
    assert np.all(np.diff(curve.radius) > 0)
    if len(curve.radius):
        # From the last change on, one component and no hole (the convex hull).
        assert (curve.b0[-1], curve.b1[-1]) == (1, 0)
