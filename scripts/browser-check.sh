#!/usr/bin/env bash
# Renders a local HTML file in headless Chromium and prints the DOM after its scripts ran.
#
#   scripts/browser-check.sh HTML_FILE > dom.html
#
# For the report tests: a test renders a report, then greps the dumped DOM for what the
# page's own scripts wrote (e.g. <body data-check="ok:3">). Uses the Debian package
# `chromium` (scripts/install-deps.sh). No network: every host name resolves to nothing,
# other requests go to a dead proxy on loopback, the page is opened as file://.
# A private profile in a temp dir is removed afterwards.
# Exit 0 with the DOM on stdout; non-zero with the reason (and Chromium's stderr) on stderr.
# Env:
#   BROWSER_CHECK_BUDGET_MS  virtual time the page's timers may use, default 5000
#   BROWSER_CHECK_TIMEOUT    wall-clock limit in seconds, default 60
#   BROWSER_CHECK_VERBOSE=1  also pass Chromium's stderr through on success
#   CHROMIUM                 browser binary, default: chromium (or chromium-browser)
set -uo pipefail

PROG="browser-check"
die() { echo "$PROG: ERROR: $*" >&2; exit 1; }

[ $# -eq 1 ] || { echo "usage: $0 HTML_FILE   (prints the DOM after scripts ran)" >&2; exit 2; }
html="$1"
[ -f "$html" ] || die "no such file: $html"
[ -r "$html" ] || die "cannot read: $html"
html="$(cd "$(dirname "$html")" && pwd -P)/$(basename "$html")"

browser="${CHROMIUM:-}"
if [ -z "$browser" ]; then
  for b in chromium chromium-browser; do
    if command -v "$b" >/dev/null 2>&1; then browser="$b"; break; fi
  done
fi
if [ -z "$browser" ] || ! command -v "$browser" >/dev/null 2>&1; then
  die "headless Chromium not found: install the Debian package 'chromium' (scripts/install-deps.sh)"
fi

budget="${BROWSER_CHECK_BUDGET_MS:-5000}"
limit="${BROWSER_CHECK_TIMEOUT:-60}"

tmp="$(mktemp -d "${TMPDIR:-/tmp}/browser-check.XXXXXX")" || die "cannot create a temp dir"
cleanup() { rm -rf "$tmp"; }
trap cleanup EXIT
trap 'exit 130' INT TERM

# file:// URL, percent-encoding what a path may hold that a URL may not
url="file://$(printf '%s' "$html" | sed -e 's/%/%25/g' -e 's/ /%20/g' -e 's/#/%23/g' -e 's/?/%3F/g')"

# shellcheck disable=SC2054  # the commas are inside values
args=(
  --headless
  --disable-gpu
  --user-data-dir="$tmp/profile"
  --no-first-run --no-default-browser-check
  --disable-extensions --disable-sync --disable-default-apps
  --disable-background-networking --disable-component-update
  --disable-dev-shm-usage
  --mute-audio
  --window-size=1280,1024
  # no network: names resolve to nothing, and anything else goes to a closed loopback port
  "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE localhost"
  --proxy-server=http://127.0.0.1:9
  --virtual-time-budget="$budget"
  --dump-dom
)
# Chromium refuses to run as root without this (its sandbox needs user namespaces)
if [ "$(id -u)" -eq 0 ]; then args+=(--no-sandbox); fi

# HOME and XDG dirs in the temp dir too: nothing is written to the user's profile
HOME="$tmp" XDG_CONFIG_HOME="$tmp/config" XDG_CACHE_HOME="$tmp/cache" \
  timeout --kill-after=5 "$limit" "$browser" "${args[@]}" "$url" \
  >"$tmp/dom.html" 2>"$tmp/stderr.txt" </dev/null
rc=$?

show_stderr() {
  echo "---- chromium stderr (last lines, dbus noise left out) ----" >&2
  grep -v -E 'dbus/(bus|object_proxy)\.cc' "$tmp/stderr.txt" | tail -n 30 >&2
  echo "----" >&2
}

if [ $rc -eq 124 ] || [ $rc -eq 137 ]; then
  show_stderr
  die "chromium did not finish within ${limit}s rendering $html"
fi
if [ $rc -ne 0 ]; then
  show_stderr
  die "chromium ($browser) exited with status $rc rendering $html"
fi
if ! grep -q '<' "$tmp/dom.html"; then
  show_stderr
  die "chromium printed no DOM for $html"
fi
if [ "${BROWSER_CHECK_VERBOSE:-0}" = 1 ]; then cat "$tmp/stderr.txt" >&2; fi
cat "$tmp/dom.html"
