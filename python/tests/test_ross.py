"""ROSS files through Python: rf.from_ross and rf.to_ross."""

import json
import math

import pytest

import rotorfault as rf
from conftest import ROOT, SEED, plain

FIX = ROOT / "tests" / "fixtures" / "ross"


@pytest.mark.parametrize("name", ["rotor_example", "hollow_cross_coupled", "speed_dependent"])
def test_from_ross_file_matches_ross_frequencies(name):
    case = rf.from_ross(FIX / f"{name}.toml")
    ref = json.loads((FIX / f"{name}.json").read_text())
    for s in ref["speeds"]:
        # `modal` lists the resonant modes (damping ratio < 0.5), as the CLI; ROSS lists all.
        ross = [f for f, d in zip(s["frequency_hz"], s["log_decrement"])
                if d / math.hypot(2 * math.pi, d) < 0.5]
        got = case.modal(s["speed_rpm"], modes=len(ross))["modes"]
        assert len(got) == len(ross)
        for m, f in zip(got, ross):
            # Measured: < 1e-9 relative (the issue allows 0.1 %).
            assert abs(m["frequency_hz"] - f) < 1e-3 * f


def test_to_ross_round_trip_and_warnings(tmp_path):
    case = rf.load_case(SEED)
    text, warnings = rf.to_ross(case, tmp_path / "rotor.toml")
    assert (tmp_path / "rotor.toml").read_text() == text
    assert any("pedestal" in w for w in warnings)
    assert any("unbalance" in w for w in warnings)
    # The seed's Rayleigh damping has an alpha term, which ROSS applies to the shaft only: the
    # file is written (with a warning) but is refused on the way back.
    assert any("alpha" in w for w in warnings)
    with pytest.raises(rf.CaseError, match="alpha"):
        rf.from_ross(tmp_path / "rotor.toml")
    text = SEED.read_text().replace(
        "rayleigh = { xi1 = 0.04, xi2 = 0.04, n1_rpm = 1680.0, n2_rpm = 6450.0 }", "alpha = 0.0\nbeta = 1e-5"
    )
    plain_case = rf.Case.from_toml(text, name="beta-only.toml")
    text, _ = rf.to_ross(plain_case, tmp_path / "plain.toml")
    back = rf.from_ross(tmp_path / "plain.toml")
    assert back.n_nodes == case.n_nodes


def test_from_ross_live_rotor():
    """A live `ross.Rotor` imports as its saved file does, and meets ROSS's own frequencies
    (the fixture was written by the same pinned ROSS from the same `rotor_example()`)."""
    ross = pytest.importorskip("ross")
    case = rf.from_ross(ross.rotor_example())
    assert case.n_nodes == 7
    ref = json.loads((FIX / "rotor_example.json").read_text())
    saved = rf.from_ross(FIX / "rotor_example.toml")
    for s in ref["speeds"]:
        live = case.modal(s["speed_rpm"], modes=6)["modes"]
        filed = saved.modal(s["speed_rpm"], modes=6)["modes"]
        assert len(live) == len(filed)
        for a, b in zip(live, filed):
            assert abs(a["frequency_hz"] - b["frequency_hz"]) < 1e-9 * b["frequency_hz"]
        ross_hz = [f for f, d in zip(s["frequency_hz"], s["log_decrement"])
                   if d / math.hypot(2 * math.pi, d) < 0.5]
        for m, f in zip(live, ross_hz):
            assert abs(m["frequency_hz"] - f) < 1e-3 * f
