#!/usr/bin/env bash
# Renders DIR/report.html (from `judder report DIR`) in headless Chromium and
# saves screenshots, so that a person can look at the report as a reader sees
# it. Installs Debian's chromium with apt-get when it is missing (as root).
#   scripts/check-report.sh DIR [WIDTH] [HEIGHT]
# Writes DIR/report-screenshot.png (the top of the page, WIDTHxHEIGHT, default
# 1100x1400), DIR/report-full.png (the whole page, WIDTH wide: its height is
# measured by Chromium itself, and the script checks that the bottom of the
# last section is inside the picture; a page taller than one screenshot is
# also cut into DIR/report-full-K.png tiles) and, to look at one part at a
# time, DIR/report-screenshots/ID.png for every section and every chart of
# the report (the page with everything else hidden, each as tall as it is).
# Exit 2 if DIR/report.html is missing, 1 if chromium writes no screenshot or
# a screenshot misses the end of what it should show.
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
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run
    --disable-background-networking --disable-component-update --disable-sync
    --hide-scrollbars --user-data-dir="$profile/chromium")

shoot() { # page output-png width height
    rm -f "$2"
    "$browser" "${flags[@]}" --screenshot="$2" --window-size="$3,$4" "file://$1" >/dev/null 2>&1 || true
    [ -s "$2" ] || { echo "check-report: chromium wrote no screenshot $2" >&2; exit 1; }
    echo "$2"
}

# The height of a PNG, from its IHDR chunk (bytes 20-23, big-endian).
png_height() {
    od -An -tu1 -j20 -N4 "$1" | awk '{ print $1 * 16777216 + $2 * 65536 + $3 * 256 + $4 }'
}

# Measures a page at WIDTH as Chromium lays it out: a copy with a script at
# its end that writes the document's height and the bottom of its last
# visible part into the DOM, which --dump-dom prints. Prints "HEIGHT BOTTOM ID".
measure() { # page
    local copy="$profile/measure.html"
    sed 's~</body>~<script>(function(){var b=document.body,d=document.documentElement;var parts=[].slice.call(document.querySelectorAll("main > section, #charts figure")).filter(function(e){return e.offsetParent!==null});var last=parts[parts.length-1]||b;b.setAttribute("data-measured",Math.ceil(d.scrollHeight)+" "+Math.ceil(last.getBoundingClientRect().bottom+window.scrollY)+" "+(last.id||"body"));})();</script></body>~' \
        "$1" >"$copy"
    "$browser" "${flags[@]}" --window-size="$width,900" --dump-dom "file://$copy" 2>/dev/null |
        grep -o 'data-measured="[^"]*"' | head -1 | cut -d'"' -f2
}

# A screenshot of the whole of `page`, as tall as Chromium lays it out plus a
# margin; fails unless the bottom of its last part is in the picture.
shoot_whole() { # page output-png
    local measured page_height bottom last
    measured=$(measure "$1")
    if [ -z "$measured" ]; then
        echo "check-report: chromium could not measure $1" >&2
        exit 1
    fi
    read -r page_height bottom last <<<"$measured"
    local tall=$((page_height + 40))
    shoot "$1" "$2" "$width" "$tall" >/dev/null
    local got
    got=$(png_height "$2")
    if [ "$got" -lt "$bottom" ]; then
        echo "check-report: $2 is $got px tall, but the last part ($last) ends at $bottom px" >&2
        exit 1
    fi
    echo "$2 ($width x $got px; the last part, $last, ends at $bottom px)"
}

out=$(dirname "$report")
shoot "$report" "$out/report-screenshot.png" "$width" "$height"
shoot_whole "$report" "$out/report-full.png"

# The whole page again in tiles of at most 8000 px (a very tall screenshot
# is hard to look at, and some viewers refuse it): the page shifted up.
rm -f "$out"/report-full-[0-9]*.png
read -r page_height _ _ <<<"$(measure "$report")"
tile=8000
if [ "$page_height" -gt "$tile" ]; then
    k=0
    for ((top = 0; top < page_height; top += tile)); do
        k=$((k + 1))
        sed "s|</head>|<style>body { margin-top: -${top}px }</style></head>|" "$report" >"$profile/tile.html"
        shoot "$profile/tile.html" "$out/report-full-$k.png" "$width" "$tile" >/dev/null
        echo "$out/report-full-$k.png (from ${top} px)"
    done
fi

# One part at a time: a copy of the page whose style hides everything else,
# each screenshot as tall as that part.
mkdir -p "$out/report-screenshots"
rm -f "$out"/report-screenshots/*.png
for id in $(grep -o '<section id="[^"]*"' "$report" | cut -d'"' -f2); do
    [ "$id" = charts ] && continue
    hide="main > section:not(#$id) { display: none }"
    sed "s|</head>|<style>$hide</style></head>|" "$report" >"$profile/$id.html"
    shoot_whole "$profile/$id.html" "$out/report-screenshots/$id.png"
done
for id in $(grep -o '<figure id="[^"]*"' "$report" | cut -d'"' -f2); do
    hide="main > section:not(#charts), #charts figure:not(#$id) { display: none }"
    sed "s|</head>|<style>$hide</style></head>|" "$report" >"$profile/$id.html"
    shoot_whole "$profile/$id.html" "$out/report-screenshots/$id.png"
done
