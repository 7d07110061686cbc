#!/usr/bin/env bash
# Installs the Debian packages Loftsman builds against, only those missing. Idempotent and quick
# when everything is present. Needs root (apt-get) only when something is missing.
set -euo pipefail
pkgs=(cmake ninja-build g++ pkg-config libeigen3-dev nlohmann-json3-dev libcli11-dev libgtest-dev
      libgmock-dev libbenchmark-dev libtbb-dev libocct-foundation-dev libocct-modeling-data-dev
      libocct-modeling-algorithms-dev libocct-data-exchange-dev python3-jsonschema librsvg2-bin clang-format)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "error: missing Debian packages (${missing[*]}); run 'make deps' as root" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The Khronos glTF validator (npm), used by the tests on the .glb export; skipped without npm.
root=$(cd "$(dirname "$0")/.." && pwd)
if command -v npm >/dev/null 2>&1 && [ ! -d "$root/tools/gltf/node_modules/gltf-validator" ]; then
  (cd "$root/tools/gltf" && npm ci --no-audit --no-fund --loglevel=error) ||
    echo "warning: could not install the glTF validator; the .glb validation test will be skipped" >&2
fi
