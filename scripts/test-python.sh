#!/usr/bin/env bash
# The Python module's tests (issue 18): `pip install .` of this tree into a fresh venv with
# PyPI's numpy 2.x, and the wheel it built into a second fresh venv over Debian's numpy 1.24
# (python3-numpy, through system site packages); pytest in each, under -X faulthandler. The
# venvs and the module's build folder live in build/; FACET_CLI points the tests that compare
# with the command line at build/release/facet.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
export FACET_CLI=$root/build/release/facet
wheels=build/python/wheels
# Debian's Python, whose python3-numpy is the 1.24 under test (an interpreter earlier on PATH,
# pyenv's say, has neither it nor python3-dev's headers).
python=/usr/bin/python3
[[ -x $python ]] || python=python3
rm -rf build/venv-numpy2 build/venv-numpy1 "$wheels"
"$python" -m venv build/venv-numpy2
build/venv-numpy2/bin/pip install -q --upgrade pip
build/venv-numpy2/bin/pip install -q "numpy>=2" pytest
build/venv-numpy2/bin/pip install -q .
build/venv-numpy2/bin/pip wheel -q --no-deps -w "$wheels" .  # the build above, packed again
"$python" -m venv --system-site-packages build/venv-numpy1
build/venv-numpy1/bin/pip install -q pytest
build/venv-numpy1/bin/pip install -q --no-deps "$wheels"/facet-*.whl
for venv in build/venv-numpy2 build/venv-numpy1; do
  # From outside the tree, so that `import facet` is the installed module.
  (cd /tmp && "$root/$venv/bin/python" -c \
     'import facet, numpy; print("python:", facet.__file__, "facet", facet.__version__, "numpy", numpy.__version__)')
  (cd /tmp && "$root/$venv/bin/python" -X faulthandler -m pytest -q -p no:cacheprovider \
     "$root/python/tests")
done
