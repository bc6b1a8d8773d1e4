"""docs/hdf5-schema.md names every group, dataset and root attribute lvsim writes: the datasets of
real files of each kind are listed and each must be named in its group's section of the document
(a backticked name, where <...> stands for any index or name)."""
import pathlib
import re

import h5py
import pytest

from conftest import SRC

DOC = (SRC / "docs" / "hdf5-schema.md").read_text()

# File kind -> the title of its section ("## <title>").
KINDS = {"run": "Run file", "coefficients": "Data Program file", "compare": "Comparison file",
         "wind": "Wind file"}


def _sections(text, level):
    """{heading: body} for the headings of one level ("##" or "###")."""
    parts = re.split(rf"^{level} (.+)$", text, flags=re.M)
    return {parts[i].strip(): parts[i + 1] for i in range(1, len(parts) - 1, 2)}


def _names(body):
    """Backticked names of a section as regexes (<...> stands for any index, name or nothing)."""
    out = []
    for tok in re.findall(r"`([^`\s]+)`", body):
        parts = re.split(r"<[^>]+>", tok)
        out.append(re.compile("^" + "[A-Za-z0-9_.]*".join(map(re.escape, parts)) + "$"))
    return out


def _schema(kind):
    part = _sections(DOC, "##")[KINDS[kind]]
    groups, root = {}, None
    for heading, body in _sections(part, "###").items():
        if heading.startswith("Root attributes"):
            root = _names(body)
        for g in re.findall(r"`/([A-Za-z0-9_]+)`", heading):
            groups[g] = _names(body)
    return groups, root


def _undocumented(path, kind):
    groups, root = _schema(kind)
    missing = []
    with h5py.File(path, "r") as f:
        missing += [f"/ attribute {a}" for a in f.attrs if not any(p.match(a) for p in root)]
        for g in f:
            if isinstance(f[g], h5py.Dataset):  # root datasets (input_text<_n>) are named with the root attributes
                if not any(p.match(g) for p in root):
                    missing.append(f"/{g} (root dataset)")
                continue
            if g not in groups:
                missing.append(f"/{g} (group)")
                continue
            missing += [f"/{g}/{d}" for d in f[g] if not any(p.match(d) for p in groups[g])]
    return missing


@pytest.mark.parametrize("fixture,kind", [
    ("cvode_run", "run"), ("rkg_run", "run"), ("stop_run", "run"), ("failed_run", "run"),
    ("coefficients", "coefficients"), ("compare_file", "compare"), ("wind_file", "wind"),
    ("measured_wind_file", "wind")])
def test_schema_names_every_dataset(request, fixture, kind):
    path = request.getfixturevalue(fixture)
    assert _undocumented(path, kind) == [], f"{pathlib.Path(path).name}: not in docs/hdf5-schema.md"


def test_the_check_can_fail(cvode_run, tmp_path):
    """A dataset the document does not name is reported."""
    extra = tmp_path / "extra.h5"
    extra.write_bytes(pathlib.Path(cvode_run).read_bytes())
    with h5py.File(extra, "a") as f:
        f["trajectory/not_in_the_schema"] = [1.0]
        f.create_group("no_such_group")
    assert set(_undocumented(extra, "run")) == {"/trajectory/not_in_the_schema", "/no_such_group (group)"}
