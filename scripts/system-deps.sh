#!/usr/bin/env bash
# System libraries the tests and `gait render` need beyond PyPI: an OpenGL implementation that
# renders without a display, for MuJoCo's off-screen renderer (python/gait/video/).
#   MUJOCO_GL=egl     libegl1 (GLVND's libEGL), libegl-mesa0 (Mesa's EGL), libgl1-mesa-dri
#                     (the llvmpipe software rasteriser), libopengl0 (GLVND's libOpenGL)
#   MUJOCO_GL=osmesa  libosmesa6 (the fallback gait.video tries when EGL fails)
# Run as root (CI: .ci/run) to install the missing ones with apt-get; otherwise it prints what to
# install and exits 1 if something is missing.
set -euo pipefail
packages=(libegl1 libegl-mesa0 libgl1-mesa-dri libopengl0 libosmesa6)
if ! command -v dpkg-query >/dev/null 2>&1; then
    echo "system-deps: not a Debian system; install the equivalents of: ${packages[*]}" >&2
    echo "system-deps: (EGL with Mesa's llvmpipe driver, or OSMesa), then check with" >&2
    echo "system-deps:   python -c 'from gait.video import gl_backend; print(gl_backend())'" >&2
    exit 0
fi
missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done
if [ ${#missing[@]} -eq 0 ]; then
    echo "system-deps: all present (${packages[*]})"
    exit 0
fi
if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "system-deps: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
    echo "system-deps: missing ${missing[*]}; install them as root:" >&2
    echo "    sudo apt-get update && sudo apt-get install -y --no-install-recommends ${missing[*]}" >&2
    exit 1
fi
