#!/usr/bin/env bash
# Installs the Debian 12 packages that s3d builds and runs with, only those that are missing.
# Runs apt-get (as root, or through sudo) only when something is missing.
set -euo pipefail

packages=(
  cmake g++ ninja-build pkg-config
  libtbb-dev libopencv-dev libopenimageio-dev openimageio-tools libopenexr-dev openexr
  libcli11-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev
)

missing=()
for p in "${packages[@]}"; do
  # dpkg -s also knows removed packages whose config files remain: require "installed".
  status=$(dpkg -s "$p" 2>/dev/null || true)
  grep -qx 'Status: install ok installed' <<<"$status" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "deps: installing ${missing[*]}"
apt=(env DEBIAN_FRONTEND=noninteractive apt-get)
if [ "$(id -u)" -ne 0 ]; then
  if ! command -v sudo >/dev/null; then
    echo "deps: need root (or sudo) to install: ${missing[*]}" >&2
    exit 1
  fi
  apt=(sudo "${apt[@]}")
fi
"${apt[@]}" update
"${apt[@]}" install -y --no-install-recommends "${missing[@]}"
