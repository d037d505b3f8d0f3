"""One result type: a scenario run, a simulation and a C++ RunResult all give an
xarray Dataset over ``time`` whose names, units and long names come from the
core's one table of output columns, whose values are the C++ table's bit for bit,
which round-trips through netCDF with its units and provenance, and which the
plots take. (The controlled simulations' Datasets: test_control.py.)"""

import json

import numpy as np
import pytest
import xarray as xr

import postcapture as pc
from postcapture import pipeline, plots, results


@pytest.fixture(scope="module")
def run():
    return pipeline.run("scenario1", t_end=2.0, output_rate=10.0)


def variables(ds):
    """The Dataset's time and 1-D histories in the C++ table's order."""
    return [ds[results.TIME]] + [ds[n] for n in ds.data_vars if ds[n].dims == (results.TIME,)]


def test_run_dataset_is_the_cpp_table_bit_for_bit(run):
    ds, r = run.dataset, run.result
    table = np.asarray(r.table)
    assert [v.name for v in variables(ds)] == [results.TIME, *r.columns[1:]]
    assert list(ds.dims) == [results.TIME]
    for k, (variable, (name, unit, meaning)) in enumerate(zip(variables(ds), r.fields)):
        # Bit for bit: the same doubles (array_equal would let -0.0 equal 0.0).
        assert variable.values.dtype == np.float64
        assert variable.values.tobytes() == np.ascontiguousarray(table[:, k]).tobytes(), name
        assert variable.attrs["units"] == unit == r.units[k] and variable.attrs["long_name"] == meaning != ""
    assert ds["moment_z_link1"].attrs["units"] == "N m" and ds[results.TIME].attrs["units"] == "s"
    assert ds.attrs["scenario"] == "scenario1" and json.loads(ds.attrs["integrator"])["name"] == "cvode-adams"
    assert ds.attrs["label"] == run.label and ds.attrs["provenance"] == r.provenance
    solver = json.loads(ds.attrs["solver"])
    assert solver["steps"] == r.solver.steps > 0 and solver["rhs"] == r.solver.rhs
    # A RunResult of the core, without the Python run around it, gives the same Dataset.
    bare = results.from_run_result(r)
    assert all(a.values.tobytes() == b.values.tobytes() for a, b in zip(variables(bare), variables(ds)))


def test_dataset_round_trips_through_netcdf_with_units_and_provenance(run, tmp_path):
    ds = run.dataset
    path = tmp_path / "run.nc"
    ds.to_netcdf(path, engine="scipy")
    with xr.open_dataset(path, engine="scipy") as back:
        assert list(back.data_vars) == list(ds.data_vars)
        for a, b in zip(variables(back), variables(ds)):
            assert a.values.tobytes() == b.values.tobytes(), a.name
            assert a.attrs == b.attrs, a.name
        assert back.attrs == ds.attrs
    frame = ds.to_dataframe()
    assert frame.index.name == results.TIME and frame.shape == (ds.sizes[results.TIME], len(ds.data_vars))
    assert np.array_equal(frame["pitch"].to_numpy(), ds["pitch"].values)


def test_provenance_records_the_integrator_as_the_run_used_it():
    """A run's provenance gives the integrator the core ran: the options' choice
    over the file's, and RK4's step as taken (the 0.1 s output interval in whole
    steps no longer than the 3 ms asked: 0.1 / 34 s), not as asked."""
    r = pipeline.run("scenario1", integrator="rk4", step=0.003, output_rate=10.0, t_end=0.5)
    used = json.loads(r.dataset.attrs["integrator"])
    assert used["name"] == "rk4" and used["step_s"] == pytest.approx(0.1 / 34, rel=1e-12)
    assert used["step_s"] == r.result.rk4_step
    file_default = json.loads(pipeline.run("scenario1", t_end=0.5).dataset.attrs["integrator"])
    assert file_default["name"] == "cvode-adams"


def test_columns_and_units_are_views_of_the_dataset(run):
    data, units = results.columns(run.dataset), results.units(run.dataset)
    assert list(data) == run.result.columns and list(units) == run.result.columns
    assert units == dict(zip(run.result.columns, run.result.units))
    assert np.array_equal(data["t"], run.dataset[results.TIME].values)
    assert np.shares_memory(data["pitch"], run.dataset["pitch"].values)


def test_simulation_dataset_is_the_cpp_history_table(run):
    model = run.model
    q0, v0 = np.asarray(run.result.q)[0], np.asarray(run.result.v)[0]
    ds = pc.simulate(model, q0, v0, 1.0, output_rate=4)
    assert isinstance(ds, xr.Dataset) and set(ds.dims) == {results.TIME, "q_index", "v_index"}
    fields, table = pc._core.history_table(model, ds[results.TIME].values, ds["q"].values, ds["v"].values)
    assert [v.name for v in variables(ds)] == [results.TIME, *[f[0] for f in fields[1:]]]
    for k, (variable, (name, unit, meaning)) in enumerate(zip(variables(ds), fields)):
        assert variable.values.tobytes() == np.ascontiguousarray(table[:, k]).tobytes(), name
        assert variable.attrs["units"] == unit and variable.attrs["long_name"] == meaning
    # The history columns are the run's, with the same units (no joint or torque columns).
    run_units = dict(zip(run.result.columns, run.result.units))
    assert all(run_units[f[0]] == f[1] for f in fields)
    assert not [n for n in ds.data_vars if n.startswith(("theta_", "rate_", "tau_"))]
    h = pc._core.derive_history(model, ds[results.TIME].values, ds["q"].values, ds["v"].values)
    assert np.array_equal(ds["jacobi"].values, h["jacobi"])
    assert np.array_equal(ds["tip_z_link1"].values, h["tip_deflection"][0][:, 1])
    assert ds["q"].shape == (5, model.nq) and ds["v"].attrs["units"].startswith("m/s")
    assert json.loads(ds.attrs["integrator"])["name"] == "cvode-adams" and ds.attrs["postcapture_version"] == pc.__version__
    # The same physics as the scenario run over the same second, to the integrators' accuracy.
    k = np.searchsorted(run.dataset[results.TIME].values, 1.0)
    assert ds["pitch"].values[-1] == pytest.approx(run.dataset["pitch"].values[k], abs=1e-9)


def test_plots_take_a_dataset_or_an_npz_file(run, tmp_path):
    def plotted(figures):
        """The y values of every line of every figure, by figure kind."""
        return {kind: [line.get_ydata().tolist() for ax in fig.axes for line in ax.lines]
                for kind, fig in figures.items()}

    from_dataset = plotted(plots.run_figures(run.dataset, "scenario1 from a Dataset"))
    assert from_dataset and all(from_dataset.values())
    saved = pipeline.save(run, tmp_path, "saved")
    with np.load(saved["npz"]) as npz:
        ds = results.as_dataset(npz)
        assert ds["moment_z_link1"].attrs["units"] == "N m"
        assert ds["pitch"].values.tobytes() == run.dataset["pitch"].values.tobytes()
        assert plotted(plots.run_figures(npz, "scenario1 from its NPZ")) == from_dataset
