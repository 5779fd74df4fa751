"""ROSS files through Python: rf.from_ross and rf.to_ross."""

import json

import pytest

import rotorfault as rf
from conftest import ROOT, SEED, plain

FIX = ROOT / "tests" / "fixtures" / "ross"


@pytest.mark.parametrize("name", ["rotor_example", "hollow_cross_coupled", "speed_dependent"])
def test_from_ross_file_matches_ross_frequencies(name):
    case = rf.from_ross(FIX / f"{name}.toml")
    ref = json.loads((FIX / f"{name}.json").read_text())
    for s in ref["speeds"]:
        got = case.modal(s["speed_rpm"], modes=len(s["frequency_hz"]))["modes"]
        for m, f in zip(got, s["frequency_hz"]):
            # Measured: < 1e-9 relative (the issue allows 0.1 %).
            assert abs(m["frequency_hz"] - f) < 1e-3 * f


def test_to_ross_round_trip_and_warnings(tmp_path):
    case = rf.load_case(SEED)
    text, warnings = rf.to_ross(case, tmp_path / "rotor.toml")
    assert (tmp_path / "rotor.toml").read_text() == text
    assert any("pedestal" in w for w in warnings)
    assert any("unbalance" in w for w in warnings)
    back = rf.from_ross(tmp_path / "rotor.toml")
    assert back.n_nodes == case.n_nodes


def test_from_ross_live_rotor():
    ross = pytest.importorskip("ross")
    case = rf.from_ross(ross.rotor_example())
    assert case.n_nodes == 7
