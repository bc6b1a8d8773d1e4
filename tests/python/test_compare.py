"""lvsim.compare and lvsim.interpolate against `lvsim compare` on the same files."""
import numpy as np

import lvsim

METRICS = ["max_abs", "max_rel_peak", "rms", "t_max", "scd", "peak"]


def _agree(py, cpp):
    for name in cpp.index:
        for m in METRICS:
            a, b = py.loc[name, m], cpp.loc[name, m]
            assert (np.isinf(a) and a == b) or abs(a - b) <= 1e-12 * max(abs(b), 1e-300), (name, m, a, b)


def test_compare_agrees_with_lvsim_compare(rkg_run, cvode_run, compare_file):
    cpp = lvsim.open_compare(compare_file)["variables"]
    py = lvsim.compare(rkg_run, cvode_run)
    assert list(py.index) == list(cpp.index) and len(cpp) > 20
    _agree(py, cpp)


def test_compare_across_events(run_lvsim, stop_run, cvode_run, tmp_path):
    """B with stick/release events: the Hermite never bridges an event pair."""
    out = tmp_path / "c.h5"
    run_lvsim("compare", cvode_run, stop_run, "--h5", out, "--vars", "beta,phi,Y,eta_1", "-q")
    _agree(lvsim.compare(cvode_run, stop_run, ["beta", "phi", "Y", "eta_1"]),
           lvsim.open_compare(out)["variables"])


def test_interpolate_reproduces_samples_and_is_right_continuous(stop_run):
    ds = lvsim.open_run(stop_run)
    t = ds.time.values
    plain = np.flatnonzero(~ds.is_event_sample.values)
    got = lvsim.interpolate(stop_run, t[plain], ["beta", "phi"])
    np.testing.assert_array_equal(got.beta.values, ds.beta.values[plain])
    pairs = np.flatnonzero(np.diff(t) == 0)
    at_events = lvsim.interpolate(stop_run, t[pairs], ["beta"])
    np.testing.assert_array_equal(at_events.beta.values, ds.beta.values[pairs + 1])  # the after sample


def test_interpolate_is_cubic_hermite(cvode_run):
    """At a midpoint the value is the cubic Hermite of the two samples and their stored rates."""
    ds = lvsim.open_run(cvode_run)
    i = 57
    t0, t1 = ds.time.values[i], ds.time.values[i + 1]
    y0, y1 = ds.phi.values[i], ds.phi.values[i + 1]
    d0, d1 = ds.ddt_phi.values[i], ds.ddt_phi.values[i + 1]
    h = t1 - t0
    want = (y0 + y1) / 2 + h * (d0 - d1) / 8
    got = lvsim.interpolate(cvode_run, [t0 + h / 2], ["phi"]).phi.values[0]
    assert abs(got - want) <= 1e-15 * max(abs(y0), abs(y1)) + 1e-18
