# bcbench tasks; `just --list` shows them. Each is a plain cargo command, so nothing here is
# needed to build or test the project.

# List the tasks.
default:
    @just --list

# Run the whole test suite (release build, shared with `run` and `reproduce`).
test:
    cargo test --release --workspace

# Run an experiment manifest in release mode, e.g. `just run experiments/convergence.toml -v`.
run manifest="experiments/convergence.toml" *args="":
    cargo run --release -- run {{manifest}} {{args}}

# Regenerate every result of the paper and paper/REPRODUCTION.md (cached runs are reused).
reproduce *args="":
    cargo run --release -- reproduce {{args}}

# Every study at the CI-sized profile (4 coarsest grids, 3 offsets, 3 seeds per manifest),
# into results/ci and results/ci/paper, computing every case.
reproduce-ci *args="":
    cargo run --release -- reproduce --profile ci --no-cache {{args}}

# Rebuild the tables, figures and paper/REPRODUCTION.md from the stored logs, solving nothing.
report *args="":
    cargo run --release -- report {{args}}

# List the registered plugins.
methods:
    cargo run --release -- methods

# Run the benchmarks of every crate.
bench:
    cargo bench --workspace

# Format every crate.
fmt:
    cargo fmt --all

# Check formatting and lints as CI does.
lint:
    cargo fmt --all -- --check
    cargo clippy --workspace --all-targets -- -D warnings

# Everything CI runs.
ci:
    bash .ci/run

# The scaling study (not part of `reproduce`): every case of experiments/scaling.toml and
# scaling-lu.toml as its own process, then paper/perf/scaling.{csv,png,svg} and the fits.
scaling *args="":
    cargo build --release
    python3 paper/perf/scaling.py target/release/bcbench {{args}}

# bcbench's direct solve against SciPy's splu on an exported n = 201 matrix.
splu:
    cargo build --release
    python3 paper/perf/direct_vs_splu.py target/release/bcbench 201
