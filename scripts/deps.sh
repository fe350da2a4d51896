#!/bin/sh
# Install jawsim's build and test dependencies from Debian packages.
# Idempotent: does nothing when everything is installed.
set -eu
# With an argument "test": also what only the tests use (Chromium, for the viewer's test;
# Open MPI, for jawsim sweep under mpirun: the build finds it and the test runs it).
PKGS="build-essential cmake pkg-config python3 clang-format libbullet-dev libassimp-dev libfcl-dev libccd-dev libyaml-dev libcjson-dev libnlopt-dev libcmocka-dev libmeshoptimizer-dev libjs-three"
if [ "${1:-}" = "test" ]; then PKGS="$PKGS chromium libopenmpi-dev openmpi-bin"; fi
missing=""
for p in $PKGS; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $p"
  fi
done
if [ -n "$missing" ]; then
  echo "jawsim: installing:$missing"
  SUDO=""
  if [ "$(id -u)" != "0" ]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq $missing
fi
