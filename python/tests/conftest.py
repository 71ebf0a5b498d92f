"""Shared fixtures: the repository's golden cases (tests/golden, with their data sets in
tests/data) and whether the GPU backend is to be tested."""

from __future__ import annotations

import gzip
import json
import os
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "golden"
DATA = ROOT / "tests" / "data"


def load_points(dataset: str) -> np.ndarray:
    return np.loadtxt(DATA / f"{dataset}.txt", ndmin=2)


def golden_cases() -> list[dict]:
    cases = []
    for path in sorted(GOLDEN.glob("*.json.gz")):
        if path.name.endswith("__spectrum.json.gz"):
            continue
        with gzip.open(path, "rt") as f:
            cases.append(json.load(f))
    assert len(cases) >= 68, f"golden cases missing: {len(cases)}"
    return cases


def spectrum_cases() -> list[dict]:
    cases = []
    for path in sorted(GOLDEN.glob("*__spectrum.json.gz")):
        with gzip.open(path, "rt") as f:
            cases.append(json.load(f))
    return cases


CASES = golden_cases()


def gpu_backends() -> list[str]:
    """The backends to test: the CPU, and the GPU where there is an adapter (which
    ALPHASHADE_REQUIRE_GPU=1, as in CI, makes a requirement)."""
    import alphashade

    try:
        alphashade.AlphaShape([(0, 0), (1, 0), (0, 1)], backend="gpu")
        return ["cpu", "gpu"]
    except RuntimeError as e:
        if os.environ.get("ALPHASHADE_REQUIRE_GPU") == "1":
            raise AssertionError(f"ALPHASHADE_REQUIRE_GPU=1 but no adapter: {e}") from None
        return ["cpu"]


@pytest.fixture(scope="session")
def backends() -> list[str]:
    return gpu_backends()
