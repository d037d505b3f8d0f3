"""Campaign throughput: captures per minute on the local pool, the campaign
machinery's own cost against the cases' run time, and a Dask LocalCluster
against the local pool.

Rounds are interleaved and the best of each is kept (the machine is shared);
the CPU-time rounds run before the Dask cluster is started, the wall-time rounds
(pool and Dask) with it:

- bare cases (CPU time of this process): the loop a user would write with the
  sampled values in hand, each case's scenario read with its values as overrides
  (`parse_scenario`: the case's own model) and run (`run_scenario`): the reference;
- bare runs alone, the scenarios read beforehand: what reading them costs;
- bare runs at the scenario's own tolerances instead of the campaign's (rtol,
  atol in [campaign]): what those tolerances save;
- serial campaign: `run_campaign(workers=1)` on the same cases (CPU time): its
  excess over the reference is the machinery's overhead (sampling, metrics,
  journal, table). That is the difference of two CPU times taken minutes apart
  on a shared machine, so the overhead is also measured within each serial run:
  the CPU time of the whole run against that of its cases' own calls (reading the
  case's scenario and running it, timed around each call); the median over the
  rounds is printed;
- local pool and Dask `LocalCluster` with as many worker processes as cores
  (wall time; captures per minute are counted on the pool).

    python bench/bench_campaign.py [--cases 200] [--rounds 3]
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import os
import shutil
import statistics
import tempfile
import time
from pathlib import Path

from postcapture import _core, campaign


def timed(f, clock):
    start = clock()
    f()
    return clock() - start


@contextlib.contextmanager
def cases_cpu(inside: list):
    """Adds to inside[0] the CPU time of this thread spent in the cases' own calls
    (reading a case's scenario, running it) while the block runs."""
    def timed_call(f):
        def call(*args, **kwargs):
            start = time.thread_time()
            try:
                return f(*args, **kwargs)
            finally:
                inside[0] += time.thread_time() - start
        return call
    originals = {name: getattr(_core, name) for name in ("parse_scenario", "run_scenario")}
    for name, f in originals.items():
        setattr(_core, name, timed_call(f))
    try:
        yield
    finally:
        for name, f in originals.items():
            setattr(_core, name, f)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cases", type=int, default=200, help="cases of the scenario-1 envelope measured")
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    from dask.distributed import Client, LocalCluster

    c = campaign.load_campaign(campaign.campaign_path("envelope"))
    n = min(args.cases, c.cases)
    workers = os.cpu_count() or 1
    values = [c.values(i) for i in range(n)]
    scenarios = [(c.scenario(i, v), c.run_options(i, v)) for i, v in enumerate(values)]
    own = dataclasses.replace(c, tolerances={})
    own_scenarios = [(own.scenario(i), own.run_options(i)) for i in range(n)]
    tmp = Path(tempfile.mkdtemp())
    best = {}
    in_run = []  # per serial round: whole run's CPU over its cases' own

    def keep(name, value):
        best[name] = min(best.get(name, float("inf")), value)

    def campaign_run(folder, **kw):
        shutil.rmtree(tmp / folder, ignore_errors=True)
        campaign.run_campaign(c, tmp / folder, limit=n, progress=False, **kw)

    # This process's CPU time first, before a Dask scheduler runs in it (its
    # threads' CPU time would be counted with the serial campaign's).
    campaign_run("warm", workers=1)
    for _ in range(args.rounds):
        keep("bare", timed(lambda: [_core.run_scenario(c.scenario(i, v), **c.run_options(i, v))
                                    for i, v in enumerate(values)], time.process_time))
        keep("runs", timed(lambda: [_core.run_scenario(s, **o) for s, o in scenarios], time.process_time))
        keep("own", timed(lambda: [_core.run_scenario(s, **o) for s, o in own_scenarios], time.process_time))
        inside = [0.0]
        with cases_cpu(inside):
            serial = timed(lambda: campaign_run("serial", workers=1), time.process_time)
        keep("serial", serial)
        in_run.append(serial / inside[0])
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        campaign_run("warm", scheduler=client)  # workers import the package once
        for _ in range(args.rounds):
            keep("pool", timed(lambda: campaign_run("pool", workers=workers), time.perf_counter))
            keep("dask", timed(lambda: campaign_run("dask", scheduler=client), time.perf_counter))
    shutil.rmtree(tmp, ignore_errors=True)

    t_end = c.run.get("t_end", scenarios[0][0].t_end)
    print(f"scenario-1 envelope, {n} cases of {t_end:g} s ({workers} cores)")
    tolerances = ", ".join(f"{k.split('.')[-1]} {v:g}" for k, v in c.tolerances.items()) or "the scenario's"
    print(f"bare cases (read + run), CPU per case        {1e3 * best['bare'] / n:8.2f} ms   (tolerances: {tolerances})")
    print(f"  run_scenario alone                         {1e3 * best['runs'] / n:8.2f} ms")
    print(f"  run_scenario at the scenario's tolerances  {1e3 * best['own'] / n:8.2f} ms   "
          f"ratio {best['runs'] / best['own']:.2f}")
    print(f"serial campaign, CPU per case                {1e3 * best['serial'] / n:8.2f} ms")
    print(f"campaign machinery overhead (serial / bare)  {100 * (best['serial'] / best['bare'] - 1):8.1f} %")
    print(f"  within each serial run (median of {len(in_run)})     {100 * (statistics.median(in_run) - 1):8.1f} %   "
          f"rounds {', '.join(f'{100 * (r - 1):.1f}' for r in in_run)} %")
    print(f"local pool ({workers} processes), wall          {best['pool']:8.2f} s   "
          f"{60 * n / best['pool']:8.0f} captures/min")
    print(f"Dask LocalCluster ({workers} processes), wall   {best['dask']:8.2f} s   "
          f"ratio Dask / pool {best['dask'] / best['pool']:.2f}")


if __name__ == "__main__":
    main()
