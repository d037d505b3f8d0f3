"""A seeded sample of the scenario-file fuzzer (scenario_fuzz.py) in a child
process: no crash, no hang, no unlabelled error, no run that gains energy.
``make fuzz`` runs many more cases."""

from fuzz_support import run_fuzzer


def test_fuzzed_scenarios_never_crash_hang_or_mislead():
    summary = run_fuzzer("scenario_fuzz.py", seed=11, count=1500)
    # The sample reaches both the reader's rejections and whole runs.
    assert summary["outcomes"].get("rejected", 0) > 500 and summary["outcomes"].get("ok", 0) > 100, summary
