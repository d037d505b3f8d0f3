"""A seeded sample of the URDF fuzzer (urdf_fuzz.py) in a child process: no
crash, no hang, no unlabelled error, no accepted robot whose dynamics are not
finite or whose mass matrix is not positive definite."""

from fuzz_support import run_fuzzer


def test_fuzzed_urdfs_never_crash_or_mislead():
    summary = run_fuzzer("urdf_fuzz.py", seed=3, count=3000)
    # The sample reaches both the import's rejections and accepted robots.
    assert summary["outcomes"].get("rejected", 0) > 1000 and summary["outcomes"].get("ok", 0) > 300, summary
