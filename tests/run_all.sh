#!/usr/bin/env bash
# Every test of goma, as a new user runs them: lints and the API reference, Rust unit,
# integration and doc tests, the README's main job and install line, and the Python package
# built into a fresh .venv with its tests (the README's and the guide's code blocks among them).
#
# Each profile is built once: `check` for clippy and rustdoc, `dev` for the Rust tests, `release`
# for the main job, the installed binary (`cargo install --locked` reuses target/release) and the
# wheel (maturin, the same target folder and profile). Then the Rust tests run beside the Python
# ones, each side's output kept and printed whole.
#
# GOMA_HEAVY=1 (CI sets it) adds crates/goma-envs/tests/overcooked_joint.rs, which needs 6.5 GB
# and 3.5 minutes: joint-optimal's searches of the shared-room levels.
set -euo pipefail
cd "$(dirname "$0")/.."
scratch=$(mktemp -d)
rust_pid=""
# On the way out, a failure included: the Rust tests finish, and what they printed is shown.
finish() {
  if [ -n "$rust_pid" ]; then
    wait "$rust_pid" || true
    cat "$scratch/rust.log"
  fi
  rm -rf "$scratch"
}
trap finish EXIT
heavy=${GOMA_HEAVY:-}

# Lints and the API reference (the check profile).
if cargo fmt --version >/dev/null 2>&1; then
  cargo fmt --all -- --check
fi
if cargo clippy --version >/dev/null 2>&1; then
  cargo clippy --workspace --all-targets --quiet -- -D warnings
fi
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet

# The release build, once: the README's main job (its first command, into a scratch folder), then
# its install line puts a working `goma` on PATH (into a scratch root, reusing target/release).
cargo run --release --quiet -p goma-cli -- eval --out "$scratch/results" >/dev/null
install_root="$scratch/install"
CARGO_TARGET_DIR="$PWD/target" cargo install --locked --quiet --path crates/goma-cli --root "$install_root"
(cd "$install_root" && PATH="$install_root/bin:$PATH" goma --version && PATH="$install_root/bin:$PATH" goma eval overcooked --runs 1 --methods no-comm >/dev/null)

# The Rust tests of every crate and target (`--all-targets`, the heavy file only with GOMA_HEAVY),
# built now and run below beside the Python tests.
targets=(--lib --bins --benches --examples)
for f in crates/*/tests/*.rs; do
  name=$(basename "$f" .rs)
  if [ "$name" = overcooked_joint ] && [ -z "$heavy" ]; then
    continue
  fi
  targets+=(--test "$name")
done
cargo test --workspace "${targets[@]}" --no-run --quiet
rust_log="$scratch/rust.log"
(
  cargo test --workspace "${targets[@]}"
  cargo test --workspace --doc
  # The embedding example asserts its own behaviour (GOMA shares the one location the human lacks).
  cargo run --quiet -p goma-core --example hidden_keys
) >"$rust_log" 2>&1 &
rust_pid=$!
echo "Rust tests running in the background; their output follows the Python tests'."

python_log="$scratch/python.log"
: >"$python_log"
if [ -f pyproject.toml ]; then
  python3 -m venv .venv
  .venv/bin/python -m pip install --quiet --upgrade pip
  .venv/bin/python -m pip install --quiet maturin
  # The wheel from the release build above; into .venv with the test extras (a rerun replaces the
  # goma installed before), and into a venv of its own, where it installs and runs alone.
  wheels="$scratch/wheels"
  .venv/bin/maturin build --release --quiet --out "$wheels" >/dev/null
  wheel=$(echo "$wheels"/goma-*.whl)
  .venv/bin/python -m pip install --quiet "$wheel[test]"
  .venv/bin/python -m pip install --quiet --force-reinstall --no-deps "$wheel"
  python3 -m venv "$wheels/venv"
  "$wheels/venv/bin/python" -m pip install --quiet "$wheel"
  (cd "$wheels" && "$wheels/venv/bin/python" -c "import goma; assert goma.run_episode('overcooked', 'no-comm', scenario='burger')['success']")
  # The stubs match the native module, and the package and its tests type-check.
  .venv/bin/python -m mypy.stubtest goma._goma
  .venv/bin/python -m mypy --strict python/goma python/examples tests/python
  # The CLI the parity tests and the docs' shell blocks run: the release build above.
  GOMA_BIN="$PWD/target/release/goma" .venv/bin/python -m pytest tests -q 2>&1 | tee -a "$python_log"
fi

rust_status=0
wait "$rust_pid" || rust_status=$?
rust_pid=""
cat "$rust_log"
if [ "$rust_status" -ne 0 ]; then
  echo "the Rust tests failed (exit $rust_status)" >&2
  exit "$rust_status"
fi
if [ -z "$heavy" ]; then
  echo "left out: crates/goma-envs/tests/overcooked_joint.rs (6.5 GB, 3.5 min; GOMA_HEAVY=1 runs it, CI does)"
fi

# One closing line over every runner above.
awk '
  /^test result:/ { for (i = 1; i <= NF; i++) { if ($(i+1) ~ /^passed/) p += $i; if ($(i+1) ~ /^failed/) f += $i } }
  /^[0-9]+ passed/ || / [0-9]+ passed/ { if ($0 !~ /^test result:/) { for (i = 1; i <= NF; i++) { if ($(i+1) ~ /^passed/) p += $i; if ($(i+1) ~ /^failed/) f += $i } } }
  END { printf "summary: %d passed, %d failed\n", p, f }
' "$rust_log" "$python_log"
