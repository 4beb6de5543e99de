#!/usr/bin/env bash
# Install every Debian package the project needs (idempotent). Needs root or sudo.
# The list lives in scripts/deps-apt.txt, one package per line; append, never fork a second list.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
mapfile -t pkgs < <(grep -vE '^\s*(#|$)' "$here/deps-apt.txt")
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  echo "deps: installing ${missing[*]}"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
# Node.js and npm: machines of this kind ship Node.js 20 with its own npm (a nodesource build that
# conflicts with Debian's npm package); install Debian's only where there is none.
if ! command -v npm >/dev/null 2>&1 || ! command -v node >/dev/null 2>&1; then
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends nodejs npm
fi
# npm packages for the third-party DBC cross-check (candied), pinned in tests/dbc/package.json.
if [ -f "$here/../tests/dbc/package.json" ] && [ ! -d "$here/../tests/dbc/node_modules/candied" ]; then
  (cd "$here/../tests/dbc" && npm ci --no-audit --no-fund --silent 2>/dev/null || npm install --no-audit --no-fund --silent)
fi
