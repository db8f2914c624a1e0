#!/usr/bin/env bash
# Foxglove live, on both vendors: the phantom pipeline under msk-launch (the source looping at
# 100 Hz, live streams) with msk-viewer on the other vendor, and Foxglove's own WebSocket
# client (@foxglove/ws-protocol over `ws`; tests/tools/mcap-validate/foxglove_live.mjs)
# connected to the viewer's port with the subprotocol foxglove.websocket.v1:
#   - serverInfo, the 15 channels advertised with their omgidl schemas;
#   - subscribed to foxglove/scene, foxglove/transforms and muscle/fibres, every message decoded
#     by Foxglove's OMG IDL libraries: the rigid parts (bones) first, then muscles, fibres,
#     lines of action and markers; 300 fibre sets; after unsubscribing, no more fibre sets;
#   - a client that stops reading for 2 s is then sent newer frames, skipping the ones between
#     (nothing queued for it), and a text that is not a protocol message is answered with an
#     error status while the connection goes on;
#   - the viewer's /status.json counts the clients gone and the bad message.
# usage: foxglove_live.sh BUILD_DIR REPO DOMAIN PORT
set -euo pipefail
build="$1" repo="$2" domain="$3" port="$4"
test_name=foxglove_live
source "$repo/tests/cli/lib.sh"
launch="$build/bin/msk-launch" client="$repo/tests/tools/mcap-validate/foxglove_live.mjs"
command -v node > /dev/null || fail "node not found: Foxglove's client cannot run"
command -v curl > /dev/null || fail "curl not found"
[ -d "$(dirname "$client")/node_modules/@foxglove/ws-protocol" ] ||
  npm ci --prefix "$(dirname "$client")" --no-audit --no-fund

number() { # FILE KEY...: the value at that key path of the client's JSON line (empty when none)
  node -e 'const o=JSON.parse(require("fs").readFileSync(process.argv[1],"utf8"));let v=o;for(const k of process.argv.slice(2))v=v?.[k];console.log(v??"")' "$@"
}
for services in cyclone fastdds; do
  viewer=$([ "$services" = cyclone ] && echo fastdds || echo cyclone)
  d=$domain p=$port cfg=$ccfg
  [ "$services" = fastdds ] && d=$((domain + 1)) p=$((port + 1)) cfg=$fcfg
  file="$work/$services.textproto"
  cat > "$file" <<END
name: "foxglove-live-$services"
domain: $d
bus { vendor: "$services" cyclone_config: "$ccfg" fastdds_config: "$fcfg" }
service { name: "scaling" program: "msk-scaling" args: ["--phantom", "--phantom-patient", "--publish", "--quiet"] }
service { name: "viewer" program: "msk-viewer" vendor: "$viewer" after: "scaling" port: $p
          args: ["--model-subject", "phantom", "--quiet"] }
service { name: "fusion" program: "msk-fusion" after: "scaling" args: ["--model-subject", "phantom", "--quiet"] }
service { name: "wrapping" program: "msk-wrapping" after: "scaling" args: ["--model-subject", "phantom", "--quiet"] }
service { name: "fibres" program: "msk-fibres" after: "scaling" args: ["--model-subject", "phantom", "--quiet"] }
service { name: "source" program: "msk-motion-source" after: ["fusion", "wrapping", "fibres", "viewer"]
          args: ["--phantom", "--loop", "--quiet"] }
END
  "$launch" run "$file" --log-dir "$work/logs-$services" --quiet > "$work/launch.out" 2> "$work/launch.err" &
  launcher=$!
  pids+=("$launcher")
  "$launch" wait "$file" --vendor "$services" --config "$cfg" --timeout 120 --until 'fibres.frames_out>=30' \
    --until 'viewer.frames_in>=30' > "$work/wait.out" 2> "$work/wait.err" ||
    fail "$services: the pipeline did not start (wait.err)"
  url="ws://127.0.0.1:$p/"
  node "$client" "$url" --topics foxglove/scene,foxglove/transforms,muscle/fibres --messages 300 --seconds 60 \
    > "$work/client.json" || fail "$services: Foxglove's client: $(cat "$work/client.json")"
  out="$work/client.json"
  [ "$(number "$out" protocol)" = foxglove.websocket.v1 ] && [ "$(number "$out" server)" = msk-viewer ] &&
    [ "$(number "$out" advertised)" = 15 ] || fail "$services: handshake: $(cat "$out")"
  [ "$(number "$out" topics foxglove/scene kinds bones)" = 2 ] || fail "$services: bones: $(cat "$out")"
  for kind in muscles fibres lines markers; do
    [ "$(number "$out" topics foxglove/scene kinds $kind)" -gt 0 ] || fail "$services: no $kind in the scene: $(cat "$out")"
  done
  [ "$(number "$out" topics foxglove/transforms decoded)" -gt 0 ] || fail "$services: no transforms: $(cat "$out")"
  [ "$(number "$out" topics muscle/fibres decoded)" -ge 300 ] && [ "$(number "$out" topics muscle/fibres instances)" = 3 ] ||
    fail "$services: fibre sets: $(cat "$out")"
  [ "$(number "$out" after_unsubscribe)" = 0 ] || fail "$services: fibre sets after unsubscribing: $(cat "$out")"
  echo "$test_name: $services services, $viewer viewer: Foxglove's client decoded $(number "$out" topics foxglove/scene decoded) scene updates, $(number "$out" topics muscle/fibres decoded) fibre sets (latency median $(number "$out" topics muscle/fibres latency_median_ms) ms)"

  node "$client" "$url" --topics foxglove/scene,muscle/fibres --messages 200 --seconds 60 --pause-s 2 --garbage \
    > "$work/slow.json" || fail "$services: the slow client: $(cat "$work/slow.json")"
  [ "$(number "$work/slow.json" topics muscle/fibres skipped)" -gt 0 ] ||
    fail "$services: the slow client was sent every frame: $(cat "$work/slow.json")"
  grep -q '"statuses":\["status 2: ' "$work/slow.json" || fail "$services: no error status: $(cat "$work/slow.json")"
  echo "$test_name: $services: a client that stopped reading for 2 s skipped $(number "$work/slow.json" topics muscle/fibres skipped) fibre sets"

  wait_for sh -c "curl -sf http://127.0.0.1:$p/status.json | grep -q '\"foxglove_clients\":0,'" ||
    fail "$services: the viewer still counts clients: $(curl -s "http://127.0.0.1:$p/status.json")"
  kill -TERM "$launcher"
  wait "$launcher" || fail "$services: msk-launch exited $?"
done
echo "$test_name: ok"
