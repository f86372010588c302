#!/usr/bin/env bash
# cohesive-dem-calibration: one entry point for set-up, the study and the tests.
#
#   ./run_all.sh                    run the whole study on the default parameters (into results/)
#   ./run_all.sh --profile quick    the CI-sized study; any option of 'python3 -m analysis study'
#                                   passes through: --results-dir DIR, --jobs N, --force, --runner
#   ./run_all.sh test [PYTEST ARGS] run the test suite
#   ./run_all.sh test-fast [ARGS]   the tests that start no YADE, on every core (pytest-xdist)
#   ./run_all.sh setup              only install what is missing
#
# Every command first installs what is missing (Debian 12: YADE and the Python packages from
# Debian's archive, so that YADE's own interpreter /usr/bin/python3 sees them too).
# Environment: PYTHON, the interpreter (default /usr/bin/python3).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$ROOT"
PYTHON="${PYTHON:-/usr/bin/python3}"
export PYTHONPATH="$ROOT${PYTHONPATH:+:$PYTHONPATH}"
export MPLBACKEND=Agg
# YADE adds an active virtual environment's site-packages to Debian's interpreter: not wanted.
unset VIRTUAL_ENV

DEBIAN_PACKAGES=(yade python3-numpy python3-yaml python3-pandas python3-matplotlib python3-scipy python3-markdown
                 python3-pytest python3-pytest-xdist python3-distributed)

missing_packages() {
    local missing=()
    command -v yade >/dev/null 2>&1 || missing+=(yade)
    [ -x "$PYTHON" ] || missing+=(python3)
    local mod pkg
    for pair in numpy:python3-numpy yaml:python3-yaml pandas:python3-pandas \
                matplotlib:python3-matplotlib scipy:python3-scipy markdown:python3-markdown \
                pytest:python3-pytest xdist:python3-pytest-xdist distributed:python3-distributed; do
        mod=${pair%%:*}; pkg=${pair##*:}
        if [ -x "$PYTHON" ] && ! "$PYTHON" -c "import $mod" >/dev/null 2>&1; then
            missing+=("$pkg")
        fi
    done
    echo "${missing[@]:-}"
}

setup() {
    local missing
    missing="$(missing_packages)"
    [ -z "$missing" ] && return 0
    if [ "$(id -u)" -ne 0 ]; then
        echo "Error: missing packages: $missing" >&2
        echo "Install them as root, then run this again:" >&2
        echo "  sudo apt-get update && sudo apt-get install -y ${DEBIAN_PACKAGES[*]}" >&2
        exit 1
    fi
    echo "Installing: ${DEBIAN_PACKAGES[*]} (missing: $missing)"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -q
    apt-get install -y -q "${DEBIAN_PACKAGES[@]}"
    missing="$(missing_packages)"
    if [ -n "$missing" ]; then
        echo "Error: still missing after apt-get install: $missing" >&2
        exit 1
    fi
}

run_tests() {
    # pytest exits 5 when it collected no test: that is a failure here too.
    "$PYTHON" -m pytest -ra "$@" tests
}

run_fast_tests() {
    # one worker per core; a test file stays on one worker, so its module fixtures are made once
    "$PYTHON" -m pytest -ra -m "not yade" -n auto --dist loadfile "$@" tests
}

run_study() {
    "$PYTHON" -m analysis study "$@"
}

case "${1:-}" in
    setup) setup ;;
    test) shift; setup; run_tests "$@" ;;
    test-fast) shift; setup; run_fast_tests "$@" ;;
    -h|--help) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//' ;;
    *) setup; run_study "$@" ;;
esac
