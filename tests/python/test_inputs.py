"""A run file alone reruns the run: every input it read (case, vehicle, the vehicle's table CSV,
wind profile TOML or measured CSV, aero table CSV) is stored with its SHA-256, extracted into an
empty directory, run again with the originals deleted: bitwise-identical results."""
import hashlib
import shutil

import h5py
import numpy as np
import pytest

import lvsim
from conftest import DATA, SRC

AERO_CSV = "# test table: C_N linear in alpha, x_cp fixed\nt,alpha_deg,C_N,x_cp\n" + "".join(
    f"{t},{a},{0.05 * a},{60.0}\n" for t in (0, 100) for a in (0, 5, 10, 20))

CASES = {
    # synthetic profile (TOML, placeholder-flagged) triggered at max q*alpha, and an aero table CSV
    "synthetic": ('[wind]\nkind = "synthetic"\nprofile = "wind/profile.toml"\n\n'
                  '[aero]\nnonlinear = true\ntable = "aero/aero.csv"\n\n[initial]\nphi = 0.001',
                  {"wind/profile.toml": SRC / "configs" / "wind" / "msfc_synthetic_placeholder.toml"}),
    # measured profile (CSV)
    "measured": ('[wind]\nkind = "measured"\nprofile = "wind/measured.csv"\nazimuth_deg = 72.0\n\n'
                 '[initial]\nphi = 0.001',
                 {"wind/measured.csv": SRC / "configs" / "wind" / "example_measured_synthetic.csv"}),
}


# The thrust table of the test vehicle as a CSV next to it (a vehicle table read from a file).
THRUST_INLINE = 'F = { units = "MN", t = [0, 100], value = [34.0, 40.0], '
THRUST_CSV = 'F = { units = "MN", file = "tables/thrust.csv", time_column = "t", column = "F", '


def _write_case(root, name):
    extra, files = CASES[name]
    root.mkdir()
    vehicle = (DATA / "vehicle_small.toml").read_text()
    assert THRUST_INLINE in vehicle
    (root / "vehicle_small.toml").write_text(vehicle.replace(THRUST_INLINE, THRUST_CSV))
    (root / "tables").mkdir()
    (root / "tables" / "thrust.csv").write_text("# thrust of the test vehicle\nt,F\n0,34.0\n100,40.0\n")
    for rel, src in files.items():
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(src, root / rel)
    if "aero/aero.csv" in extra:
        (root / "aero").mkdir()
        (root / "aero" / "aero.csv").write_text(AERO_CSV)
    case = root / "case.toml"
    from conftest import CASE
    case.write_text(CASE.format(t_final=1.0, extra=extra, output=""))
    return case, ["case.toml", "vehicle_small.toml", "tables/thrust.csv", *files] + (
        ["aero/aero.csv"] if "aero" in extra else [])


def _datasets(path):
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and name.split("/")[0] in ("trajectory", "events", "steps"):
                out[name] = obj[()].tobytes()
        f.visititems(visit)
    return out


@pytest.mark.parametrize("name", sorted(CASES))
def test_extract_and_rerun_is_bitwise_identical(run_lvsim, tmp_path, name):
    case, expected = _write_case(tmp_path / "in", name)
    first = tmp_path / "first.h5"
    run_lvsim("run", case, "-o", first, "-q")
    stored = lvsim.inputs(first)
    assert [s.relpath for s in stored] == expected
    for s in stored:  # the stored text and hash are the file's
        assert s.sha256 == hashlib.sha256((tmp_path / "in" / s.relpath).read_bytes()).hexdigest()
    shutil.rmtree(tmp_path / "in")
    (tmp_path / "out").mkdir()
    again = lvsim.extract_inputs(first, tmp_path / "out")
    second = tmp_path / "second.h5"
    run_lvsim("run", again, "-o", second, "-q")
    a, b = _datasets(first), _datasets(second)
    assert a.keys() == b.keys() and len(a) > 50
    assert [k for k in a if a[k] != b[k]] == []


def test_resolved_trigger_and_placeholders(run_lvsim, tmp_path):
    case, _ = _write_case(tmp_path / "in", "synthetic")
    out = tmp_path / "run.h5"
    r = run_lvsim("run", case, "-o", out)
    warnings = [line for line in r.stderr.splitlines() if "WARNING" in line]
    assert len(warnings) == 1 and "placeholder" in warnings[0] and "wind profile" in warnings[0], r.stderr
    c = lvsim.config(out)
    assert np.isfinite(c["wind.t_ref_resolved"]) and np.isfinite(c["wind.h_ref_resolved"])
    assert c["wind.h_ref_resolved"] > 0
    p = lvsim.provenance(out)["placeholders"].splitlines()
    assert any(line.startswith("wind profile") for line in p) and any(line.startswith("vehicle ") for line in p)
    assert run_lvsim("run", case, "-o", out, "-q").stderr == ""  # -q: no warning


def test_applied_gains_are_outputs(run_lvsim, cvode_run):
    """The step schedule of the test case (a0 0.9 -> 0.45, a1 0.69 -> 0.44 at t = 1 s; K_N = 1,
    g2 = g3 = g4 = 0, no integrator so a2 = 0) as the run applied it, the pre-switch sample at 1 s
    still on the old piece."""
    ds = lvsim.open_run(cvode_run)
    t = ds.time.values
    before, after = t < 1.0, t > 1.0
    assert (ds.a0.values[before] == 0.9).all() and (ds.a0.values[after] == 0.45).all()
    assert (ds.a1.values[before] == 0.69).all() and (ds.a1.values[after] == 0.44).all()
    for g in ("a2", "g2", "g3", "g4"):
        assert (ds[g].values == 0).all(), g
    assert (ds.K_N.values == 1).all()
    assert ds.a1.attrs["units"] == "s" and ds.g4.attrs["units"] == "rad s/m"
