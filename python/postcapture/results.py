"""The one result type for time histories: an ``xarray.Dataset``.

Its dimension ``time`` holds the output times (s, from the start; from the
capture in a scenario run). Each history is a data variable named as the CSV
column is (``pitch``, ``theta_link1``, ``tip_z_link2``, ``moment_z_link1``,
``jacobi``, ...), with ``attrs["units"]`` and ``attrs["long_name"]`` from the C++
core's one table of output columns (``RunResult.fields``,
``_core.history_table``); the provenance (package version, commit, scenario,
integrator, date, ...) is in the Dataset's ``attrs``, as strings and numbers
(nested values as JSON text) so that ``.to_netcdf(path)`` keeps it.
``.to_dataframe()`` gives a table indexed by time.

Where they come from: ``postcapture.simulate``, ``simulate_closed_loop`` and
``simulate_with_controller`` return one (with ``q`` and ``v`` as ``(time,
q_index)`` and ``(time, v_index)`` variables; the last also the control ticks
and the force held from each), ``postcapture.run`` gives one as ``Run.dataset``
(a ``Run`` holds it beside the C++ ``RunResult``), and :func:`from_run_result`
makes one of a C++ ``RunResult`` (``_core.run_scenario``). The plots and the
report read them.
:func:`columns` gives the histories back as numpy arrays by CSV column (``t``
for the times), as a run's NPZ file holds them.
"""

from __future__ import annotations

import json
import numpy as np

TIME = "time"   # the Dataset's dimension and coordinate: the CSV's column "t"
CSV_TIME = "t"


def _attr(value):
    # netCDF attributes are strings and numbers: anything else travels as JSON.
    return value if isinstance(value, (str, int, float)) and not isinstance(value, bool) else json.dumps(value)


def from_table(fields, table, attrs: dict | None = None, matrices: dict | None = None):
    """A Dataset of the columns of ``table`` (one row per output time), named by
    ``fields``: (name, unit, long name) per column, the first the time ``t``.
    ``attrs``: the Dataset's attributes; ``matrices``: name -> (array N x k, unit,
    long name) for histories of vectors (q and v), each with a dimension
    ``<name>_index`` of its own. The values are the table's, bit for bit."""
    import xarray as xr  # here: it takes most of a second to import
    table = np.asfortranarray(table, dtype=float)  # one copy; every column contiguous
    fields = list(fields)
    if table.ndim != 2 or table.shape[1] != len(fields) or fields[0][0] != CSV_TIME:
        raise ValueError(f"expected a table of {len(fields)} columns, the first the time t; got shape {table.shape}")
    (_, time_unit, time_name), rest = fields[0], fields[1:]
    # (dims, values, attrs) tuples: the Dataset makes each Variable once (about an
    # eighth faster than passing Variables made here, the same Dataset).
    variables = {name: (TIME, table[:, k], {"units": unit, "long_name": long_name})
                 for k, (name, unit, long_name) in enumerate(rest, 1)}
    for name, (values, unit, long_name) in (matrices or {}).items():
        variables[name] = ((TIME, f"{name}_index"), np.asarray(values), {"units": unit, "long_name": long_name})
    time = (TIME, table[:, 0], {"units": time_unit, "long_name": time_name})
    return xr.Dataset(variables, coords={TIME: time}, attrs={k: _attr(v) for k, v in (attrs or {}).items()})


def from_run_result(result, attrs: dict | None = None, table=None):
    """The Dataset of a C++ ``RunResult`` (``_core.run_scenario``): its CSV
    columns (``table``: the rows of them to take, e.g. those a streamed run kept;
    default ``result.table``), with the CSV's provenance line as
    ``attrs["provenance"]`` and what the integration took as ``attrs["solver"]``
    (``solver_counts``) beside ``attrs``. ``postcapture.run`` adds the
    scenario's provenance and the run's label (``Run.dataset``)."""
    return from_table(result.fields, result.table if table is None else table,
                      {"provenance": result.provenance, "solver": solver_counts(result.solver), **(attrs or {})})


SOLVER_COUNTS = ("steps", "rhs", "rhs_jacobian", "jacobians", "jacobian_passes", "newton_iterations",
                 "convergence_failures", "error_test_failures")


def solver_counts(stats) -> dict:
    """A ``_core.SolverStats`` as a dict of its counts (SOLVER_COUNTS): steps,
    right-hand sides (forward dynamics), those of difference-quotient Jacobians,
    Jacobian evaluations and their dynamics passes, Newton iterations and
    convergence failures, error-test failures."""
    return {name: int(getattr(stats, name)) for name in SOLVER_COUNTS}


def _histories(ds):
    return [name for name, v in ds.data_vars.items() if v.dims == (TIME,)]


def columns(ds) -> dict:
    """The 1-D histories of a Dataset as numpy arrays by CSV column name, the
    times as ``t`` first (the NPZ file's layout; views of the Dataset's values)."""
    return {CSV_TIME: ds[TIME].values, **{name: ds[name].values for name in _histories(ds)}}


def units(ds) -> dict:
    """Unit of each of :func:`columns` (``t`` in s)."""
    return {CSV_TIME: ds[TIME].attrs.get("units", "s"),
            **{name: ds[name].attrs.get("units", "") for name in _histories(ds)}}


def as_dataset(data):
    """``data`` as a Dataset: a Dataset as it is, or a mapping of CSV columns
    (``t`` among them), e.g. a run's NPZ file read by ``numpy.load``, whose
    ``meta`` entry gives the units (0-d entries are not histories and are left
    out). The plots take either through this."""
    if hasattr(data, "data_vars"):
        return data  # an xarray.Dataset (isinstance would import xarray for nothing)
    meta = json.loads(str(data["meta"])) if "meta" in data else {}
    known = meta.get("units", {})
    names = [CSV_TIME] + [n for n in data if n != CSV_TIME and np.ndim(data[n]) == 1]
    fields = [(n, known.get(n, "s" if n == CSV_TIME else ""), n) for n in names]
    return from_table(fields, np.column_stack([np.asarray(data[n], dtype=float) for n in names]))
