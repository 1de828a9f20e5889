#!/usr/bin/env bash
# Every test of goma, as a new user runs them: Rust unit, integration and doc tests, lints, and
# (once the Python package exists) the Python tests in a fresh virtual environment.
set -euo pipefail
cd "$(dirname "$0")/.."
log=$(mktemp)
trap 'rm -f "$log"' EXIT

if cargo fmt --version >/dev/null 2>&1; then
  cargo fmt --all -- --check
fi
if cargo clippy --version >/dev/null 2>&1; then
  cargo clippy --workspace --all-targets --quiet -- -D warnings
fi
cargo test --workspace --all-targets 2>&1 | tee -a "$log"
cargo test --workspace --doc 2>&1 | tee -a "$log"
# The embedding example asserts its own behaviour (GOMA shares the one location the human lacks).
cargo run --quiet -p goma-core --example hidden_keys
# The README's install line puts a working `goma` on PATH (into a scratch root; the shared target
# folder keeps it incremental).
install_root=$(mktemp -d)
CARGO_TARGET_DIR="$PWD/target" cargo install --quiet --path crates/goma-cli --root "$install_root"
(cd "$install_root" && PATH="$install_root/bin:$PATH" goma --version && PATH="$install_root/bin:$PATH" goma eval overcooked --runs 1 --methods no-comm >/dev/null)
rm -rf "$install_root"

if [ -f pyproject.toml ]; then
  python3 -m venv .venv
  .venv/bin/python -m pip install --quiet --upgrade pip
  .venv/bin/python -m pip install --quiet maturin pytest
  .venv/bin/python -m pip install --quiet ".[test]"
  # The stubs match the native module, and the package and its tests type-check.
  .venv/bin/python -m mypy.stubtest goma._goma
  .venv/bin/python -m mypy --strict python/goma python/examples tests/python
  # The wheel maturin builds installs and runs in a venv of its own.
  wheels=$(mktemp -d)
  .venv/bin/maturin build --release --quiet --out "$wheels" >/dev/null
  python3 -m venv "$wheels/venv"
  "$wheels/venv/bin/python" -m pip install --quiet "$wheels"/goma-*.whl
  (cd "$wheels" && "$wheels/venv/bin/python" -c "import goma; assert goma.run_episode('overcooked', 'no-comm', scenario='burger')['success']")
  rm -rf "$wheels"
  # The CLI the parity tests compare with: the one just built by `cargo test` above.
  GOMA_BIN="$PWD/target/debug/goma" .venv/bin/python -m pytest tests -q 2>&1 | tee -a "$log"
fi

# One closing line over every runner above.
awk '
  /^test result:/ { for (i = 1; i <= NF; i++) { if ($(i+1) ~ /^passed/) p += $i; if ($(i+1) ~ /^failed/) f += $i } }
  /^[0-9]+ passed/ || / [0-9]+ passed/ { if ($0 !~ /^test result:/) { for (i = 1; i <= NF; i++) { if ($(i+1) ~ /^passed/) p += $i; if ($(i+1) ~ /^failed/) f += $i } } }
  END { printf "summary: %d passed, %d failed\n", p, f }
' "$log"
