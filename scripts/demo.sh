#!/usr/bin/env bash
# The main job on a fresh machine: install gait with its plotting extra into a virtual
# environment (the active one, else .venv, made here) and generate the regular walk on the
# bundled humanoid, writing its MCAP and figure under out/.
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/setup-env.sh
gait_setup plot "numpy and matplotlib: about 50 MB of downloads"
mkdir -p out
echo "== gait generate regular -o out/regular.mcap --plot out/regular.png"
"$(dirname "$GAIT_PYTHON")/gait" generate regular -o out/regular.mcap --plot out/regular.png
if [ -z "${VIRTUAL_ENV:-}" ]; then
    echo "== to use gait afterwards: source .venv/bin/activate   (then: gait --help, python -c 'import gait')"
fi
