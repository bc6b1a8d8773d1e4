"""Readers of the HDF5 files lvsim writes (docs/python.md).

    import lvsim
    tr = lvsim.open_run("run.h5", unique_times=True)    # xarray Dataset, states by name
    ev = lvsim.events("run.h5")                          # pandas DataFrame
    cfg = lvsim.config("run.h5")                         # the resolved case, typed
    st = lvsim.solver_stats("run.h5")                    # totals, per segment, per step
    cf = lvsim.open_coefficients("coeffs.h5")            # the Data Program's tables
    tr = lvsim.open_trim("trim.h5")                      # trimmed states vs flight time
    ln = lvsim.open_linear("lin.h5")                     # modes, L(jw), margins vs time
    sd = lvsim.open_study("DIR/study.h5")                # {group: Dataset} of a study
    lvsim.compare("a.h5", "b.h5")                        # the metrics of `lvsim compare`

Bad input is one LvsimFileError line naming the file (RunFailedError for a failed run).
"""
from ._h5 import LvsimFileError, RunFailedError, python_name
from .coefficients import open_coefficients
from .compare import compare, interpolate, open_compare
from .run import (SolverStats, StoredInput, config, events, extract_inputs, inputs, open_run, provenance,
                  solver_stats, unique_time_index)
from .linear import open_linear
from .study import open_study
from .trim import open_trim
from .wind import open_wind
from ._h5 import file_kind as _file_kind, open_h5 as _open_h5


def kind(path) -> str:
    """The kind of an lvsim file: "run", "coefficients", ... or "unknown"."""
    with _open_h5(path) as f:
        return _file_kind(f)


__all__ = ["LvsimFileError", "RunFailedError", "SolverStats", "StoredInput", "compare", "config", "events",
           "extract_inputs", "inputs", "interpolate", "kind", "open_coefficients", "open_compare", "open_linear", "open_run", "open_study", "open_trim", "open_wind", "provenance",
           "python_name", "solver_stats", "unique_time_index"]
