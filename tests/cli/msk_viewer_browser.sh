#!/usr/bin/env bash
# The muscle view end to end: the whole pipeline on the phantom as processes (scaling, fusion,
# wrapping, fibres on Cyclone DDS, the motion source looping), msk-viewer on Fast DDS, and
# Debian's headless Chromium driven by playwright-core opening the page
# (services/viewer/web/test/viewer_e2e.mjs): it loads, receives the model and frames, the frame
# counter advances, the latency readout is a number, and a screenshot shows the muscles in
# their colours. Then the same page on a replay of a recording of that run (msk-bag).
# Usage: msk_viewer_browser.sh <build-dir> <repo> <domain>
set -euo pipefail
build="$1" repo="$2" domain="$3"
test_name="msk-viewer browser"
# shellcheck source=lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cyc=(--vendor cyclone --domain "$domain" --config "$ccfg")
e2e="$repo/services/viewer/web/test/viewer_e2e.mjs"
bag="$build/services/recorder/node/msk-bag"

# Starts msk-viewer on a free port and sets $url.
start_viewer() {
  "$build/services/viewer/node/msk-viewer" --vendor fastdds --domain "$domain" --config "$fcfg" --port 0 \
    --model-subject phantom > "$work/viewer-$1.log" 2>&1 &
  pids+=($!)
  wait_for grep -q "msk-viewer: serving" "$work/viewer-$1.log" || fail "msk-viewer did not start"
  url="$(sed -n 's/^msk-viewer: serving \([^ ]*\).*/\1/p' "$work/viewer-$1.log")"
}

"$bag" record "${cyc[@]}" -o "$work/run.mcap" --quiet > "$work/record.log" 2>&1 &
recorder=$!
pids+=("$recorder")
start_viewer live
"$build/services/scaling/msk-scaling" --phantom --phantom-patient --quiet --publish "${cyc[@]}" > "$work/scaling.log" 2>&1 &
pids+=($!)
"$build/services/wrapping/node/msk-wrapping" "${cyc[@]}" --model-subject phantom --quiet > "$work/wrapping.log" 2>&1 &
pids+=($!)
"$build/services/fibres/node/msk-fibres" "${cyc[@]}" --model-subject phantom --quiet > "$work/fibres.log" 2>&1 &
pids+=($!)
wait_for grep -q "msk-wrapping: following" "$work/wrapping.log" || fail "msk-wrapping did not get the model"
"$build/services/fusion/node/msk-fusion" "${cyc[@]}" --model-subject phantom --quiet > "$work/fusion.log" 2>&1 &
pids+=($!)
"$build/services/fusion/source/msk-motion-source" --phantom --loop "${cyc[@]}" --wait-subscribers 2 --wait-timeout 120 \
  > "$work/source.log" 2>&1 &
source_pid=$!
pids+=("$source_pid")
echo "msk-viewer browser: live pipeline, page at $url"
node "$e2e" --url "$url" --timeout 120 || fail "the page on the live pipeline"

# The same page on a replay: the run recorded so far, played into a second viewer alone.
kill "$source_pid" 2>/dev/null || true
"$bag" control stop "${cyc[@]}" --wait 30 > "$work/control.log" 2>&1 || fail "the recorder did not stop"
wait "$recorder" || fail "msk-bag record failed"
domain=$((domain + 1))
cyc=(--vendor cyclone --domain "$domain" --config "$ccfg")
start_viewer replay
"$bag" play "$work/run.mcap" "${cyc[@]}" --regex 'model/.*|motion/.*|muscle/.*' --loop --wait-readers 30 \
  > "$work/play.log" 2>&1 &
pids+=($!)
echo "msk-viewer browser: replay of the recording, page at $url"
node "$e2e" --url "$url" --timeout 120 || fail "the page on a replay"
grep " samples in, " "$work/viewer-replay.log" | tail -1
