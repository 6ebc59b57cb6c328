"""The pinned reference tables (tests/data/reference_lambdas.json) are what mpmath gives.

The default run reads the tables; the slow test recomputes every one of them from the
inputs recorded beside it (closed forms, tip-mass determinant, transfer matrices, all
refined to 30 digits, tests/reference.py) and requires the same doubles, so the data
cannot drift from its definition.
"""

from __future__ import annotations

import json

import pytest

import reference


def test_the_data_file_records_its_inputs() -> None:
    data = json.loads(reference.DATA.read_text(encoding="utf-8"))
    assert sorted(data["closed_form"]) == sorted("-".join(pair) for pair in reference.EQUATIONS)
    assert sorted(data["tip_mass"]) == sorted(reference.tip_mass_key(*t) for t in reference.TIP_MASSES)
    for table in ("closed_form", "tip_mass", "transfer"):
        for entry in data[table].values():
            assert entry["inputs"]["dps"] == reference.DPS
            assert len(entry["lambdas"]) == entry["inputs"]["n"]
            assert entry["lambdas"] == sorted(entry["lambdas"])


def test_pinned_closed_forms_against_blevins() -> None:
    # Blevins (1979), Table 8-1, 6-7 printed digits
    assert reference.roots("clamped", "free", 4) == pytest.approx(
        [1.875104, 4.694091, 7.854757, 10.995541], abs=5e-7)
    assert reference.roots("free", "clamped", 1) == reference.roots("clamped", "free", 1)
    assert reference.roots("pinned", "pinned", 3) == pytest.approx([3.141593, 6.283185, 9.424778],
                                                                   abs=5e-7)


@pytest.mark.slow
def test_regenerated_tables_equal_the_committed_data() -> None:
    """Every table recomputed with mpmath equals the file, to the last bit."""
    committed = json.loads(reference.DATA.read_text(encoding="utf-8"))
    assert reference.compute_tables() == committed
