#!/bin/sh
# Installs web/node_modules (plotly.js-dist-min, CodeMirror, esbuild,
# playwright-core) with `npm ci` only when it is missing or older than
# package-lock.json. Never downloads a browser: the tests drive Debian's
# /usr/bin/chromium.
set -eu
cd "$(dirname "$0")"
if [ -f node_modules/.package-lock.json ] && [ ! package-lock.json -nt node_modules/.package-lock.json ]; then
  exit 0
fi
echo "web: npm ci"
if command -v flock >/dev/null 2>&1; then
  exec flock .npm-ci.lock npm ci --no-audit --no-fund
fi
exec npm ci --no-audit --no-fund
