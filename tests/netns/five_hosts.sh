#!/usr/bin/env bash
# five_hosts.sh BUILD_DIR REPO DOMAIN DATA_ROOT
#
# The real-data trial across five hosts: five network namespaces on one bridge (unicast
# discovery, each host's vendor configs naming its own address and its peers), one deployment
# file run by msk-launch with lossless frame streams (bus { stream_mode: "lossless" }):
#   a: msk-scaling (the LHDL hip scaled to the subject of walking_1.c3d) and the motion source
#      (that trial's 1732 frames at 200 Hz);
#   b: msk-fusion (Fast DDS), writing its .mot;
#   c: wrapping shard 1 of 2 (Cyclone DDS);
#   d: wrapping shard 2 of 2 and msk-fibres (Fast DDS);
#   e: the recorder (motion/markers, regions, joints, muscle/lines), a recorder of the model and
#      the marker set, and the viewer.
# Checked: every frame fused, every muscle's lines of action on every frame in the recording
# on e, a fibre set of every muscle for every frame on d (lossless: 1732 x 4), the fusion .mot identical to the one of a
# single-host run of the same trial (scaling, fusion and source on this machine's loopback),
# and every message of the recording (model, markers, poses, joint centres, lines) decoded by
# Foxglove's OMG IDL libraries (tests/tools/mcap-validate/decode.mjs).
# Exit 77 (skip) when not root, namespaces are unavailable or the data is missing;
# MSK_NETNS_REQUIRED=1 fails instead.
set -euo pipefail
readonly SELF=five_hosts TAG=fh
[[ $# -eq 4 ]] || { echo "usage: $0 BUILD_DIR REPO DOMAIN DATA_ROOT" >&2; exit 2; }
build=$1 repo=$2 domain=$3 data=$4
launch="$build/bin/msk-launch" bag="$build/bin/msk-bag"
source "$repo/tests/netns/lib.sh"
trial="$data/vicon-walking/walking_1.c3d"
[[ -f $trial && -d $data/lhdl-hip ]] || skip "the real data is not in $data"
readonly frames=1732 muscles=4 subject=lhdl_hip_r

scaling_args='"--atlas", "'$repo'/atlas/lhdl_hip.textproto", "--data-root", "'$data'",
              "--static-trial", "'$trial'", "--mapping", "'$repo'/atlas/lhdl_vicon_walking_mapping.csv",
              "--frames", "10", "--hip-centre", "HJC", "--publish", "--quiet"'
fusion_args='"--model-subject", "'$subject'", "--mapping", "'$repo'/atlas/lhdl_vicon_walking_mapping.csv",
             "--cluster", "femur_r=RTHU,RTHD,RTHL,RTHC", "--quiet"'
# $1 deployment name, $2 its domain, $3 and $4 where scaling and fusion run ("host: ...").
common_services() {
  cat <<END
name: "$1"
domain: $2
service { name: "scaling" program: "msk-scaling" $3 args: [$scaling_args] ready_timeout_s: 900 }
service { name: "fusion" program: "msk-fusion" $4 vendor: "fastdds" after: "scaling" ready_timeout_s: 120
          args: [$fusion_args, "--write-mot", "$work/$1.mot"] }
END
}

# The single-host run: one host (this machine), loopback configs, the same trial losslessly.
reference="$work/single.textproto"
{
  common_services single $((domain + 1)) "" ""
  cat <<END
bus { stream_mode: "lossless" cyclone_config: "$repo/deploy/cyclonedds/loopback.xml" fastdds_config: "$repo/deploy/fastdds/loopback.xml" }
host { name: "localhost" }
service { name: "source" program: "msk-motion-source" finite: true after: "fusion"
          args: ["--c3d", "$trial", "--wait-subscribers", "1", "--wait-timeout", "60", "--quiet"] }
END
} > "$reference"
"$launch" run "$reference" --log-dir "$work/logs-single" --quiet > "$work/single.out" 2> "$work/single.err" &
launcher=$!
"$launch" wait "$reference" --vendor cyclone --config "$repo/deploy/cyclonedds/loopback.xml" --timeout 1200 \
  --until source.process==done --until "fusion.frames_out==$frames" > "$work/wait-single.out" 2> "$work/wait-single.err" ||
  fail "the single-host run did not fuse every frame"
kill -TERM "$launcher"
wait "$launcher" || fail "the single-host launcher exited $?"
launcher=""
[[ -s $work/single.mot ]] || fail "the single-host fusion wrote no .mot"

netns_hosts a=10.81.0.1 b=10.81.0.2 c=10.81.0.3 d=10.81.0.4 e=10.81.0.5
deployment="$work/hosts.textproto"
{
  common_services hosts "$domain" 'host: "a"' 'host: "b"'
  cat <<END
bus { vendor: "cyclone" stream_mode: "lossless" cyclone_config: "cyclonedds-\${host}.xml" fastdds_config: "fastdds-\${host}.xml" }
host { name: "a" address: "${ADDR[a]}" netns: "$(ns a)" }
host { name: "b" address: "${ADDR[b]}" netns: "$(ns b)" }
host { name: "c" address: "${ADDR[c]}" netns: "$(ns c)" }
host { name: "d" address: "${ADDR[d]}" netns: "$(ns d)" }
host { name: "e" address: "${ADDR[e]}" netns: "$(ns e)" }
service { name: "wrapping-1" program: "msk-wrapping" host: "c" after: "scaling" ready_timeout_s: 600
          args: ["--model-subject", "$subject", "--shard", "1/2", "--quiet"] }
service { name: "wrapping-2" program: "msk-wrapping" host: "d" vendor: "fastdds" after: "scaling" ready_timeout_s: 600
          args: ["--model-subject", "$subject", "--shard", "2/2", "--quiet"] }
service { name: "fibres" program: "msk-fibres" host: "d" vendor: "fastdds" after: "scaling" ready_timeout_s: 900
          args: ["--model-subject", "$subject", "--quiet"] }
service { name: "recorder" program: "msk-bag" host: "e" after: "scaling" ready_timeout_s: 60
          args: ["record", "-o", "$work/run.mcap", "--topic", "motion/markers", "--topic", "motion/regions",
                 "--topic", "motion/joints", "--topic", "muscle/lines", "--quiet"] }
service { name: "model-recorder" program: "msk-bag" host: "e" vendor: "fastdds" after: "scaling" ready_timeout_s: 60
          args: ["record", "-o", "$work/model.mcap", "--regex", "^model/.*", "--topic", "motion/marker_set", "--quiet"] }
service { name: "viewer" program: "msk-viewer" host: "e" vendor: "fastdds" port: 8080
          args: ["--model-subject", "$subject", "--quiet"] }
service { name: "source" program: "msk-motion-source" host: "a" finite: true
          after: ["fusion", "wrapping-1", "wrapping-2", "fibres", "recorder", "model-recorder", "viewer"]
          args: ["--c3d", "$trial", "--wait-subscribers", "2", "--wait-timeout", "60", "--settle", "2", "--quiet"] }
END
} > "$deployment"
"$launch" check "$deployment" > "$work/check.out" || fail "check refused the deployment: $(cat "$work/check.out")"
"$launch" run "$deployment" --log-dir "$work/logs" --quiet > "$work/launch.out" 2> "$work/launch.err" &
launcher=$!
ip netns exec "$(ns e)" "$launch" wait "$deployment" --vendor cyclone --config "$work/cyclonedds-e.xml" --timeout 1500 \
  --until source.process==done --until "fusion.frames_out==$frames" \
  --until "wrapping-1.frames_in==$frames" --until "wrapping-2.frames_in==$frames" \
  --until "recorder.frames_in==$((frames * (muscles + 3)))" --until "fibres.frames_out==$((frames * muscles))" \
  --json > "$work/wait.out" 2> "$work/wait.err" ||
  fail "the pipeline across five hosts did not carry every frame"
ip netns exec "$(ns e)" "$launch" status "$deployment" --vendor cyclone --config "$work/cyclonedds-e.xml" --json \
  > "$work/status.json"
for row in '"service":"fusion","host":"b"' '"service":"wrapping-1","host":"c"' '"service":"wrapping-2","host":"d"' \
  '"service":"fibres","host":"d"' '"service":"recorder","host":"e"' '"service":"viewer","host":"e"'; do
  grep -q "$row,\"process\":\"ready\"" "$work/status.json" || fail "not ready: $row: $(cat "$work/status.json")"
done
fibre_sets=$(sed -n 's/.*"service":"fibres","host":"d".*"frames_out":\([0-9]*\),.*/\1/p' "$work/status.json")
# Lossless: every muscle's surface of every frame deformed on c and d, and its fibres on d.
((${fibre_sets:-0} == frames * muscles)) || fail "$fibre_sets of $((frames * muscles)) fibre sets on host d: $(cat "$work/status.json")"
kill -TERM "$launcher"
wait "$launcher" || fail "msk-launch exited $? (a service failed)"
launcher=""

"$bag" frames --json "$work/run.mcap" > "$work/frames.json"
coverage() { # topic instance -> "first last missing"
  sed -n "s|.*\"topic\":\"$1\",\"instance\":\"$2\".*\"first\":\([0-9]*\),\"last\":\([0-9]*\),\"missing\":\([0-9]*\),.*|\1 \2 \3|p" \
    "$work/frames.json"
}
[[ $(coverage motion/regions "$subject") == "0 $((frames - 1)) 0" ]] ||
  fail "poses on e are not every frame: $(cat "$work/frames.json")"
lines=0
while read -r instance; do
  [[ $(coverage muscle/lines "$instance") == "0 $((frames - 1)) 0" ]] ||
    fail "the lines of $instance on e are not every frame: $(cat "$work/frames.json")"
  lines=$((lines + 1))
done < <(sed -n 's|.*"topic":"muscle/lines","instance":"\([^"]*\)".*|\1|p' "$work/frames.json")
((lines == muscles)) || fail "lines of $lines muscles recorded, not $muscles: $(cat "$work/frames.json")"
# The recording (the model, the markers, poses, joint centres and lines) as Foxglove decodes it.
decoder="$repo/tests/tools/mcap-validate/decode.mjs"
[[ -d $(dirname "$decoder")/node_modules/@foxglove/omgidl-serialization ]] ||
  npm ci --prefix "$(dirname "$decoder")" --no-audit --no-fund >&2
node "$decoder" "$work/run.mcap" > "$work/decoded.json" ||
  fail "Foxglove's libraries did not decode the recording: $(head -c 2000 "$work/decoded.json")"
node "$decoder" "$work/model.mcap" > "$work/decoded-model.json" ||
  fail "Foxglove's libraries did not decode the model: $(head -c 2000 "$work/decoded-model.json")"
grep -q '^{"topic":"model/meshes",.*"failed":0,' "$work/decoded-model.json" ||
  fail "no model meshes decoded: $(cat "$work/decoded-model.json")"
for t in motion/markers motion/regions motion/joints; do
  grep -q "^{\"topic\":\"$t\".*\"decoded\":$frames,\"failed\":0,.*\"frames\":\[0,$((frames - 1))\]" "$work/decoded.json" ||
    fail "Foxglove decoded $t as: $(grep "\"$t\"" "$work/decoded.json")"
done
grep -q "^{\"topic\":\"muscle/lines\".*\"decoded\":$((frames * muscles)),\"failed\":0," "$work/decoded.json" ||
  fail "Foxglove decoded muscle/lines as: $(grep '"muscle/lines"' "$work/decoded.json")"
cmp -s "$work/single.mot" "$work/hosts.mot" ||
  fail "the fusion .mot of five hosts differs from the single-host run: $(diff "$work/single.mot" "$work/hosts.mot" | head -5)"
echo "$SELF: Foxglove's libraries decoded the recordings' $(($(sed -n 's/.*"messages":\([0-9]*\),"failed":0}$/\1/p' "$work/decoded.json" "$work/decoded-model.json" | paste -sd+))) messages, 0 failed"
echo "$SELF: $frames frames of walking_1.c3d across five hosts: every frame fused on b, every one of the $muscles muscles' lines on every frame recorded on e ($(sed -n 's|.*"topic":"muscle/lines".*"latency_median_ms":\([0-9.]*\),.*|\1|p' "$work/frames.json" | tr '\n' ' ')ms median), $fibre_sets fibre sets on d; the .mot is byte for byte the single-host run's ($(wc -l < "$work/hosts.mot") lines)"
echo "$SELF: ok"
