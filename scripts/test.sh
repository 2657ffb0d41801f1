#!/usr/bin/env bash
# The whole test suite, Rust and Python, from a fresh machine:
# installs the package with its test extras, then runs cargo test and pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m pip install --quiet --disable-pip-version-check ".[test]"
# TALOS comes from example-robot-data (a test extra): require it rather than skip.
export GAIT_REQUIRE_TALOS=1
cargo test --workspace --exclude gait-py --release
python3 -m pytest -q tests
