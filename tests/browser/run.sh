#!/usr/bin/env bash
# The report site in a real headless browser: builds the site of the tiny manifests
# (tests/data/tiny, a few seconds) with `bcbench reproduce --html`, then opens every page in
# Debian's chromium driven by playwright (tests/browser/test_site.py): tables have their rows,
# sorting and the filter work, the charts render, hover names a case, a drag zooms. Two tagged
# runs of the tiny convergence manifest (the second with a changed LS parameter) give the site
# its compare page, whose tables must have rows and sort.
# Screenshots go to ${CARGO_TARGET_DIR:-target}/browser-test.
#
# Installs Debian's chromium and playwright from PyPI if they are missing (playwright's own
# browser download is not used: it drives the system chromium by its path). Skips (exit 0, with
# a message) only where it cannot install: not root, or no apt-get.
# Usage: tests/browser/run.sh [BCBENCH_BINARY]
set -euo pipefail
cd "$(dirname "$0")/../.."
start=$(date +%s)
bin=$(realpath "${1:-${CARGO_TARGET_DIR:-target}/release/bcbench}")
shots="${CARGO_TARGET_DIR:-target}/browser-test"

skip() {
  echo "browser test skipped: $*"
  exit 0
}
[ -x "$bin" ] || { echo "browser test: no bcbench binary at $bin" >&2; exit 1; }
chromium=$(command -v chromium || true)
if [ -z "$chromium" ]; then
  [ "$(id -u)" -eq 0 ] || skip "chromium is not installed and installing it needs root"
  command -v apt-get >/dev/null || skip "chromium is not installed and there is no apt-get"
  echo "installing chromium"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq >/dev/null
  apt-get install -y -qq --no-install-recommends chromium >/dev/null
  chromium=$(command -v chromium)
fi
if ! python3 -c 'import playwright' 2>/dev/null; then
  python3 -m pip install --quiet --disable-pip-version-check --root-user-action=ignore \
    'playwright>=1.40'
fi

work=$(mktemp -d -t bcbench-site.XXXXXX)
trap 'rm -rf "$work"' EXIT
tiny=tests/data/tiny/convergence.toml
sed 's/^interior = "ls"$/&\ninterior_params = { weight_power = 0 }/' "$tiny" >"$work/changed.toml"
"$bin" run "$tiny" --out "$work/results/tagged-base" --threads 2 --tag base >"$work/run.log"
"$bin" run "$work/changed.toml" --out "$work/results/tagged-new" --threads 2 --tag new \
  >>"$work/run.log"
"$bin" reproduce --experiments tests/data/tiny --results "$work/results" \
  --paper "$work/paper" --threads 2 --html >"$work/reproduce.log"
python3 tests/browser/test_site.py "$work/paper/site" "$shots" "$chromium"
echo "browser test: $(( $(date +%s) - start )) s"
