"""Running a campaign: cases in batches, serially, on a local process pool (the
default: all cores) or on a ``dask.distributed`` cluster, with a live progress
bar, a journal of finished batches that survives Ctrl-C, and ``resume``.

Each case is a pure function of the campaign and its index (``run_case``), so
the table is the same, to the bit, however and wherever its cases ran. Finished
batches are written to ``OUT/partial/`` as they arrive; ``results.parquet`` is
written from them at the end (or when interrupted, with the cases finished), and
the journal is removed once every case is in.
"""

from __future__ import annotations

import math
import os
import shutil
import signal
import sys
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path

import pyarrow.parquet as pq
from tqdm import tqdm

from .. import _core, extras, pipeline
from . import metrics, table

RESULTS = "results.parquet"
JOURNAL = "partial"


def run_case(campaign, case: int) -> dict:
    """One case: its parameter values, status and metrics. A failure (a value the
    scenario reader refuses, an impact at a singular arm, an integration error) is
    recorded with its message; only an interrupt escapes."""
    row = {"case": case, "status": "ok", "error": "", "warnings": ""}
    try:
        values = campaign.values(case)
        row.update(values)
        scenario = campaign.scenario(case, values)
        result = _core.run_scenario(scenario, **campaign.run_options(case, values))
        if not result.complete:
            raise KeyboardInterrupt(f"case {case} interrupted")
        row.update(metrics.evaluate(result, scenario.integrator_options.atol))
        row["warnings"] = "; ".join(result.warnings)
    except (ValueError, RuntimeError, ArithmeticError) as error:  # IntegrationError is a RuntimeError
        row.update(status="failed", error=f"{type(error).__name__}: {error}")
    row["passed"] = row["status"] == "ok" and all(a.holds(row.get(a.column, math.nan)) for a in campaign.allowables)
    return row


def run_batch(campaign, cases) -> list:
    """The rows of a batch of cases (the unit of work sent to a worker)."""
    return [run_case(campaign, int(i)) for i in cases]


def _quiet_worker():
    # Ctrl-C reaches the whole process group: the main process handles it and
    # stops the pool; a worker finishes or is stopped with it.
    signal.signal(signal.SIGINT, signal.SIG_IGN)


@dataclass
class Outcome:
    """What a call of run_campaign did."""

    results: Path            # results.parquet
    cases: int               # cases in the table
    failed: int
    passed: int
    complete: bool           # every case of the campaign is in the table
    elapsed: float           # s, wall clock of this call


class _Journal:
    """Finished batches on disk: one Parquet file per batch, read back on resume."""

    def __init__(self, campaign, out: Path, resume: bool):
        self.campaign, self.dir = campaign, out / JOURNAL
        self.schema = table.schema(campaign)
        self.rows = []
        if self.dir.exists() and not resume:
            raise ValueError(f"{out} holds an unfinished campaign ({self.dir}): continue it with --resume, "
                             f"or choose another --out")
        if resume and self.dir.exists():
            for part in sorted(self.dir.glob("*.parquet")):
                t = pq.read_table(part)
                if t.schema.metadata.get(b"digest", b"").decode() != campaign.digest:
                    raise ValueError(f"--resume: {part} belongs to another campaign (its campaign or scenario text, "
                                     f"run options or held values differ from {campaign.label}'s)")
                self.rows += t.to_pylist()
        elif resume and (out / RESULTS).exists():
            t = table.read(out / RESULTS)
            if t.schema.metadata.get(b"digest", b"").decode() == campaign.digest:
                self.rows += t.to_pylist()
        self.dir.mkdir(parents=True, exist_ok=True)

    def done(self) -> set:
        return {r["case"] for r in self.rows}

    def add(self, rows) -> None:
        first, last = rows[0]["case"], rows[-1]["case"]
        table.write(table.to_table(self.campaign, rows, self.schema),
                    self.dir / f"cases-{first:09d}-{last:09d}.parquet")
        self.rows += rows

    def close(self) -> None:
        shutil.rmtree(self.dir, ignore_errors=True)


def _batches(cases: list, workers: int) -> list:
    """Batches small enough to balance the workers and to journal often, large
    enough that sending them costs little against the cases' own run time."""
    size = max(1, min(64, len(cases) // (8 * max(1, workers))))
    return [cases[i:i + size] for i in range(0, len(cases), size)]


def _serial(campaign, batches):
    for b in batches:
        yield run_batch(campaign, b)


def _pool(campaign, batches, workers):
    with ProcessPoolExecutor(max_workers=workers, initializer=_quiet_worker) as pool:
        pending = {pool.submit(run_batch, campaign, b) for b in batches}
        try:
            while pending:
                finished, pending = wait(pending, return_when=FIRST_COMPLETED)
                for f in finished:
                    yield f.result()
        finally:
            for f in pending:
                f.cancel()
            pool.shutdown(wait=False, cancel_futures=True)


def _dask(campaign, batches, scheduler):
    from dask.distributed import Client, as_completed

    client = scheduler if isinstance(scheduler, Client) else Client(scheduler)
    try:
        shared = client.scatter(campaign, broadcast=True)
        futures = client.map(run_batch, [shared] * len(batches), batches, pure=False)
        try:
            for f in as_completed(futures):
                yield f.result()
        finally:
            client.cancel(futures)
    finally:
        if client is not scheduler:
            client.close()


def run_campaign(campaign, out, workers: int | None = None, scheduler=None, resume: bool = False,
                 limit: int | None = None, progress: bool = True) -> Outcome:
    """Run the campaign's cases into ``out/results.parquet``.

    ``workers``: processes of the local pool (default: every core; 1 runs in this
    process). ``scheduler``: a ``dask.distributed`` scheduler address (or Client)
    to run on instead. ``resume``: continue an interrupted campaign in ``out``.
    ``limit``: stop after that many more cases, as an interrupt would (the
    journal is kept for a later resume). On Ctrl-C the finished cases are
    written and KeyboardInterrupt is raised again."""
    start = time.monotonic()
    if scheduler is not None:  # before the journal is made, which a failed start would leave behind
        extras.require("campaign", "campaigns on a Dask cluster", "dask.distributed")
    out = pipeline.output_folder(out)  # ValueError if it names a file
    journal = _Journal(campaign, out, resume)
    done = journal.done()
    todo = [i for i in range(campaign.cases) if i not in done]
    if limit is not None:
        todo = todo[:max(0, int(limit))]
    workers = (os.cpu_count() or 1) if workers is None else max(1, int(workers))
    batches = _batches(todo, workers)
    if scheduler is not None:
        source = _dask(campaign, batches, scheduler)
    elif workers == 1:
        source = _serial(campaign, batches)
    else:
        source = _pool(campaign, batches, workers)
    bar = tqdm(total=campaign.cases, initial=len(journal.rows), unit="case", desc=Path(campaign.label).stem,
               disable=not progress, file=sys.stderr, smoothing=0.05)
    interrupted = None
    try:
        for rows in source:
            journal.add(rows)
            bar.update(len(rows))
    except KeyboardInterrupt as stop:
        interrupted = stop
    finally:
        bar.close()
        source.close()
    complete = len(journal.done()) == campaign.cases
    results = out / RESULTS
    table.write(table.to_table(campaign, journal.rows, journal.schema), results)
    if complete:
        journal.close()
    rows = journal.rows
    outcome = Outcome(results, len(rows), sum(r["status"] != "ok" for r in rows), sum(bool(r["passed"]) for r in rows),
                      complete, time.monotonic() - start)
    if interrupted is not None:
        raise KeyboardInterrupt(f"{outcome.cases} of {campaign.cases} cases finished and written to {results}; "
                                f"--resume continues") from interrupted
    return outcome
