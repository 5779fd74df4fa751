"""Every binding on the seed case equals the CLI's JSON for the same inputs."""

import math

import numpy as np
import pytest

import rotorfault as rf
from conftest import SEED, cli_error, cli_json, plain


@pytest.fixture(scope="module")
def case():
    return rf.load_case(SEED)


def test_load_case_and_properties(case):
    assert case.name == "ma2013"
    assert case.n_nodes == 26
    x = case.node_x
    assert x.dtype == np.float64 and x.shape == (26,)
    assert x[0] == 0.0 and np.all(np.diff(x) > 0)
    assert case.speed_rpm == 1680.0


def test_critical_speeds_equal_cli(case):
    got = case.critical_speeds()
    assert isinstance(got["critical_speeds_rpm"], np.ndarray)
    assert plain(got) == cli_json("critical", SEED)


def test_modal_equals_cli(case):
    got = case.modal(1680.0, modes=6)
    assert plain(got) == cli_json("modal", SEED, "--speed", 1680, "--modes", 6)
    assert got["modes"][0]["whirl"] in ("forward", "backward")


def test_campbell_equals_cli(case):
    speeds = np.arange(0.0, 3001.0, 500.0)
    got = case.campbell(speeds, modes=4)
    assert got["frequencies_hz"].shape == (len(speeds), 4)
    assert got["frequencies_hz"].dtype == np.float64
    assert plain(got) == cli_json("campbell", SEED, "--speeds", "0:3000:500", "--modes", 4)


def test_unbalance_equals_cli(case):
    speeds = list(np.arange(100.0, 3001.0, 100.0))
    got = case.unbalance(speeds, 19, "z", operating=(1500.0, 2000.0))
    assert got["amplitude_m"].shape == (30,)
    want = cli_json("unbalance", SEED, "--speeds", "100:3000:100", "--node", 19, "--dir", "z",
                    "--operating", "1500:2000")
    assert plain(got) == want


def test_overrides_as_dict_and_list_equal_cli():
    a = rf.load_case(SEED, set={"pedestal[0].support.kb1": 2e5})
    b = rf.load_case(SEED, set=["pedestal[0].support.kb1=2e5"])
    want = cli_json("modal", SEED, "--speed", 1000, "--modes", 4, "--regime", "bolts",
                    "--set", "pedestal[0].support.kb1=2e5")
    assert plain(a.modal(1000.0, modes=4, regime="bolts")) == want
    assert plain(b.modal(1000.0, modes=4, regime="bolts")) == want


RUN = dict(revs=60, transient=40, samples_per_rev=64)
RUN_FLAGS = ["--revs", 60, "--transient", 40, "--samples-per-rev", 64]


@pytest.fixture(scope="module")
def run(case):
    return case.simulate(1680.0, **RUN)


def test_simulate_equals_cli(run):
    want = cli_json("simulate", SEED, "--speed", 1680, *RUN_FLAGS)
    got = {k: plain(run[k]) for k in want}
    for d in (got, want):
        d.pop("wall_s")
    assert got == want


def test_simulate_arrays_shapes_dtypes_units(run):
    n, spr = 60 * 64, 64
    t, u, v = run["time_s"], run["displacement_m"], run["velocity_m_s"]
    assert t.shape == (n,) and u.shape == (n, 2) and v.shape == (n, 2)
    assert t.dtype == u.dtype == v.dtype == np.float64
    # Samples every 1/spr revolution at 1680 r/min (s).
    assert np.allclose(np.diff(t), 60.0 / 1680.0 / spr, rtol=1e-9)
    # The Poincaré points are the displacement (m) at the last sample of each revolution.
    assert np.array_equal(run["poincare"], u[spr - 1 :: spr])
    assert run["poincare"].shape == (60, 2)
    # Peak-to-peak of the record, as reported.
    assert run["peak_to_peak"]["y"] == np.ptp(u[:, 0])
    # Velocity (m/s) is the time derivative of displacement: central differences of z agree to
    # 3.0 % RMS at 64 samples per revolution (measured; y, kicked by the pedestal's impacts,
    # is too rough for a difference quotient at this sampling).
    dzdt = (u[2:, 1] - u[:-2, 1]) / (t[2:] - t[:-2])
    rms = lambda x: np.sqrt(np.mean(x**2))
    assert rms(dzdt - v[1:-1, 1]) < 0.1 * rms(v[:, 1])
    assert run["pedestal_displacement_m"].shape == (n,)
    s = run["spectrum"]
    assert s["order"].shape == s["amplitude_y_m"].shape == (n // 2 + 1,)
    assert s["order"][60] == 1.0  # 1X at bin revs
    assert run["evidence"]["poincare"]["distinct"] == run["distinct_poincare_points"]
    assert run["lyapunov"] is None or set(run["lyapunov"]) == {"per_s", "per_rev", "uncertainty_per_rev"}


def test_bad_case_raises_case_error_with_location(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(SEED.read_text().replace("kb1 = 2e4 ", "kb1 = -2e4 "))
    with pytest.raises(rf.CaseError) as e:
        rf.load_case(bad)
    msg = str(e.value)
    assert msg.startswith(f"{bad}:") and "key `pedestal[0].support.kb1`" in msg
    line, col = msg.split(":")[1:3]
    assert int(line) > 0 and int(col) > 0
    code, err = cli_error("critical", bad)
    assert code == 2 and msg in err
    with pytest.raises(rf.CaseError, match="TOML syntax error"):
        rf.Case.from_toml("name = [", name="x.toml")
    with pytest.raises(rf.CaseError, match="node 99"):
        rf.load_case(SEED).simulate(1680.0, node=99)
    assert issubclass(rf.CaseError, ValueError)
    assert issubclass(rf.NumericalError, RuntimeError)


def test_missing_file_is_file_not_found():
    with pytest.raises(FileNotFoundError):
        rf.load_case("/nonexistent/case.toml")


def test_from_toml_equals_load_case(case):
    again = rf.Case.from_toml(SEED.read_text(), name=str(SEED))
    assert plain(again.critical_speeds()) == plain(case.critical_speeds())


SWEEP = "pedestal[0].support.kb1=[2e4,2e5,2e6]"
SWEEP_RUN = dict(speed_rpm=1680.0, revs=40, transient=30, samples_per_rev=64, lyapunov=False)
SWEEP_FLAGS = ["--speed", 1680, "--revs", 40, "--transient", 30, "--samples-per-rev", 64,
               "--no-lyapunov"]


def test_sweep_equals_cli_for_1_and_2_threads(case, tmp_path):
    one = rf.sweep(case, SWEEP, threads=1, **SWEEP_RUN)
    two = rf.sweep(case, [SWEEP], threads=2, **SWEEP_RUN)
    assert one == two
    assert [r["params"]["pedestal[0].support.kb1"] for r in one] == [2e4, 2e5, 2e6]
    for threads in (1, 2):
        want = cli_json("sweep", SEED, "--param", SWEEP, *SWEEP_FLAGS, "--threads", threads,
                        "--out", tmp_path / f"t{threads}")
        assert want["failed"] == []
        assert one == want["points"]


def test_sweep_frame_when_pandas_present(case):
    pd = pytest.importorskip("pandas")
    df = rf.sweep(case, "pedestal[0].support.kb1=[2e4,2e5]", threads=2, frame=True, **SWEEP_RUN)
    assert isinstance(df, pd.DataFrame)
    assert list(df["pedestal[0].support.kb1"]) == [2e4, 2e5]
    assert "verdict" in df.columns


def test_gil_released_during_sweep(case):
    """A Python thread keeps running while Rust sweeps."""
    import threading
    import time

    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.005)

    th = threading.Thread(target=tick)
    th.start()
    t0 = time.perf_counter()
    # Long enough that the call lasts well over 0.1 s on an idle machine (the short SWEEP_RUN
    # took 0.03 s after session 7's solver savings, too short to count ticks in).
    long_run = dict(SWEEP_RUN, revs=1000, transient=200)
    rf.sweep(case, "pedestal[0].support.kb1=[2e4,2e5]", threads=1, **long_run)
    t1 = time.perf_counter()
    stop.set()
    th.join()
    during = [t for t in ticks if t0 < t < t1]
    # With the GIL held the ticker could not run at all inside the call (0 ticks). A fixed
    # share of the 5 ms ticks is not required: on a loaded machine the sleeping thread wakes
    # late (41 ticks in 1.09 s at load 30, against 217 possible).
    assert t1 - t0 > 0.1 and len(during) >= 5, (len(during), t1 - t0)


def test_reduce_keyword_names_the_model_and_agrees_within_the_certificate(case):
    # `reduce=` and `reduce_tol=` are the flags of `simulate`/`sweep` (`--reduce`, `--reduce-tol`).
    kw = dict(revs=60, transient=40, samples_per_rev=64, lyapunov=False, floquet=False)
    red = case.simulate(1680.0, reduce="auto", **kw)
    full = case.simulate(1680.0, reduce="off", **kw)
    assert red["model"]["kind"] == "reduced" and full["model"]["kind"] == "full"
    assert red["model"]["coordinates"] < full["model"]["coordinates"]
    eps = red["model"]["certified_error"]
    assert 0 < eps <= 1e-6
    # P1 at λ = 4, 1680 r/min: the Poincaré points agree within 30 × the certificate of the
    # orbit's size (docs/validation.md: observed ≤ 3 × on the periodic sample).
    size = np.max(np.abs(full["poincare"]))
    assert np.max(np.abs(red["poincare"] - full["poincare"])) <= 30 * eps * size
    assert red["verdict"] == full["verdict"]
    with pytest.raises(rf.CaseError):
        case.simulate(1680.0, reduce="sometimes", **kw)
    pts = rf.sweep(case, "speed_rpm=[1680]", threads=1, reduce="off", **kw)
    assert pts[0]["model"]["kind"] == "full"
