"""Build and run bench_dynamics.cpp against the core library and Pinocchio's headers,
then time the Python binding's pc.forward_dynamics against the C++ call
(bench_binding.cpp, loaded into this process), their windows interleaved.

Usage: python bench/bench_dynamics.py   (after `make build`; needs the `pin` wheel)
"""

import ctypes
import os
import pathlib
import subprocess
import sys
import sysconfig

root = pathlib.Path(__file__).resolve().parent.parent
prefix = pathlib.Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix"
library = root / "build" / ("cpp" if len(sys.argv) > 1 and sys.argv[1] == "--cpp-build" else "py") / "libpostcapture_core.a"
if not library.exists():
    sys.exit(f"{library.relative_to(root)} not found: run `make build` first")
if not (prefix / "include" / "pinocchio").exists():
    sys.exit("Pinocchio headers not found: pip install pin")
source = root / "bench" / "bench_dynamics.cpp"
obj = root / "build" / "bench_dynamics.o"
exe = root / "build" / "bench_dynamics"
inputs = [source, *(root / "cpp" / "include" / "postcapture").glob("*.hpp")]
if not obj.exists() or obj.stat().st_mtime < max(p.stat().st_mtime for p in inputs):
    # Pinocchio's headers need these (its CMake config sets them for its users).
    print("compiling the benchmark against Pinocchio (a few minutes, once) ...", flush=True)
    subprocess.run([
        "g++", "-O3", "-DNDEBUG", "-std=c++17", "-w", "-c", str(source), "-o", str(obj),
        f"-I{root / 'cpp' / 'include'}", "-I/usr/include/eigen3", f"-I{prefix / 'include'}",
        "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", "-DBOOST_MPL_LIMIT_LIST_SIZE=30", "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
    ], check=True)
subprocess.run([
    "g++", str(obj), str(library), f"-L{prefix / 'lib'}", f"-Wl,-rpath,{prefix / 'lib'}",
    "-lpinocchio_default", "-lsundials_cvode", "-lsundials_nvecserial", "-o", str(exe),
], check=True)
subprocess.run([str(exe)], check=True)

# The C++ side as a shared library with its own copy of the core (its symbols kept
# local, so that they cannot interpose on the extension module's).
binding_lib = root / "build" / "bench_binding.so"
subprocess.run([
    "g++", "-O3", "-DNDEBUG", "-std=c++17", "-shared", "-fPIC", str(root / "bench" / "bench_binding.cpp"),
    f"-I{root / 'cpp' / 'include'}", "-I/usr/include/eigen3", str(library), "-Wl,--exclude-libs,ALL",
    "-ltomlplusplus", "-lsundials_cvode", "-lsundials_nvecserial", "-o", str(binding_lib),
], check=True)
# Process CPU time counts every thread: keep numpy's BLAS threads from spinning.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import time  # noqa: E402

import numpy as np  # noqa: E402
import postcapture as pc  # noqa: E402

scenario = root / "python" / "postcapture" / "scenarios" / "scenario1.toml"
cpp = ctypes.CDLL(str(binding_lib))
cpp.forward_dynamics_seconds.restype = ctypes.c_double
cpp.forward_dynamics_seconds.argtypes = [ctypes.c_char_p, ctypes.c_long]
s = pc.load_scenario(str(scenario))
model, q, v = s.chaser, np.array(s.chaser_q0), np.full(s.chaser.nv, 0.01)


def python_seconds(calls):
    t0 = time.process_time()
    for _ in range(calls):
        pc.forward_dynamics(model, q, v)
    return time.process_time() - t0


def cpp_seconds(calls):
    return cpp.forward_dynamics_seconds(str(scenario).encode(), calls)


# Windows of at least 0.1 s of CPU time, best of seven, alternating.
calls = 1000
while python_seconds(calls) < 0.1:
    calls *= 2
best_py = best_cpp = float("inf")
for _ in range(7):
    best_py = min(best_py, python_seconds(calls) / calls)
    best_cpp = min(best_cpp, cpp_seconds(calls) / calls)
print(f"scenario-1 chaser: nv = {model.nv}")
print(f"{'forward_dynamics, C++':44s} {1e6 * best_cpp:10.3f} us")
print(f"{'pc.forward_dynamics, Python':44s} {1e6 * best_py:10.3f} us")
print(f"{'ratio Python / C++':44s} {best_py / best_cpp:10.2f}")
