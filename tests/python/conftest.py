"""Fixtures: real files written by the lvsim binary into one temporary directory per session.

The binary comes from --lvsim or $LVSIM_BINARY (tests/cli/check_python_reader.sh passes it); the
package from the source tree's python/ directory. Every case is the small synthetic vehicle over a
few seconds, so the whole module runs in seconds.
"""
import os
import pathlib
import shutil
import subprocess
import sys

import pytest

SRC = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(SRC / "python"))

DATA = SRC / "tests" / "data"

# The small test case with the filter constants of tests/data/case_small.toml; {extra} adds keys.
CASE = """vehicle = "vehicle_small.toml"
t0 = 0.0
t_final = {t_final}

[control]
option = 1
notch = "A"

[control.filters]
zeta1 = 0.2
omega1 = {{ value = 60.0, units = "rad/s" }}
zeta2 = 0.7
omega2 = {{ value = 60.0, units = "rad/s" }}
zeta3 = 0.7
omega3 = {{ value = 50.0, units = "rad/s" }}
omega_r1 = {{ value = 100.0, units = "rad/s" }}
omega_r2 = {{ value = 50.0, units = "rad/s" }}
omega_a = {{ value = 8.0, units = "Hz" }}

[control.gains]
form = "steps"
switch_times = [1.0]
a0 = [0.9, 0.45]
a1 = [0.69, 0.44]

{extra}

[solver]
kind = "cvode"
rtol = 1e-6
atol = 1e-10

[output]
dt_out = 0.01
{output}
"""


def pytest_addoption(parser):
    parser.addoption("--lvsim", default=os.environ.get("LVSIM_BINARY", str(SRC / "build" / "lvsim")),
                     help="the lvsim binary")


class Lvsim:
    def __init__(self, binary, work):
        self.binary, self.work = binary, work

    def __call__(self, *args, check=True):
        r = subprocess.run([self.binary, *map(str, args)], capture_output=True, text=True, timeout=120)
        if check and r.returncode != 0:
            raise AssertionError(f"lvsim {' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}")
        return r

    def case(self, name, extra="", t_final=2.0, files=(), output=""):
        """A case file in its own directory with the vehicle and `files` copied beside it."""
        d = self.work / name
        d.mkdir()
        shutil.copy(DATA / "vehicle_small.toml", d)
        for f in files:
            shutil.copy(f, d)
        p = d / "case.toml"
        p.write_text(CASE.format(t_final=t_final, extra=extra, output=output))
        return p


@pytest.fixture(scope="session")
def run_lvsim(tmp_path_factory, pytestconfig):
    binary = pytestconfig.getoption("--lvsim")
    if not os.access(binary, os.X_OK):
        pytest.fail(f"{binary}: the lvsim binary is not built (pass --lvsim or set LVSIM_BINARY)")
    return Lvsim(binary, tmp_path_factory.mktemp("lvsim"))


@pytest.fixture(scope="session")
def cvode_run(run_lvsim):
    """CVODE with every optional group: internal steps sampled, Jacobian eigenvalues."""
    case = run_lvsim.case("cvode", "[wind]\nkind = \"none\"\n\n[initial]\nphi = 0.001",
                          output="sample_steps = true\neigen_dt = 0.5")
    out = run_lvsim.work / "cvode.h5"
    run_lvsim("run", case, "-o", out, "-q")
    return out


@pytest.fixture(scope="session")
def rkg_run(run_lvsim):
    case = run_lvsim.case("rkg", "[wind]\nkind = \"none\"\n\n[initial]\nphi = 0.001")
    out = run_lvsim.work / "rkg.h5"
    run_lvsim("run", case, "-o", out, "--solver", "rkg", "--dt", "0.001", "-q")
    return out


@pytest.fixture(scope="session")
def stop_run(run_lvsim):
    """A run that drives the gimbal onto its stop and off again (stick and release events)."""
    case = run_lvsim.case("stops", "[wind]\nkind = \"none\"\n\n[initial]\nphi = 0.2")
    out = run_lvsim.work / "stops.h5"
    run_lvsim("run", case, "-o", out, "-q")
    return out


@pytest.fixture(scope="session")
def failed_run(run_lvsim):
    out = run_lvsim.work / "failed.h5"
    r = run_lvsim("run", DATA / "case_fail.toml", "-o", out, "-q", check=False)
    assert r.returncode == 3, r.stderr
    return out


@pytest.fixture(scope="session")
def coefficients(run_lvsim):
    out = run_lvsim.work / "coeffs.h5"
    run_lvsim("data", DATA / "vehicle_small.toml", "-o", out, "-q")
    return out


@pytest.fixture(scope="session")
def compare_file(run_lvsim, rkg_run, cvode_run):
    out = run_lvsim.work / "compare.h5"
    run_lvsim("compare", rkg_run, cvode_run, "--h5", out, "-q")
    return out


@pytest.fixture(scope="session")
def measured_wind_file(run_lvsim):
    out = run_lvsim.work / "wind_measured.h5"
    run_lvsim("wind", "--profile", SRC / "configs" / "wind" / "example_measured_synthetic.csv", "--azimuth", "72",
              "--vehicle", DATA / "vehicle_small.toml", "--h5", out, "-q")
    return out


@pytest.fixture(scope="session")
def wind_file(run_lvsim):
    out = run_lvsim.work / "wind.h5"
    run_lvsim("wind", "--profile", SRC / "configs" / "wind" / "msfc_synthetic_placeholder.toml", "--vehicle",
          DATA / "vehicle_small.toml", "--h5", out, "-q")
    return out


@pytest.fixture(scope="session")
def trim_file(run_lvsim):
    out = run_lvsim.work / "trim.h5"
    run_lvsim("trim", DATA / "case_small_trim.toml", "-o", out, "-q")
    return out
