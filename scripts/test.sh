#!/usr/bin/env bash
# The whole test suite: the one command of the README, and what CI (.ci/run) calls.
#
# 1. a Python venv in .venv with the readers the interop test uses (polars, pandas, duckdb,
#    pyarrow, numpy), from python/requirements.txt;
# 2. cargo fmt --check and cargo clippy (warnings are errors);
# 3. cargo test (unit tests, the integration binary, doctests), with the interop test
#    required to find its Python and the report test required to find Chromium.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
.venv/bin/python -m pip install --quiet --disable-pip-version-check -r python/requirements.txt

cargo fmt --all -- --check
cargo clippy --all-targets --locked -- -D warnings
SORTIE_REQUIRE_PYTHON=1 SORTIE_PYTHON="$PWD/.venv/bin/python" SORTIE_REQUIRE_CHROMIUM=1 cargo test --locked
