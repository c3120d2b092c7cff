#!/usr/bin/env bash
# The Python package's tests: installs the package from this folder (as `pip install
# ./python` does, with maturin from requirements-test.txt) into a virtual environment
# with its test dependencies, then runs pytest. The README's test command calls it.
set -euo pipefail
cd "$(dirname "$0")"
venv="${FDEM_VENV:-$PWD/.venv}"
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
export PATH="$venv/bin:$PATH"  # maturin, for the build without isolation
pip=("$venv/bin/python" -m pip --quiet --disable-pip-version-check)
"${pip[@]}" install -r requirements-test.txt
"${pip[@]}" install --no-build-isolation --force-reinstall --no-deps .
# pytest, not `python -m pytest`: the source folder ./fdem must not shadow the installed package
"$venv/bin/pytest" -q -p no:cacheprovider tests "$@"
