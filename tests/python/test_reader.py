"""The lvsim Python package on real files written by the binary (tests/python/conftest.py)."""
import h5py
import numpy as np
import pandas as pd
import pytest

import lvsim


def test_open_run_states_by_name(cvode_run):
    ds = lvsim.open_run(cvode_run)
    assert list(ds.state.values[:3]) == ["beta", "Y", "phi"]
    np.testing.assert_array_equal(ds.y.sel(state="phi").values, ds.phi.values)
    np.testing.assert_array_equal(ds.ydot.sel(state="phi").values, ds.ddt_phi.values)
    assert ds.phi.attrs["units"] == "rad" and ds.phi.attrs["long_name"] == "pitch attitude"
    assert ds.attrs["status"] == "ok" and ds.attrs["integrator"] == "cvode-bdf"
    # Python names: 'F_N.x1' is F_N_x1 (attribute access), with the lvsim name kept.
    assert ds.F_N_x1.attrs["lvsim_name"] == "F_N.x1"
    assert "F_N_x1" in ds.state.values
    assert "F_N.x1" in lvsim.open_run(cvode_run, python_names=False).state.values


def test_open_run_decodes_flags(stop_run):
    ds = lvsim.open_run(stop_run)
    assert set(ds.gimbal_flag.values) >= {"free", "stuck_pos"} or set(ds.gimbal_flag.values) >= {"free", "stuck_neg"}
    codes = {"free": 0, "stuck_pos": 1, "stuck_neg": -1}
    np.testing.assert_array_equal([codes[v] for v in ds.gimbal_flag.values], ds.gimbal_mode.values)
    assert ds.is_event_sample.dtype == bool


def test_unique_times_keep_the_post_event_sample(stop_run):
    full = lvsim.open_run(stop_run)
    ds = lvsim.open_run(stop_run, unique_times=True)
    t = full.time.values
    assert (np.diff(t) == 0).any(), "the stop case has event pairs"
    assert np.all(np.diff(ds.time.values) > 0)
    assert ds.time.size == t.size - int((np.diff(t) == 0).sum())
    # At each repeated time the kept sample is the later (post-event) one.
    for i in np.flatnonzero(np.diff(t) == 0):
        np.testing.assert_array_equal(ds.y.sel(time=t[i]).values, full.y.isel(time=i + 1).values)
    ds.phi.sel(time=0.5, method="nearest")  # raises on repeated times


def test_events_by_name(stop_run):
    ev = lvsim.events(stop_run)
    assert len(ev) > 0
    assert isinstance(ev.kind.dtype, pd.CategoricalDtype)
    assert set(ev.kind.cat.categories) == {"stick_pos", "stick_neg", "graze", "release", "aero_switch",
                                           "breakpoint"}
    assert {"stick_pos", "stick_neg"} & set(ev.kind)
    with h5py.File(stop_run, "r") as f:
        np.testing.assert_array_equal(ev.time.values, f["events/t"][()])
        names = f["events/state"].attrs["names"].decode().split()
        j = names.index("beta")
        np.testing.assert_array_equal(ev.beta_before.values, f["events/y_before"][()][:, j])
        np.testing.assert_array_equal(ev.beta_after.values, f["events/y_after"][()][:, j])
    stick = ev[ev.kind.isin(["stick_pos", "stick_neg"])].iloc[0]
    assert stick.gimbal_before == "free" and stick.gimbal_after in ("stuck_pos", "stuck_neg")


def test_config_is_typed(cvode_run):
    c = lvsim.config(cvode_run)
    assert c["t_final"] == 2.0 and isinstance(c["t_final"], float)
    assert c["control.option"] == 1 and isinstance(c["control.option"], int)
    assert c["stop.enabled"] is True
    assert c["solver.kind"] == "cvode"
    assert c["initial.phi"] == 0.001
    assert c["control.gains.TGC1"] == 1.0 and c["control.gains.TGC9"] == float("inf")


def test_solver_stats(cvode_run, rkg_run):
    s = lvsim.solver_stats(cvode_run)
    assert s.integrator == "cvode-bdf"
    assert isinstance(s["steps"], int) and s["steps"] > 0
    assert s["n_segments"] == len(s.segments) > 1
    assert s["steps"] == s.segments["steps"].sum()
    r = lvsim.solver_stats(rkg_run)
    assert r.integrator == "rkg" and r["steps"] == 2000  # 2 s at dt = 1 ms


def test_open_coefficients(coefficients):
    cf = lvsim.open_coefficients(coefficients)
    assert cf.time.size == 11  # nodes 0, 10, ..., 100 s
    assert list(cf.gimbal.values) == ["free", "locked"]
    assert cf.K067.dims == ("gimbal", "time")
    with h5py.File(coefficients, "r") as f:
        np.testing.assert_array_equal(cf.K067.sel(gimbal="locked").values, f["cascade_locked/K067"][()])
        np.testing.assert_array_equal(cf.U_t.values, f["section2/U_t"][()])
        np.testing.assert_array_equal(cf.m.values, f["physical/m"][()])
    assert cf.U_t.attrs["group"] == "section2" and cf.m.attrs["group"] == "section2, physical"
    assert cf.attrs["variant"] == "resolved"
    # Mode shapes on the beam grid: nose-normalised (Y_i = 1 at the nose, the largest station).
    assert cf.Y_1.dims == ("time", "x")
    np.testing.assert_allclose(cf.Y_1.isel(x=int(np.argmax(cf.x.values))).values, 1.0, rtol=1e-12)


def test_mode_shapes_reproduce_the_stored_mode_values(coefficients):
    """Y_i and Y_i' at the sensor station x_a = 80 m (tests/data/vehicle_small.toml), interpolated
    from the stored shapes by cubic Hermite, equal the Section 2 coefficients Y_a_i, Yp_a_i the Data
    Program computed there: Hermite on the FE grid is exact for FE shapes (cubic per element), so
    only rounding separates them."""
    cf = lvsim.open_coefficients(coefficients)
    x = cf.x.values
    k = int(np.searchsorted(x, 80.0, side="right") - 1)
    h = x[k + 1] - x[k]
    u = (80.0 - x[k]) / h
    for i in (1, 2, 3):
        Y, Yp = cf[f"Y_{i}"].values, cf[f"Yp_{i}"].values
        y0, y1, d0, d1 = Y[:, k], Y[:, k + 1], Yp[:, k], Yp[:, k + 1]
        val = (2 * u**3 - 3 * u**2 + 1) * y0 + (u**3 - 2 * u**2 + u) * h * d0 + (-2 * u**3 + 3 * u**2) * y1 \
            + (u**3 - u**2) * h * d1
        slope = ((6 * u**2 - 6 * u) * y0 + (-6 * u**2 + 6 * u) * y1) / h + (3 * u**2 - 4 * u + 1) * d0 \
            + (3 * u**2 - 2 * u) * d1
        np.testing.assert_allclose(val, cf[f"Y_a_{i}"].values, rtol=0, atol=1e-12)
        np.testing.assert_allclose(slope, cf[f"Yp_a_{i}"].values, rtol=0, atol=1e-12 / h)


def test_other_file_kinds(compare_file, wind_file, cvode_run, coefficients):
    assert lvsim.kind(cvode_run) == "run" and lvsim.kind(coefficients) == "coefficients"
    assert lvsim.kind(compare_file) == "compare" and lvsim.kind(wind_file) == "wind"
    c = lvsim.open_compare(compare_file)
    assert "beta" in c["variables"].index and c["variables"].loc["beta", "units"] == "rad"
    w = lvsim.open_wind(wind_file)
    assert w["profile"].speed.attrs["units"] == "m/s" and "alpha_w" in w


# ---- bad input: one line naming the file, never h5py internals ----

def _one_line(excinfo, path):
    msg = str(excinfo.value)
    assert "\n" not in msg and str(path) in msg, msg
    e = excinfo.value  # no chained h5py exception in the traceback
    assert e.__cause__ is None and (e.__context__ is None or e.__suppress_context__)
    return msg


def test_open_run_on_a_coefficient_file(coefficients):
    with pytest.raises(lvsim.LvsimFileError) as e:
        lvsim.open_run(coefficients)
    assert "coefficients file, not a run file" in _one_line(e, coefficients)


def test_open_coefficients_on_a_run_file(cvode_run):
    with pytest.raises(lvsim.LvsimFileError) as e:
        lvsim.open_coefficients(cvode_run)
    assert "run file, not a coefficients file" in _one_line(e, cvode_run)


def test_truncated_file(cvode_run, tmp_path):
    bad = tmp_path / "truncated.h5"
    bad.write_bytes(cvode_run.read_bytes()[:5000])
    with pytest.raises(lvsim.LvsimFileError) as e:
        lvsim.open_run(bad)
    assert "not a readable HDF5 file" in _one_line(e, bad)


def test_missing_and_foreign_files(tmp_path):
    with pytest.raises(lvsim.LvsimFileError) as e:
        lvsim.open_run(tmp_path / "nope.h5")
    assert "no such file" in _one_line(e, tmp_path / "nope.h5")
    other = tmp_path / "other.h5"
    with h5py.File(other, "w") as f:
        f["x"] = [1.0]
    with pytest.raises(lvsim.LvsimFileError) as e:
        lvsim.events(other)
    assert "not a run file written by lvsim" in _one_line(e, other)


def test_failed_run(failed_run):
    with pytest.raises(lvsim.RunFailedError) as e:
        lvsim.open_run(failed_run)
    msg = _one_line(e, failed_run)
    assert "run failed" in msg and "CV_TOO_MUCH_WORK" in msg
    ds = lvsim.open_run(failed_run, allow_failed=True)
    assert ds.attrs["status"] == "failed" and ds.time.size >= 1
    assert ds.time.values[-1] <= ds.attrs["failure_time"]
    assert lvsim.solver_stats(failed_run)["steps"] > 0  # statistics stay readable


def test_open_trim(trim_file):
    tr = lvsim.open_trim(trim_file)
    assert tr["phi"].dims == ("time",) and tr["phi"].attrs["units"] == "rad"
    assert (tr["kinsol_flag"].values >= 0).all() and tr.attrs["trim_kind"] in ("drift", "full")
    assert lvsim.kind(trim_file) == "trim"
    with pytest.raises(lvsim.LvsimFileError, match="is a trim file, not a run file"):
        lvsim.open_run(trim_file)
