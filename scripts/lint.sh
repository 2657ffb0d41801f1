#!/usr/bin/env bash
# The static checks CI runs beside the test suite: formatting, clippy with warnings denied on
# every target, and the documentation built with warnings denied (broken links, missing docs).
set -euo pipefail
cd "$(dirname "$0")/.."
echo "== cargo fmt --check"
cargo fmt --all --check
echo "== cargo clippy (all targets, warnings denied)"
cargo clippy --workspace --all-targets --quiet -- -D warnings
echo "== cargo doc (warnings denied)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet
