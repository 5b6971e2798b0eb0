"""Checks that two run directories hold the same records apart from timing and host fields.

Usage: compare.py EXPECTED_DIR ACTUAL_DIR [ARRAY_JOB_ID]. Compares runs.parquet row by row
and column by column (NaN equals NaN) and runs.csv's row count; with ARRAY_JOB_ID, also checks
that every actual record names that Slurm array job and one of its tasks. Exits non-zero on
the first difference.
"""

import math
import sys

import pyarrow.parquet as pq

# What may differ between machines and runs: timings and provenance.
IGNORED = {"setup_s", "solve_s", "particles_s", "discretise_s", "assemble_s", "factor_s",
           "iterate_s", "evaluate_s", "host", "slurm_job_id", "slurm_array_job_id", "slurm_array_task_id"}


def same(a, b):
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def main(expected_dir, actual_dir, array_job=None):
    expected = pq.read_table(f"{expected_dir}/runs.parquet").to_pylist()
    actual = pq.read_table(f"{actual_dir}/runs.parquet").to_pylist()
    if len(expected) != len(actual):
        sys.exit(f"{len(actual)} records, expected {len(expected)}")
    for i, (e, a) in enumerate(zip(expected, actual)):
        if set(e) != set(a):
            sys.exit(f"row {i}: columns differ: {sorted(set(e) ^ set(a))}")
        for column in e:
            if column not in IGNORED and not same(e[column], a[column]):
                sys.exit(f"row {i} ({e['case_id']}): {column} is {a[column]!r}, expected {e[column]!r}")
    with open(f"{actual_dir}/runs.csv") as f:
        rows = sum(1 for _ in f) - 1
    if rows != len(expected):
        sys.exit(f"runs.csv has {rows} rows, expected {len(expected)}")
    if array_job is not None:
        for i, a in enumerate(actual):
            if a["slurm_array_job_id"] != array_job or not a["slurm_array_task_id"] or not a["host"]:
                sys.exit(f"row {i}: provenance {a['host']!r} job {a['slurm_array_job_id']!r} "
                         f"task {a['slurm_array_task_id']!r}, expected array job {array_job}")
        tasks = sorted({a["slurm_array_task_id"] for a in actual})
        print(f"records name array job {array_job}, tasks {', '.join(tasks)}")
    print(f"{len(actual)} records equal apart from {', '.join(sorted(IGNORED))}")


if __name__ == "__main__":
    main(*sys.argv[1:])
