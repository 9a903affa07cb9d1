#!/usr/bin/env bash
# Check that a replay.html renders in headless Chromium: the page's script must run and draw
# (it then sets document.title to "… — replay ready" and fills <pre id="status">), and a
# screenshot must show a picture, not a blank page.
#
# Usage: scripts/check-replay.sh REPLAY.html [SCREENSHOT.png]
# Browser: $CHROMIUM, else chromium, chromium-browser or google-chrome on PATH.
# Exit status: 0 rendered, 1 failed check, 2 usage error or no browser.
set -euo pipefail

if [[ $# -lt 1 || $# -gt 2 ]]; then
    echo "usage: $0 REPLAY.html [SCREENSHOT.png]" >&2
    exit 2
fi
html=$1
[[ -f $html ]] || { echo "check-replay: no such file: $html" >&2; exit 2; }
browser=${CHROMIUM:-}
if [[ -z $browser ]]; then
    for b in chromium chromium-browser google-chrome; do
        if command -v "$b" >/dev/null 2>&1; then browser=$(command -v "$b"); break; fi
    done
fi
[[ -n $browser ]] || { echo "check-replay: no chromium found (set CHROMIUM or apt-get install chromium)" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
shot=${2:-$work/replay.png}
url="file://$(realpath "$html")"
# Offline, no first-run or background traffic, throwaway profile.
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run
    --disable-background-networking --disable-component-update --disable-sync
    --disable-dev-shm-usage --hide-scrollbars --window-size=1200,900)

run_browser() { # profile-dir, then extra args
    local profile=$1
    shift
    timeout 90 "$browser" "${flags[@]}" --user-data-dir="$profile" "$@" 2>"$work/stderr.txt"
}

# 1. DOM after the script ran.
run_browser "$(mktemp -d -p "$work")" --virtual-time-budget=5000 --dump-dom "$url" >"$work/dom.html" || {
    echo "check-replay: chromium --dump-dom failed:" >&2
    tail -5 "$work/stderr.txt" >&2
    exit 1
}
if ! grep -q "<title>.*replay ready.*</title>" "$work/dom.html"; then
    echo "check-replay: the page's script did not finish (no 'replay ready' in the title)" >&2
    grep -o "<title>[^<]*</title>" "$work/dom.html" >&2 || true
    exit 1
fi
status=$(grep -o '<pre id="status">[^<]*</pre>' "$work/dom.html" | sed 's/<[^>]*>//g')
paths=$(sed -n 's/.*paths=\([0-9]*\).*/\1/p' <<<"$status")
if [[ -z $paths || $paths -lt 1 ]]; then
    echo "check-replay: nothing was drawn (status: '$status')" >&2
    exit 1
fi
echo "check-replay: script ran: $status"

# 2. Screenshot, and check that it shows something.
run_browser "$(mktemp -d -p "$work")" --virtual-time-budget=5000 --screenshot="$shot" "$url" >/dev/null || {
    echo "check-replay: chromium --screenshot failed:" >&2
    tail -5 "$work/stderr.txt" >&2
    exit 1
}
[[ -s $shot ]] || { echo "check-replay: no screenshot written" >&2; exit 1; }
if command -v python3 >/dev/null 2>&1; then
    python3 - "$shot" <<'PY'
import struct, sys, zlib
data = open(sys.argv[1], "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
pos, idat, w = 8, b"", 0
while pos < len(data):
    n, kind = struct.unpack(">I4s", data[pos:pos + 8])
    body = data[pos + 8:pos + 8 + n]
    if kind == b"IHDR":
        w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
    elif kind == b"IDAT":
        idat += body
    pos += 12 + n
if depth != 8 or ctype not in (2, 6):
    print(f"check-replay: screenshot {w}x{h}, colour type {ctype}: not decoded, size check only")
    sys.exit(0)
bpp = 3 if ctype == 2 else 4
raw, stride = zlib.decompress(idat), w * bpp
prev, rows, i = bytearray(stride), [], 0
for _ in range(h):
    f, line = raw[i], bytearray(raw[i + 1:i + 1 + stride])
    i += 1 + stride
    for x in range(stride):
        a = line[x - bpp] if x >= bpp else 0
        b, c = prev[x], (prev[x - bpp] if x >= bpp else 0)
        if f == 1: line[x] = (line[x] + a) & 255
        elif f == 2: line[x] = (line[x] + b) & 255
        elif f == 3: line[x] = (line[x] + (a + b) // 2) & 255
        elif f == 4:
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    rows.append(bytes(line))
    prev = line
colours, ink, blue = set(), 0, 0
for r in rows[::2]:
    for x in range(0, stride, bpp * 2):
        px = r[x:x + 3]
        colours.add(px)
        if sum(px) < 600: ink += 1
        if px[2] > 140 and px[0] < 90 and px[1] < 150: blue += 1  # SWS blue, #1f77b4
total = len(rows[::2]) * len(range(0, stride, bpp * 2))
print(f"check-replay: screenshot {w}x{h}: {len(colours)} colours, {100 * ink / total:.1f}% ink, {blue} blue samples")
if len(colours) < 16 or ink < total * 0.005 or blue < 20:
    print("check-replay: the screenshot looks blank", file=sys.stderr)
    sys.exit(1)
PY
else
    size=$(stat -c %s "$shot")
    [[ $size -gt 20000 ]] || { echo "check-replay: screenshot only $size bytes: blank?" >&2; exit 1; }
    echo "check-replay: screenshot $size bytes (no python3: size check only)"
fi
echo "check-replay: OK ($shot)"
