"""The scaling study: runs every case of experiments/scaling.toml (iterative solver) and
experiments/scaling-lu.toml (sparse LU) as its own process, then writes paper/perf/scaling.csv,
the fitted exponents paper/perf/scaling-fits.csv and the figure paper/perf/scaling.{png,svg}.

Usage: python3 paper/perf/scaling.py [BCBENCH_BINARY] [--threads N]

One process per case gives each case its own wall time and peak resident memory (from
wait4's rusage); the phase timings come from the case's run record. The exponent of a
quantity is the least-squares slope of log(quantity) against log(unknowns) over the grids.
The load average before and after is printed, since the machine may be shared.
"""

import csv
import math
import os
import pathlib
import subprocess
import sys
import tempfile
import time
import tomllib

ROOT = pathlib.Path(__file__).resolve().parents[2]
OUT = ROOT / "paper" / "perf"
PHASES = ["particles_s", "discretise_s", "assemble_s", "factor_s", "iterate_s", "evaluate_s"]


def one_case(text, n, method):
    """The manifest text with one resolution and one method."""
    head = text[: text.index("[particles]")]
    particles = text[text.index("[particles]") : text.index("[[method]]")]
    particles = "\n".join(
        f"n = [{n}]" if line.startswith("n = ") else line for line in particles.splitlines()
    )
    blocks = text[text.index("[[method]]") :].split("[[method]]")[1:]
    block = next(b for b in blocks if f'label = "{method}"' in b)
    return f"{head}{particles}\n[[method]]{block}"


def run(binary, text, n, method, threads, work):
    manifest = work / f"{method}-{n}.toml"
    manifest.write_text(one_case(text, n, method))
    out = work / f"{method}-{n}"
    start = time.perf_counter()
    proc = subprocess.Popen(
        [binary, "run", str(manifest), "--out", str(out), "--no-cache", "--threads", str(threads)],
        stdout=subprocess.DEVNULL,
    )
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    if status != 0:
        raise SystemExit(f"bcbench failed on {manifest}")
    with open(out / "runs.csv", newline="") as f:
        r = next(csv.DictReader(f))
    row = {k: r[k] for k in ["label", "n", "unknowns", "nnz", "solver", "iterations", "l2",
                             "linf", "status", "message"] + PHASES}
    row["wall_s"] = f"{wall:.3f}"
    row["cpu_s"] = f"{usage.ru_utime + usage.ru_stime:.3f}"
    row["peak_rss_mb"] = f"{usage.ru_maxrss / 1024:.1f}"
    print(f"{method:10} {r['solver']:22} n={n:5} unknowns={r['unknowns']:>8} "
          f"wall={wall:7.2f}s cpu={row['cpu_s']:>7}s rss={row['peak_rss_mb']:>7}MB "
          f"it={r['iterations'] or '-':>3} l2={r['l2'][:10]} {r['status']}", flush=True)
    return row


def slope(xs, ys):
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y > 0]
    if len(pts) < 2:
        return float("nan")
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    num = sum((p[0] - mx) * (p[1] - my) for p in pts)
    den = sum((p[0] - mx) ** 2 for p in pts)
    return num / den


def main():
    args = sys.argv[1:]
    threads = 2
    if "--threads" in args:
        i = args.index("--threads")
        threads = int(args[i + 1])
        del args[i : i + 2]
    binary = args[0] if args else str(ROOT / "target" / "release" / "bcbench")
    print(f"load average before: {os.getloadavg()}")
    work = pathlib.Path(tempfile.mkdtemp(prefix="bcbench-scaling-"))
    rows = []
    for name in ["scaling-lu.toml", "scaling.toml"]:
        text = (ROOT / "experiments" / name).read_text()
        spec = tomllib.loads(text)
        for m in spec["method"]:
            for n in spec["particles"]["n"]:
                rows.append(run(binary, text, n, m["label"], threads, work))
    print(f"load average after: {os.getloadavg()}")
    keys = list(rows[0].keys())
    with open(OUT / "scaling.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    fits = []
    groups = sorted({(r["label"], r["solver"]) for r in rows})
    for label, solver in groups:
        g = [r for r in rows if (r["label"], r["solver"]) == (label, solver) and r["status"] == "ok"]
        u = [float(r["unknowns"]) for r in g]
        fit = {"label": label, "solver": solver, "grids": len(g)}
        for q in PHASES + ["wall_s", "peak_rss_mb", "iterations"]:
            ys = [float(r[q]) if r[q] else 0.0 for r in g]
            fit[q] = f"{slope(u, ys):.3f}"
        fits.append(fit)
    with open(OUT / "scaling-fits.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(fits[0].keys()))
        w.writeheader()
        w.writerows(fits)
    figure(rows, groups)


def figure(rows, groups):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    for label, solver in groups:
        g = [r for r in rows if (r["label"], r["solver"]) == (label, solver) and r["status"] == "ok"]
        u = [float(r["unknowns"]) for r in g]
        style = "-o" if solver != "lu" else "--s"
        name = f"{label} ({solver})"
        axes[0].loglog(u, [float(r["wall_s"]) for r in g], style, label=name)
        axes[1].loglog(u, [float(r["peak_rss_mb"]) for r in g], style, label=name)
        if solver != "lu":
            axes[2].semilogx(u, [float(r["iterations"]) for r in g], style, label=name)
    axes[0].set(xlabel="unknowns", ylabel="wall time of the process [s]", title="time")
    axes[1].set(xlabel="unknowns", ylabel="peak RSS [MB]", title="memory")
    axes[2].set(xlabel="unknowns", ylabel="Krylov iterations", title="iterations (GMRES + AMG)")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    axes[2].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(OUT / "scaling.png", dpi=110)
    fig.savefig(OUT / "scaling.svg")


if __name__ == "__main__":
    main()
