#!/usr/bin/env bash
# The whole test suite, Rust and Python, from a fresh machine: installs gait with its test
# extras into a virtual environment (the active one, else .venv, made here), then runs cargo
# test and pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
# The off-screen OpenGL of the render tests (Debian packages): installed when run as root,
# else the apt-get line to run is printed and the suite stops here.
bash scripts/system-deps.sh
. scripts/setup-env.sh
gait_setup test "Pinocchio, MuJoCo, scipy, example-robot-data, mypy...: about 350 MB of downloads, 1.2 GB installed"
# The environment's python3, gait and maturin first on PATH: the Rust tests find TALOS
# through python3's sys.path, the Python tests run the gait command.
export PATH="$(dirname "$GAIT_PYTHON"):$PATH"
# TALOS comes from example-robot-data (a test extra): require it rather than skip.
export GAIT_REQUIRE_TALOS=1
# The property tests draw from a fixed seed here, so that every run of the suite checks the
# same cases (hypothesis is derandomized in the tests themselves); set PROPTEST_RNG_SEED to
# explore others, or run cargo test directly for a random seed.
export PROPTEST_RNG_SEED="${PROPTEST_RNG_SEED:-2026121718}"
echo "== cargo test (release; the first build of the tests takes a few minutes)"
cargo test --workspace --exclude gait-py --release
echo "== pytest"
"$GAIT_PYTHON" -m pytest -q tests
