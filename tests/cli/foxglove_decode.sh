#!/usr/bin/env bash
# Recordings that Foxglove decodes, on both vendors: the phantom pipeline (scaling, fusion,
# wrapping, fibres, the source's 240 frames; lossless streams) under msk-launch with every
# service on one vendor and msk-bag recording on the other, then every message of the file
# decoded with Foxglove's own OMG IDL libraries (tests/tools/mcap-validate/decode.mjs:
# @foxglove/omgidl-parser, @foxglove/omgidl-serialization) and compared with what was
# published: the counts per topic (every frame of the source, fused and wrapped; as many
# deformed meshes and fibre sets as wrapping and fibres say they put out), the frame range,
# and the arrays' lengths the phantom gives (8 markers, 2 regions, 1 joint, 3 muscles of one
# line each, the model's mesh vertices as msk-model inspect counts them). Foxglove's 3D scene
# of each recording, written at record time (--foxglove-scene, the Cyclone writers' run) and by
# msk-bag export-scene (both), is checked per frame by scene_counts.mjs against the samples it
# was made from (muscles, fibres, markers, lines of action; a transform per pose). Then the
# real data (the LHDL hip scaled to walking_1.c3d, the trial's first 120 frames, every
# service on one host) recorded with its scene and exported again, both checked the same way.
# Then an old recording (schemas with include guards) that msk-bag filter repairs.
# usage: foxglove_decode.sh BUILD_DIR REPO DOMAIN [DATA_ROOT]
set -euo pipefail
build="$1" repo="$2" domain="$3" data="${4:-$2/../shared/data}"
test_name=foxglove_decode
source "$repo/tests/cli/lib.sh"
launch="$build/bin/msk-launch" decoder="$repo/tests/tools/mcap-validate/decode.mjs"
scene_counts="$repo/tests/tools/mcap-validate/scene_counts.mjs"
command -v node > /dev/null || fail "node not found: Foxglove's libraries cannot run"
[ -d "$(dirname "$decoder")/node_modules/@foxglove/omgidl-serialization" ] ||
  npm ci --prefix "$(dirname "$decoder")" --no-audit --no-fund
readonly frames=240 markers=8 regions=2 muscles=3
vertices=$(($("$build/bin/msk-model" inspect --phantom | sed -n 's/^vertices: \([0-9]*\)$/\1/p' | paste -sd+) ))

field() { # FILE TOPIC KEY -> the number after "KEY": in TOPIC's line
  sed -n "s|^{\"topic\":\"$2\".*\"$3\":\\([0-9]*\\).*|\\1|p" "$1"
}
status_of() { # SERVICE KEY -> from $work/status.json
  sed -n "s|.*\"service\":\"$1\".*\"$2\":\\([0-9]*\\),.*|\\1|p" "$work/status.json"
}
check_scene() { # WHAT FILE: the scene per frame against the samples, by Foxglove's libraries
  node "$scene_counts" "$2" > "$work/scene.json" || fail "$1: the scene does not match: $(cat "$work/scene.json")"
  grep -q '"muscles":{"frames":[1-9][0-9]*,"published":[1-9]' "$work/scene.json" &&
    grep -q '"fibres":{"frames":[1-9][0-9]*,"published":[1-9]' "$work/scene.json" ||
    fail "$1: no muscles or fibres to show: $(cat "$work/scene.json")"
  echo "$test_name: $1: scene $(sed -n 's/.*"per_frame":\({.*}\),"problems".*/\1/p' "$work/scene.json"), as recorded"
}
for writer in cyclone fastdds; do
  reader=$([ "$writer" = cyclone ] && echo fastdds || echo cyclone)
  d=$domain cfg=$ccfg
  [ "$writer" = fastdds ] && d=$((domain + 1)) cfg=$fcfg
  file="$work/$writer.textproto" rec="$work/$writer.mcap"
  scene_flag=$([ "$writer" = cyclone ] && echo ', "--foxglove-scene"' || true)
  cat > "$file" <<END
name: "foxglove-$writer"
domain: $d
bus { vendor: "$writer" stream_mode: "lossless"
      cyclone_config: "$repo/deploy/cyclonedds/loopback.xml" fastdds_config: "$repo/deploy/fastdds/loopback.xml" }
service { name: "scaling" program: "msk-scaling" args: ["--phantom", "--phantom-patient", "--publish", "--quiet"] }
service { name: "recorder" program: "msk-bag" vendor: "$reader" after: "scaling"
          args: ["record", "-o", "$rec", "--regex", "^(model|motion|muscle)/.*", "--quiet"$scene_flag] }
service { name: "fusion" program: "msk-fusion" after: "scaling" args: ["--model-subject", "phantom", "--quiet"] }
service { name: "wrapping" program: "msk-wrapping" after: "scaling" args: ["--model-subject", "phantom", "--quiet"] }
service { name: "fibres" program: "msk-fibres" after: "scaling" args: ["--model-subject", "phantom", "--quiet"] }
service { name: "source" program: "msk-motion-source" finite: true after: ["fusion", "wrapping", "fibres", "recorder"]
          args: ["--phantom", "--wait-subscribers", "2", "--wait-timeout", "60", "--settle", "1", "--quiet"] }
END
  "$launch" run "$file" --log-dir "$work/logs-$writer" --quiet > "$work/launch.out" 2> "$work/launch.err" &
  launcher=$!
  pids+=("$launcher")
  "$launch" wait "$file" --vendor "$writer" --config "$cfg" \
    --timeout 180 --until source.process==done --until "fusion.frames_out==$frames" \
    --until "wrapping.frames_in==$frames" --until 'fibres.frames_out+fibres.frames_dropped==wrapping.frames_out' \
    --until "recorder.frames_in==$((12 + 1 + 3 * frames + muscles * frames))+wrapping.frames_out+fibres.frames_out" \
    > "$work/wait.out" 2> "$work/wait.err" || fail "$writer: the pipeline or the recorder did not finish (wait.err)"
  "$launch" status "$file" --vendor "$writer" --config "$cfg" --json \
    > "$work/status.json"
  kill -TERM "$launcher"
  wait "$launcher" || fail "$writer: msk-launch exited $?"
  node "$decoder" "$rec" > "$work/decoded.json" || fail "$writer: Foxglove's libraries did not decode: $(head -c 2000 "$work/decoded.json")"
  out="$work/decoded.json"
  expect() { # TOPIC KEY VALUE
    [ -n "$3" ] && [ "$(field "$out" "$1" "$2")" = "$3" ] || fail "$writer: $1 $2 is $(field "$out" "$1" "$2"), published $3: $(grep "\"$1\"" "$out")"
  }
  expect motion/markers decoded "$frames"
  expect motion/markers positions $((frames * markers * 3))
  expect motion/markers valid $((frames * markers))
  expect motion/marker_set names "$markers"
  expect motion/regions decoded "$frames"
  expect motion/regions poses $((frames * regions))
  expect motion/joints joints "$frames"
  expect muscle/lines decoded $((frames * muscles))
  expect muscle/lines lines $((frames * muscles))
  expect muscle/mesh decoded "$(status_of wrapping frames_out)"
  expect muscle/fibres decoded "$(status_of fibres frames_out)"
  expect model/meshes vertices $((vertices * 3))
  expect model/muscles decoded "$muscles"
  for t in motion/markers motion/regions muscle/lines; do
    grep -q "^{\"topic\":\"$t\".*\"frames\":\[0,$((frames - 1))\]" "$out" || fail "$writer: $t frames: $(grep "\"$t\"" "$out")"
  done
  echo "$test_name: $writer writers, $reader recorder: Foxglove decoded $(sed -n 's/.*"messages":\([0-9]*\),"failed":0}$/\1/p' "$out") messages, 0 failed, as published"
  [ "$writer" = cyclone ] && check_scene "$writer, recorded with its scene" "$rec"
  "$build/bin/msk-bag" export-scene "$rec" "$work/$writer-scene.mcap" > "$work/export.out" ||
    fail "$writer: msk-bag export-scene failed"
  check_scene "$writer, exported" "$work/$writer-scene.mcap"
done

# The real data: one host, lossless, the trial's first 120 frames; recorded with its scene.
trial="$data/vicon-walking/walking_1.c3d"
[[ -f $trial && -d $data/lhdl-hip ]] || fail "the real data is not in $data"
readonly real_frames=120
file="$work/real.textproto" rec="$work/real.mcap"
cat > "$file" <<END
name: "foxglove-real"
domain: $((domain + 1))
bus { vendor: "cyclone" stream_mode: "lossless" cyclone_config: "$ccfg" fastdds_config: "$fcfg" }
service { name: "scaling" program: "msk-scaling" ready_timeout_s: 900
          args: ["--atlas", "$repo/atlas/lhdl_hip.textproto", "--data-root", "$data", "--static-trial", "$trial",
                 "--mapping", "$repo/atlas/lhdl_vicon_walking_mapping.csv", "--frames", "10", "--hip-centre", "HJC",
                 "--publish", "--quiet"] }
service { name: "recorder" program: "msk-bag" vendor: "fastdds" after: "scaling"
          args: ["record", "-o", "$rec", "--regex", "^(model|motion|muscle)/.*", "--foxglove-scene", "--quiet"] }
service { name: "fusion" program: "msk-fusion" after: "scaling" ready_timeout_s: 120
          args: ["--model-subject", "lhdl_hip_r", "--mapping", "$repo/atlas/lhdl_vicon_walking_mapping.csv",
                 "--cluster", "femur_r=RTHU,RTHD,RTHL,RTHC", "--quiet"] }
service { name: "wrapping" program: "msk-wrapping" after: "scaling" ready_timeout_s: 600
          args: ["--model-subject", "lhdl_hip_r", "--quiet"] }
service { name: "fibres" program: "msk-fibres" after: "scaling" ready_timeout_s: 900
          args: ["--model-subject", "lhdl_hip_r", "--quiet"] }
service { name: "source" program: "msk-motion-source" finite: true after: ["fusion", "wrapping", "fibres", "recorder"]
          args: ["--c3d", "$trial", "--end-frame", "$real_frames", "--wait-subscribers", "2", "--wait-timeout", "60",
                 "--settle", "1", "--quiet"] }
END
"$launch" run "$file" --log-dir "$work/logs-real" --quiet > "$work/launch.out" 2> "$work/launch.err" &
launcher=$!
pids+=("$launcher")
"$launch" wait "$file" --vendor cyclone --config "$ccfg" --timeout 900 --until source.process==done \
  --until "fusion.frames_out==$real_frames" --until "wrapping.frames_in==$real_frames" \
  --until 'fibres.frames_out+fibres.frames_dropped==wrapping.frames_out' \
  --until "recorder.frames_in==$((15 + 7 * real_frames))+wrapping.frames_out+fibres.frames_out" \
  > "$work/wait.out" 2> "$work/wait.err" || fail "real data: the pipeline or the recorder did not finish (wait.err)"
kill -TERM "$launcher"
wait "$launcher" || fail "real data: msk-launch exited $?"
node "$decoder" "$rec" > "$work/decoded.json" || fail "real data: Foxglove's libraries did not decode: $(tail -3 "$work/decoded.json")"
check_scene "real data, recorded with its scene" "$rec"
"$build/bin/msk-bag" export-scene "$rec" "$work/real-scene.mcap" > "$work/export.out" || fail "real data: export-scene failed"
check_scene "real data, exported" "$work/real-scene.mcap"

# An old recording (its schemas with include guards, as msk-bag wrote them before; made by
# @mcap/core's writer): Foxglove decodes none of it, and all of it once msk-bag filter has
# rewritten the schemas.
tools="$(dirname "$decoder")"
node "$tools/old_schemas.mjs" "$work/cyclone.mcap" "$work/old.mcap" > "$work/old.out" || fail "old_schemas.mjs failed"
all="$(sed -n 's/.*"messages":\([0-9]*\),.*/\1/p' "$work/old.out")"
if node "$decoder" "$work/old.mcap" > "$work/old-decoded.json"; then fail "Foxglove decoded a recording with include guards"; fi
grep -q "\"messages\":$all,\"failed\":$all}" "$work/old-decoded.json" || fail "old recording: $(tail -1 "$work/old-decoded.json")"
"$build/bin/msk-bag" filter "$work/old.mcap" -o "$work/fixed.mcap" > "$work/filter.out" || fail "msk-bag filter failed"
node "$decoder" "$work/fixed.mcap" > "$work/fixed-decoded.json" || fail "the filtered recording: $(tail -1 "$work/fixed-decoded.json")"
grep -q "\"messages\":$all,\"failed\":0}" "$work/fixed-decoded.json" || fail "filtered: $(tail -1 "$work/fixed-decoded.json")"
echo "$test_name: an old recording: Foxglove decoded 0 of $all messages, all $all after msk-bag filter"
echo "$test_name: ok"
