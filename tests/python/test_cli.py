"""The command-line additions: --list-states, unknown [initial] names, -q / -v."""
import lvsim


def test_list_states_matches_the_run_file(run_lvsim, cvode_run):
    case = run_lvsim.work / "cvode" / "case.toml"
    r = run_lvsim("run", case, "--list-states")
    rows = [line.split("  ") for line in r.stdout.splitlines()]
    states = [name for kind, name, _ in rows if kind == "state"]
    outputs = [name for kind, name, _ in rows if kind == "output"]
    ds = lvsim.open_run(cvode_run, python_names=False)
    assert states == list(ds.state.values)
    assert {"alpha", "a0", "g4", "beta_ddot_free"} <= set(outputs)
    assert all(n in ds for n in outputs)
    units = {name: u for kind, name, u in rows}
    assert units["phi"] == "rad" and units["a1"] == "s"


def test_unknown_initial_name_lists_the_states(run_lvsim):
    case = run_lvsim.case("bad_initial", "[wind]\nkind = \"none\"\n\n[initial]\nphii = 0.001")
    r = run_lvsim("run", case, "-o", run_lvsim.work / "never.h5", check=False)
    assert r.returncode == 2
    lines = r.stderr.splitlines()
    assert len(lines) == 1 and "initial.phii" in lines[0] and "states: beta Y phi" in lines[0], r.stderr
    assert not (run_lvsim.work / "never.h5").exists()


def test_quiet_and_verbose(run_lvsim, cvode_run, tmp_path):
    case = run_lvsim.work / "cvode" / "case.toml"
    quiet = run_lvsim("-q", "run", case, "-o", tmp_path / "q.h5")
    assert quiet.stdout == "" and quiet.stderr == ""
    normal = run_lvsim("run", case, "-o", tmp_path / "n.h5")
    assert normal.stdout.startswith("lvsim run: cvode-bdf") and normal.stderr.count("\n") == 1  # the warning
    verbose = run_lvsim("run", case, "-o", tmp_path / "v.h5", "-v")
    n = len(lvsim.provenance(tmp_path / "v.h5")["placeholders"].splitlines())
    assert n > 0 and verbose.stderr.count("placeholder: vehicle") == n
    assert run_lvsim("data", run_lvsim.work / "cvode" / "vehicle_small.toml", "-o", tmp_path / "d.h5",
                     "-q").stdout == ""
    both = run_lvsim("run", case, "-o", tmp_path / "x.h5", "-q", "-v", check=False)
    assert both.returncode != 0 and "excludes" in both.stderr
