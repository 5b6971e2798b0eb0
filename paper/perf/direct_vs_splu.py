"""Times bcbench's direct solve against SciPy's `splu` on the same exported matrix.

Usage: python3 paper/perf/direct_vs_splu.py [BCBENCH_BINARY] [N]

Runs one MPS-LRBP case of the Neumann box (n = 201 by default) on one thread with
`--export-matrix`, reads bcbench's own LU time (`factor_s + iterate_s` of the run record:
building the matrix, the symbolic and numeric factorisation, the triangular solves), then
times `scipy.sparse.linalg.splu` (SuperLU, COLAMD ordering) and its solve on the exported
matrix, best of three, in this process. Prints both and their ratio, and checks the two
solutions agree. Each bcbench timing is also the best of three runs.
"""

import csv
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy.io
import scipy.sparse.linalg

ROOT = pathlib.Path(__file__).resolve().parents[2]

MANIFEST = """
[experiment]
name = "direct-vs-splu"

[[problem]]
name = "box"
shape = {{ kind = "rectangle", x0 = 0, y0 = 0, x1 = "2*pi", y1 = "2*pi" }}
solution = {{ kind = "taylor-green", rho = 1.0, nu = 1.0, t = 1e-4 }}
bc = "neumann"

[particles]
n = [{n}]
re_factor = 2.1

[[method]]
boundary = "lrbp"
interior = "mps"
label = "MPS-LRBP"
"""


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "target" / "release" / "bcbench")
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 201
    work = pathlib.Path(tempfile.mkdtemp(prefix="bcbench-splu-"))
    manifest = work / "case.toml"
    manifest.write_text(MANIFEST.format(n=n))
    ours = []
    for _ in range(3):
        subprocess.run(
            [binary, "run", str(manifest), "--out", str(work / "runs"), "--no-cache",
             "--threads", "1", "--export-matrix", str(work / "matrices")],
            check=True, stdout=subprocess.DEVNULL,
        )
        with open(work / "runs" / "runs.csv", newline="") as f:
            r = next(csv.DictReader(f))
        ours.append(float(r["factor_s"]) + float(r["iterate_s"]))
    case = next((work / "matrices").iterdir())
    a = scipy.io.mmread(case / "matrix.mtx").tocsc()
    f = scipy.io.mmread(case / "rhs.mtx").ravel()
    x = scipy.io.mmread(case / "solution.mtx").ravel()
    theirs = []
    for _ in range(3):
        start = time.perf_counter()
        lu = scipy.sparse.linalg.splu(a)
        y = lu.solve(f)
        theirs.append(time.perf_counter() - start)
    agree = np.linalg.norm(y - x) / np.linalg.norm(y)
    print(f"n = {n}: {a.shape[0]} unknowns, {a.nnz} non-zeros")
    print(f"bcbench LU (faer, COLAMD, deflated border): {min(ours):.3f} s (best of 3)")
    print(f"scipy splu + solve (SuperLU, COLAMD, bordered): {min(theirs):.3f} s (best of 3)")
    print(f"ratio bcbench / scipy: {min(ours) / min(theirs):.2f}")
    print(f"solutions agree to {agree:.1e} relative")


if __name__ == "__main__":
    main()
