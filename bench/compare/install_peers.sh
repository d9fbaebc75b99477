#!/usr/bin/env bash
# Installs the peer libraries of raycontact-compare from Debian packages (root or sudo).
set -euo pipefail
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends libembree-dev libsimbody-dev libfcl-dev
