#!/usr/bin/env bash
# The main job on a fresh machine: install the package with its plotting extra and generate
# the regular walk on the bundled humanoid, writing its MCAP and figure under out/.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m pip install --quiet --disable-pip-version-check ".[plot]"
mkdir -p out
gait generate regular -o out/regular.mcap --plot out/regular.png
