#!/usr/bin/env bash
# Installs the Debian/Ubuntu packages magmaflow needs to build, render headless and run its
# window smoke test. Installs only what is missing; without apt-get or root it stops and names
# the packages, so a newcomer knows exactly what to install.
set -euo pipefail

BUILD_PKGS="pkg-config libudev-dev libasound2-dev"
RUN_PKGS="mesa-vulkan-drivers libvulkan1 libegl1 libegl-mesa0 libgl1-mesa-dri xvfb xauth"
PKGS="$BUILD_PKGS $RUN_PKGS"

missing=""
for p in $PKGS; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $p"
  fi
done

if [ -z "$missing" ]; then
  exit 0
fi

if ! command -v apt-get >/dev/null 2>&1; then
  echo "magmaflow needs these system packages:$missing" >&2
  echo "apt-get is not available here; install them with your package manager and run again." >&2
  exit 1
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    SUDO="sudo"
  else
    echo "magmaflow needs these system packages:$missing" >&2
    echo "Run as root or install them: apt-get install$missing" >&2
    exit 1
  fi
fi

echo "Installing system packages:$missing"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
# shellcheck disable=SC2086
$SUDO apt-get install -y -qq --no-install-recommends $missing
