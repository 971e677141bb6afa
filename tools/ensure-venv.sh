#!/usr/bin/env bash
# Creates the project's Python virtual environment (.venv) and installs the
# post/ package with its test dependencies; re-installs only when
# post/pyproject.toml changed.  usage: ensure-venv.sh VENV_DIR
set -euo pipefail
venv=$1
stamp="$venv/.installed-$(sha1sum post/pyproject.toml | cut -c1-12)"
[ -f "$stamp" ] && exit 0
py=${PYTHON:-python3}
if [ ! -x "$venv/bin/python" ]; then
  if ! "$py" -m venv "$venv" 2>/dev/null; then
    # Debian's python3 needs python3-venv for 'python3 -m venv'
    rm -rf "$venv"
    tools/ensure-apt.sh python3-venv
    "$py" -m venv "$venv"
  fi
fi
echo "==> installing the post/ package into $venv"
"$venv/bin/python" -m pip install -q --upgrade pip
"$venv/bin/python" -m pip install -q -e "post[test]"
rm -f "$venv"/.installed-*
touch "$stamp"
