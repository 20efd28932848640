#!/usr/bin/env bash
# Installs every Debian 12 package Vigil needs to build, test and run. Idempotent.
set -euo pipefail
packages=(
  cmake ninja-build g++ pkg-config clang-format
  catch2                      # unit tests (Catch2 v2, through ctest)
  libopencv-dev               # camera-model oracle (cv::projectPoints); detectors later
  libeigen3-dev               # small linear algebra
  libgeographiclib-dev        # geodesy: azimuthal equidistant frame, geocentric
  libgdal-dev gdal-bin        # DEMs and GIS layers (host only)
  libproj-dev                 # CRS transformations behind GDAL
  libsqlite3-dev sqlite3      # the map store
  libzstd-dev                 # layer compression
  libsodium-dev               # layer checksums (BLAKE2b), signatures later
  libtomlplusplus-dev         # site files
  nlohmann-json3-dev          # JSON output
  libcli11-dev                # command lines
  gnuplot-nox                 # observer quality graphs of the evaluation
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""; [ "$(id -u)" = 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
