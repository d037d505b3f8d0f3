"""One shape for time histories: an ``xarray.Dataset`` with the output time ``t``
(s) as its coordinate, one variable per history named as the CSV columns are
(``pitch``, ``theta_link1``, ``moment_z_link2``, ``jacobi``, ...), each with its
unit in ``attrs["units"]``, and the provenance in the dataset's ``attrs``.
``.to_netcdf(path)`` and ``.to_dataframe()`` follow from xarray.

``Run.dataset`` (``postcapture.run``) and ``SimulationResult.dataset``
(``postcapture.simulate``) both give it; the plots take it as they take
``Run.data``.
"""

from __future__ import annotations

import json

import numpy as np


def _attr(value):
    # netCDF attributes are strings and numbers: anything else travels as JSON.
    return value if isinstance(value, (str, int, float)) and not isinstance(value, bool) else json.dumps(value)


def dataset(columns: dict, units: dict, attrs: dict | None = None, matrices: dict | None = None) -> xr.Dataset:
    """A Dataset of 1-D histories ``columns`` (``t`` among them) with ``units`` by
    name, dataset ``attrs``, and ``matrices``: name -> (array N x k, unit) for
    histories of vectors (e.g. q and v), with a dimension of their own."""
    import xarray as xr  # here: it takes most of a second to import, and few runs need it
    t = np.asarray(columns["t"])
    variables = {name: xr.Variable("t", np.asarray(values), {"units": units[name]})
                 for name, values in columns.items() if name != "t"}
    for name, (values, unit) in (matrices or {}).items():
        variables[name] = xr.Variable(("t", f"{name}_index"), np.asarray(values), {"units": unit})
    return xr.Dataset(variables, coords={"t": ("t", t, {"units": units.get("t", "s")})},
                      attrs={k: _attr(v) for k, v in (attrs or {}).items()})
