#!/bin/sh
# Installs the Debian packages tmfreq needs to build, test and plot, when they
# are missing.  As root it calls apt-get; otherwise it prints the command.
# Usage: sh scripts/install-deps.sh [PACKAGE ...]
# (with packages: those instead, e.g. clang libclang-rt-dev for make fuzz)
set -u
PKGS="build-essential pkg-config libgsl-dev liblapacke-dev libcmocka-dev libcsv-dev libmumps-seq-dev gnuplot-nox"
if [ $# -gt 0 ]; then PKGS="$*"; fi
missing=""
for p in $PKGS; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing="$missing $p"
    fi
done
if [ -z "$missing" ]; then
    exit 0
fi
echo "tmfreq: missing Debian packages:$missing" >&2
if [ "$(id -u)" -eq 0 ]; then
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq >&2 || { echo "tmfreq: apt-get update failed" >&2; exit 1; }
    # shellcheck disable=SC2086
    apt-get install -y -qq --no-install-recommends $missing >&2 || {
        echo "tmfreq: apt-get install failed" >&2; exit 1; }
    echo "tmfreq: installed:$missing" >&2
else
    echo "tmfreq: run this as root, then try again:" >&2
    echo "    sudo apt-get install -y$missing" >&2
    exit 1
fi
