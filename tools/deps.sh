#!/usr/bin/env bash
# make deps: install what is missing, nothing else. Idempotent: a second run changes nothing.
#  - Debian packages with apt-get (as root, or through sudo when not root)
#  - the project venv (.venv) with the Python packages of tools/requirements.txt
set -euo pipefail
cd "$(dirname "$0")/.."

PKGS=(build-essential cmake pkg-config check liblcm-dev liblcm-bin liblcm-java libglib2.0-dev
      libode-dev liburdfdom-dev liburdfdom-tools libosmesa6-dev libglu1-mesa-dev libpng-dev
      libeigen3-dev python3-venv default-jdk-headless iproute2 util-linux)

missing=()
for p in "${PKGS[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "deps: installing Debian packages: ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "deps: not root and no sudo: install ${missing[*]} as root" >&2; exit 1; }
    sudo_cmd=(sudo)
  fi
  "${sudo_cmd[@]}" apt-get update -q
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${missing[@]}"
fi

# Debian's python3 (python3-venv is its venv module); fall back to whatever python3 is first on PATH.
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
stamp=.venv/.requirements-installed
if [ ! -x .venv/bin/python ] || [ ! -f "$stamp" ] || ! cmp -s tools/requirements.txt "$stamp"; then
  echo "deps: creating the project venv (.venv) from tools/requirements.txt"
  [ -x .venv/bin/python ] || "$PY" -m venv .venv
  .venv/bin/python -m pip install -q --disable-pip-version-check -r tools/requirements.txt
  cp tools/requirements.txt "$stamp"
fi
.venv/bin/python -c "import numpy, matplotlib, lcm" || { echo "deps: the venv lacks numpy/matplotlib/lcm" >&2; exit 1; }
