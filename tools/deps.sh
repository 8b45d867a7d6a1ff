#!/bin/sh
# deps.sh - make sure the build dependencies are here.
# As root on Debian it installs what is missing; otherwise it names the
# packages and stops. Usage: tools/deps.sh [extra-debian-package...]
set -u
missing=""
pkg-config --version >/dev/null 2>&1 || missing="$missing pkg-config"
pkg-config --exists check 2>/dev/null || missing="$missing check"
pkg-config --exists sndfile 2>/dev/null || missing="$missing libsndfile1-dev"
for extra in "$@"; do
    case "$extra" in
    libsamplerate0-dev) pkg-config --exists samplerate 2>/dev/null || missing="$missing $extra" ;;
    # the tests of --plot check the pictures with these
    librsvg2-bin) command -v rsvg-convert >/dev/null 2>&1 || missing="$missing $extra" ;;
    libxml2-utils) command -v xmllint >/dev/null 2>&1 || missing="$missing $extra" ;;
    *) command -v "$extra" >/dev/null 2>&1 || dpkg -s "$extra" >/dev/null 2>&1 || missing="$missing $extra" ;;
    esac
done
[ -z "$missing" ] && exit 0
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "deps: installing$missing" >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq >&2 && apt-get install -y -qq $missing >&2 && exit 0
    echo "deps: apt-get failed to install:$missing" >&2
    exit 1
fi
echo "deps: missing build dependencies:$missing" >&2
echo "deps: install them with: sudo apt-get install$missing" >&2
exit 1
