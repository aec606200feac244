#!/usr/bin/env bash
# Installs Debian 12 packages, only those that are missing: by default the ones s3d builds and
# runs with, or the packages named (scripts/slurm-deps.sh names the farm test's).
# Runs apt-get (as root, or through password-less sudo) only when something is missing.
# Exit codes: 0 all present (or installed), 1 something is missing and cannot be installed here.
set -euo pipefail

name=${DEPS_NAME:-deps}
if [ $# -gt 0 ]; then
  packages=("$@")
else
  packages=(
    cmake g++ ninja-build pkg-config
    libtbb-dev libopencv-dev libopenimageio-dev openimageio-tools libopenexr-dev openexr
    libcli11-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev
    libavformat-dev libavcodec-dev libavutil-dev libswscale-dev ffmpeg
  )
fi

missing=()
for p in "${packages[@]}"; do
  # dpkg -s also knows removed packages whose config files remain: require "installed".
  status=$(dpkg -s "$p" 2>/dev/null || true)
  grep -qx 'Status: install ok installed' <<<"$status" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "$name: all ${#packages[@]} packages present"
  exit 0
fi

echo "$name: installing ${missing[*]}"
if ! command -v apt-get >/dev/null; then
  echo "$name: no apt-get here; install ${missing[*]} by hand" >&2
  exit 1
fi
apt=(env DEBIAN_FRONTEND=noninteractive apt-get)
if [ "$(id -u)" -ne 0 ]; then
  if ! command -v sudo >/dev/null || ! sudo -n true 2>/dev/null; then
    echo "$name: need root (or password-less sudo) to install: ${missing[*]}" >&2
    exit 1
  fi
  apt=(sudo -n "${apt[@]}")
fi
"${apt[@]}" update
"${apt[@]}" install -y --no-install-recommends "${missing[@]}"
