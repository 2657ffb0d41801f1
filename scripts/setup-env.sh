# Sourced by scripts/demo.sh and scripts/test.sh (not run on its own): checks what the build
# needs, picks the Python environment and installs gait into it with the extras in $1.
#
# The environment: the active virtual environment if there is one ($VIRTUAL_ENV), else
# `.venv` in the repository, made here with `python3 -m venv` on the first run. A system
# Python that refuses `pip install` (PEP 668, Debian 12, Ubuntu 24.04) is therefore never
# installed into. Afterwards `source .venv/bin/activate` puts `gait` on PATH.
#
# Sets GAIT_PYTHON to the environment's interpreter.

gait_fail() {
    echo "error: $*" >&2
    exit 1
}

gait_setup() {
    local extras="$1"
    command -v cargo >/dev/null 2>&1 \
        || gait_fail "cargo not found: install Rust (https://rustup.rs), then run this again"
    command -v cc >/dev/null 2>&1 || command -v gcc >/dev/null 2>&1 \
        || gait_fail "no C compiler (cc) found; the zstd-sys crate needs one: apt-get install gcc (Debian/Ubuntu)"

    if [ -n "${VIRTUAL_ENV:-}" ]; then
        GAIT_VENV="$VIRTUAL_ENV"
        echo "== using the active virtual environment $GAIT_VENV"
    else
        GAIT_VENV="$PWD/.venv"
        if [ ! -x "$GAIT_VENV/bin/python" ]; then
            command -v python3 >/dev/null 2>&1 || gait_fail "python3 not found: install Python 3.9 or newer"
            python3 -c 'import sys; sys.exit(sys.version_info < (3, 9))' \
                || gait_fail "$(python3 --version 2>&1) is too old: gait needs Python 3.9 or newer"
            echo "== making the virtual environment $GAIT_VENV (python3 -m venv)"
            python3 -m venv "$GAIT_VENV" \
                || gait_fail "python3 -m venv failed; on Debian/Ubuntu: apt-get install python3-venv"
        else
            echo "== using the virtual environment $GAIT_VENV"
        fi
    fi
    GAIT_PYTHON="$GAIT_VENV/bin/python"
    [ -x "$GAIT_PYTHON" ] || gait_fail "$GAIT_PYTHON not found (is $GAIT_VENV a virtual environment?)"
    "$GAIT_PYTHON" -c 'import sys; sys.exit(sys.version_info < (3, 9))' \
        || gait_fail "$("$GAIT_PYTHON" --version 2>&1) in $GAIT_VENV is too old: gait needs Python 3.9 or newer"
    export GAIT_PYTHON

    local pip=("$GAIT_PYTHON" -m pip --disable-pip-version-check)
    "${pip[@]}" --version >/dev/null 2>&1 \
        || gait_fail "$GAIT_VENV has no pip; make it again without --without-pip"
    echo "== installing the build tool (maturin) into $GAIT_VENV"
    "${pip[@]}" install --progress-bar off "maturin>=1.7,<2"

    # The extension is built by maturin directly, so that cargo's progress shows; pip would
    # hide it. The wheel then goes in with the extras' dependencies.
    local wheels="target/setup-wheel"
    rm -rf "$wheels"
    echo "== building the Rust extension (cargo, release): about 5 minutes on 2 idle cores the first" \
         "time (15 on a busy machine), seconds once target/ holds the build"
    VIRTUAL_ENV="$GAIT_VENV" "$GAIT_VENV/bin/maturin" build --release --interpreter "$GAIT_PYTHON" \
        --out "$wheels" \
        || gait_fail "the Rust build failed (see above)"
    local wheel
    wheel="$(ls "$wheels"/gait-*.whl | head -n 1)"
    echo "== installing $(basename "$wheel") with the '$extras' extra${2:+ ($2)}"
    "${pip[@]}" install --force-reinstall --no-deps "$wheel" >/dev/null
    "${pip[@]}" install "$wheel[$extras]"
}
