"""One result shape: a scenario run and a simulation both give an xarray Dataset
with the CSV's names and units and the provenance, which round-trips through
netCDF and feeds the plots."""

import json

import numpy as np
import pytest
import xarray as xr

import postcapture as pc
from postcapture import pipeline, plots


@pytest.fixture(scope="module")
def run():
    return pipeline.run("scenario1", t_end=2.0, output_rate=10.0)


def test_run_dataset_holds_every_column_with_its_unit(run, tmp_path):
    ds = run.dataset
    assert list(ds.data_vars) == [c for c in run.data if c != "t"]
    for name, values in run.data.items():
        assert np.array_equal(ds[name].values, values), name
        assert ds[name].attrs["units"] == run.units[name]
    assert ds["t"].attrs["units"] == "s" and ds["moment_z_link1"].attrs["units"] == "N m"
    assert ds.attrs["scenario"] == "scenario1" and json.loads(ds.attrs["integrator"])["method"] == "cvode-adams"
    frame = ds.to_dataframe()
    assert frame.shape == (run.data["t"].size, len(run.data) - 1)
    path = tmp_path / "run.nc"
    ds.to_netcdf(path, engine="scipy")
    back = xr.open_dataset(path, engine="scipy")
    assert np.array_equal(back["theta_link2"].values, ds["theta_link2"].values)
    assert back.attrs["scenario_sha256"] == ds.attrs["scenario_sha256"]


def test_simulation_dataset_matches_its_result(run):
    model = run.model
    q0, v0 = np.asarray(run.result.q)[0], np.asarray(run.result.v)[0]
    r = pc.simulate(model, q0, v0, 1.0, dt_out=0.25)
    ds = r.dataset
    assert np.array_equal(ds["jacobi"].values, r.jacobi) and ds["jacobi"].attrs["units"] == "J"
    assert np.array_equal(ds["tip_z_link1"].values, r.tip_deflection["link1"][:, 1])
    assert ds["q"].shape == r.q.shape and ds["v"].shape == r.v.shape
    # The same physics as the scenario run over the same second, to the integrators' accuracy.
    k = np.searchsorted(run.data["t"], 1.0)
    assert ds["pitch"].values[-1] == pytest.approx(run.data["pitch"][k], abs=1e-9)


def test_plots_take_a_dataset(run, tmp_path):
    paths = plots.run_figures(run.dataset, tmp_path, "ds", "scenario1 from a Dataset")
    assert paths and all(p.stat().st_size > 1000 for p in paths)
