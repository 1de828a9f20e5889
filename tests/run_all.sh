#!/usr/bin/env bash
# Every test of goma, as a new user runs them: Rust unit, integration and doc tests, lints, and
# (once the Python package exists) the Python tests in a fresh virtual environment.
set -euo pipefail
cd "$(dirname "$0")/.."

if cargo fmt --version >/dev/null 2>&1; then
  cargo fmt --all -- --check
fi
if cargo clippy --version >/dev/null 2>&1; then
  cargo clippy --workspace --all-targets --quiet -- -D warnings
fi
cargo test --workspace --all-targets
cargo test --workspace --doc

if [ -f pyproject.toml ]; then
  python3 -m venv .venv
  .venv/bin/python -m pip install --quiet --upgrade pip
  .venv/bin/python -m pip install --quiet maturin pytest
  .venv/bin/python -m pip install --quiet ".[test]"
  .venv/bin/python -m pytest tests -q
fi
