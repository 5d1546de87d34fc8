#!/usr/bin/env bash
# `travel demo --report` writes the HTML report and one plot per episode, and headless Chromium
# renders it: the summary tables are in the DOM and the plots load (the page's own script
# counts images with naturalWidth > 0 into #plots-loaded). Skipped (exit 77) without chromium.
# TRAVEL_SCREENSHOT_DIR=DIR keeps the screenshot and the DOM there to look at.
set -euo pipefail
travel="$1"; source_dir="$2"
browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then echo "skipped: no chromium on PATH (setup.sh installs Debian's chromium)"; exit 77; fi
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
python3 "$source_dir/tools/demo_world/make_demo_world.py" "$out/world" >/dev/null
"$travel" demo --data "$out/world" --out "$out/run" --report "$out/report" --config "$source_dir/configs/local.yaml"
test -s "$out/report/index.html" || { echo "no index.html"; exit 1; }
plots=$(find "$out/report/plots" -name '*.png' | wc -l)
[ "$plots" -eq 15 ] || { echo "expected 15 plots, found $plots"; exit 1; }

render() {  # headless chromium with a private profile; a hung browser fails the test
  timeout 90 "$browser" --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --no-first-run \
    --user-data-dir="$out/profile" --virtual-time-budget=10000 --window-size=1400,2400 "$@" \
    "file://$out/report/index.html" 2>"$out/chromium.log"
}
render --dump-dom > "$out/dom.html" || { cat "$out/chromium.log"; exit 1; }
render --screenshot="$out/screenshot.png" >/dev/null || { cat "$out/chromium.log"; exit 1; }
python3 - "$out/dom.html" "$out/screenshot.png" <<'PY'
import re, sys
dom = open(sys.argv[1], encoding="utf-8").read()
def rows(table):
    m = re.search(r'<table id="%s">(.*?)</table>' % table, dom, re.S)
    assert m, "no table %s in the rendered DOM" % table
    return len(re.findall(r"<tr", m.group(1)))
assert rows("table2-table") == 3, "Table 2: expected header, demo_house and the average"
assert rows("r2r-table") == 3, "R2R metrics: expected header, demo_house and the overall"
assert len(re.findall(r'<tr data-id="[^"]*" data-scan="demo_house" data-outcome="(success|failure)"', dom)) == 15, \
    "expected 15 episode rows"
loaded = re.search(r'<span id="plots-loaded">(\d+)</span> of <span id="plots-total">(\d+)</span>', dom)
assert loaded, "the page's script did not run (no plots-loaded count)"
# The window is tall enough for every lazily loaded plot: each of the 15 must load.
assert int(loaded.group(2)) == 15, "expected 15 plot images in the page, found %s" % loaded.group(2)
assert int(loaded.group(1)) == 15, "only %s of %s plot images loaded" % loaded.groups()
png = open(sys.argv[2], "rb").read()
assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10000, "the screenshot is not a real PNG"
print("rendered: %s of %s plots loaded, screenshot %d bytes" % (loaded.group(1), loaded.group(2), len(png)))
PY
# The services pipeline writes the same report (the evaluator's summary.json names the data root).
"$travel" run --mode services --data "$out/world" --split val_seen --out "$out/run-services" --report "$out/report-services" \
  --plots failures --config "$source_dir/configs/local.yaml" >/dev/null
grep -q '<table id="table2-table">' "$out/report-services/index.html" || { echo "services: no report"; exit 1; }
grep -q '"data_root"' "$out/run-services/summary.json" || { echo "services: summary.json names no data_root"; exit 1; }
if [ -n "${TRAVEL_SCREENSHOT_DIR:-}" ]; then
  mkdir -p "$TRAVEL_SCREENSHOT_DIR"; cp "$out/screenshot.png" "$out/dom.html" "$TRAVEL_SCREENSHOT_DIR/"
  cp -r "$out/report" "$TRAVEL_SCREENSHOT_DIR/"
fi
