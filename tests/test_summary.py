"""ddmr.summary's helpers for a study's own numbers: written atomically with their units and
definitions; extrapolated to zero step at first order.  (The key numbers themselves:
tests/test_simulate.py and tests/test_reproduction.py; the Floquet numbers: tests/test_stability.py.)
"""
import json

import numpy as np
import pytest

from ddmr import summary


def test_write_numbers(tmp_path):
    path = tmp_path / "numbers.json"
    summary.write_numbers({"b": {"value": 1.5, "unit": "s", "definition": "a time"}}, path)
    assert json.loads(path.read_text()) == {"b": {"value": 1.5, "unit": "s", "definition": "a time"}}
    assert [p.name for p in tmp_path.iterdir()] == ["numbers.json"]  # no temporary file left
    with pytest.raises(ValueError, match="numbers"):
        summary.write_numbers({"b": {"value": 1.5}}, path)


def test_extrapolated():
    """Richardson's first-order limit from each pair of resolutions."""
    q = [1.0 + 0.4 * h for h in (1.0, 0.5, 0.25)]  # first order, limit 1
    assert np.allclose(summary.extrapolated(q), [1.0, 1.0])
    with pytest.raises(ValueError, match="values"):
        summary.extrapolated([1.0])
