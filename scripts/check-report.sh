#!/usr/bin/env bash
# Renders DIR/report.html (from `judder report DIR`) in headless Chromium and
# saves screenshots, so that a person can look at the report as a reader sees
# it. Installs Debian's chromium with apt-get when it is missing (as root).
#   scripts/check-report.sh DIR [WIDTH] [HEIGHT]
# Writes DIR/report-screenshot.png (the top of the page, WIDTHxHEIGHT, default
# 1100x1400), DIR/report-full.png (the whole page, WIDTH wide) and, to look
# at one part at a time, DIR/report-screenshots/ID.png for every section and
# every chart of the report (the page with everything else hidden).
# Exit 2 if DIR/report.html is missing, 1 if chromium writes no screenshot.
set -euo pipefail
dir=${1:?usage: scripts/check-report.sh DIR [WIDTH] [HEIGHT]}
width=${2:-1100}
height=${3:-1400}
report=$(cd "$dir" && pwd)/report.html
if [ ! -f "$report" ]; then
    echo "check-report: $report is missing (run: judder report $dir)" >&2
    exit 2
fi

browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then
    echo "check-report: installing Debian's chromium" >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq chromium >/dev/null
    browser=$(command -v chromium)
fi

profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
shoot() { # page output-png width height
    "$browser" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
        --disable-background-networking --disable-component-update --disable-sync \
        --hide-scrollbars --user-data-dir="$profile/chromium" \
        --screenshot="$2" --window-size="$3,$4" "file://$1" >/dev/null 2>&1
    [ -s "$2" ] || { echo "check-report: chromium wrote no screenshot $2" >&2; exit 1; }
    echo "$2"
}
out=$(dirname "$report")
shoot "$report" "$out/report-screenshot.png" "$width" "$height"
# The whole page: the report's height from its charts (each 640 px plus
# caption) and tables, over-estimated from the number of figures and rows.
figures=$(grep -o '<figure' "$report" | wc -l)
rows=$(grep -o '<tr' "$report" | wc -l)
full=$((900 + figures * 760 + rows * 24))
shoot "$report" "$out/report-full.png" "$width" "$full"

# One part at a time: a copy of the page whose style hides everything else.
mkdir -p "$out/report-screenshots"
for id in $(grep -o '<section id="[^"]*"' "$report" | cut -d'"' -f2); do
    [ "$id" = charts ] && continue
    hide="main > section:not(#$id) { display: none }"
    sed "s|</head>|<style>$hide</style></head>|" "$report" >"$profile/$id.html"
    shoot "$profile/$id.html" "$out/report-screenshots/$id.png" "$width" 1800
done
for id in $(grep -o '<figure id="[^"]*"' "$report" | cut -d'"' -f2); do
    hide="main > section:not(#charts), #charts figure:not(#$id) { display: none }"
    sed "s|</head>|<style>$hide</style></head>|" "$report" >"$profile/$id.html"
    shoot "$profile/$id.html" "$out/report-screenshots/$id.png" "$width" 900
done
