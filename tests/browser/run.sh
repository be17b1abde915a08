#!/usr/bin/env bash
# The browser test of `froth view`: tests/browser/run.sh FROTH_BIN. Needs Debian's chromium
# (/usr/bin/chromium, or $CHROMIUM) and `npm ci` run in tests/browser. Screenshots go to
# $FROTH_SCREENSHOTS (default target/browser-screenshots/).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
bin="$(realpath "${1:?usage: tests/browser/run.sh FROTH_BIN}")"
chromium="${CHROMIUM:-/usr/bin/chromium}"
[ -x "$bin" ] || { echo "run.sh: $bin is not an executable froth" >&2; exit 2; }
[ -x "$chromium" ] || { echo "run.sh: no chromium at $chromium (apt-get install chromium)" >&2; exit 2; }
[ -d "$here/node_modules/playwright-core" ] || { echo "run.sh: run npm ci in $here first" >&2; exit 2; }
export FROTH_SCREENSHOTS="${FROTH_SCREENSHOTS:-$PWD/target/browser-screenshots}"
exec node "$here/view.mjs" "$bin"
