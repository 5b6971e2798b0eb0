"""`bcbench run --export-matrix`: SciPy solves each exported system again.

A direct solve (`solver = "lu"`) must agree with `scipy.sparse.linalg.spsolve` to 1e-10
relative: both are backward-stable LU solves of the same matrix, and these small systems are
well enough conditioned for their solutions to agree far below that. An iterative solve is
checked against its own contract instead: its relative residual ‖f − A x‖₂ / ‖f‖₂ on the
exported matrix is at most the recorded `solve_residual`, up to round-off.
"""

import json
import os
import pathlib
import subprocess
import tempfile

import numpy as np
import pytest
import scipy.io
import scipy.sparse.linalg

ROOT = pathlib.Path(__file__).resolve().parents[2]
MANIFEST = ROOT / "tests" / "data" / "export.toml"


@pytest.fixture(scope="module")
def exported():
    work = pathlib.Path(tempfile.mkdtemp(prefix="bcbench-export-"))
    binary = os.environ.get("BCBENCH_BIN")
    command = [binary] if binary else ["cargo", "run", "--release", "--quiet", "--"]
    subprocess.run(
        command
        + ["run", str(MANIFEST), "--out", str(work / "runs"), "--no-cache"]
        + ["--export-matrix", str(work / "matrices")],
        cwd=ROOT,
        check=True,
        stdout=subprocess.DEVNULL,
    )
    import csv

    with open(work / "runs" / "runs.csv", newline="") as f:
        records = {r["case_id"]: r for r in csv.DictReader(f)}
    cases = sorted((work / "matrices").iterdir())
    return records, cases


def load(case):
    a = scipy.io.mmread(case / "matrix.mtx").tocsc()
    f = scipy.io.mmread(case / "rhs.mtx").ravel()
    x = scipy.io.mmread(case / "solution.mtx").ravel()
    info = json.loads((case / "case.json").read_text())
    return a, f, x, info


def test_every_solved_case_was_exported(exported):
    records, cases = exported
    ok = {k for k, r in records.items() if r["status"] == "ok"}
    assert len(ok) == 12
    assert {c.name for c in cases} == ok


def test_direct_solutions_agree_with_scipy_spsolve(exported):
    records, cases = exported
    checked = 0
    for case in cases:
        a, f, x, info = load(case)
        assert a.shape[0] == len(f) == len(x)
        assert info["bordered"] == (records[case.name]["bc"] == "neumann")
        if info["solver"] != "lu":
            continue
        y = scipy.sparse.linalg.spsolve(a, f)
        rel = np.linalg.norm(y - x) / np.linalg.norm(y)
        assert rel <= 1e-10, f"{info['label']} n={info['n']} {info['problem']}: {rel:.2e}"
        checked += 1
    assert checked == 8


def test_iterative_solutions_meet_their_recorded_residual(exported):
    records, cases = exported
    checked = 0
    for case in cases:
        a, f, x, info = load(case)
        if info["solver"] == "lu":
            continue
        rel = np.linalg.norm(f - a @ x) / np.linalg.norm(f)
        recorded = float(records[case.name]["solve_residual"])
        assert rel <= recorded * (1 + 1e-6) + 1e-15, f"{rel:.3e} vs {recorded:.3e}"
        assert int(records[case.name]["iterations"]) > 0
        checked += 1
    assert checked == 4
