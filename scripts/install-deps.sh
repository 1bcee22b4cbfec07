#!/usr/bin/env bash
# Installs robosolve's build and test dependencies from Debian packages, skipping what is present;
# arguments are extra packages to install the same way.
set -euo pipefail
pkgs=(cmake g++ make pkg-config libeigen3-dev libginac-dev libcli11-dev libfmt-dev nlohmann-json3-dev
      catch2 libboost-dev libbenchmark-dev python3-jsonschema python3-sympy texlive-latex-base)
pkgs+=("$@")  # extra packages a script needs (scripts/fuzz.sh: clang-14 libclang-rt-14-dev)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  echo "installing: ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
