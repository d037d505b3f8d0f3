"""Build and run bench_dynamics.cpp against the core library and Pinocchio's headers.

Usage: python bench/bench_dynamics.py   (after `make build`; needs the `pin` wheel)
"""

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
