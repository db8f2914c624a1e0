#!/usr/bin/env bash
# bench/pipeline/run.sh [--quick] [--shards "1 2 4"] [--soak-minutes M] [--no-soak] [--domain D]
#
# The whole pipeline as processes under msk-launch, live (newest-wins frame streams):
#  - the real-data trial (walking_1.c3d, 1732 frames at 200 Hz, the LHDL hip scaled to its
#    subject once into a bundle that msk-model publishes) on one host (loopback), then across
#    network-namespace hosts: host a the model, the motion source and fusion; hosts w1..wN one
#    wrapping shard each; host f fibres and the recorder of muscle/fibres; with 1, 2 and 4
#    shards, each layout without and with bone impenetrability (--impenetrable);
#  - a soak: the phantom pipeline at 200 Hz for M minutes (default 10) on one host.
# Per run: latency from the source stamp to the fibre set on f (median, p99, per muscle, from
# the recording), muscle-frames reaching the end per muscle and lost, per service the frames
# in/out/dropped and the CPU time per frame put out (from /proc over the streaming window).
# The namespaces share this machine's cores: CPU per muscle-frame is what projects to real
# hosts. Prints one JSON object per line (bench/pipeline/summarise.py); logs to stderr.
# --quick: the phantom instead of the real data, 2 shards only, without impenetrability, a 10 s
# soak (CI runs it).
# Needs root (network namespaces); exit 77 otherwise.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${MSK_BUILD_DIR:-$repo/build}"
data="${MSK_DATA_ROOT:-$repo/../shared/data}"
quick=0 shard_counts="1 2 4" soak_s=600 domain=170 impenetrables="0 1"
while (($#)); do
  case "$1" in
    --quick) quick=1 shard_counts="2" soak_s=10 impenetrables="0"; shift ;;
    -h | --help) sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    --shards) shard_counts=$2; shift 2 ;;
    --soak-minutes) soak_s=$(awk -v m="$2" 'BEGIN { printf "%d", m * 60 }'); shift 2 ;;
    --no-soak) soak_s=0; shift ;;
    --domain) domain=$2; shift 2 ;;
    *) echo "bench/pipeline/run.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
readonly SELF=bench-pipeline TAG=bp
source "$repo/tests/netns/lib.sh"
launch="$build/bin/msk-launch" bag="$build/bin/msk-bag"
summarise=(python3 "$repo/bench/pipeline/summarise.py")
log() { echo "bench-pipeline: $*" >&2; }

if ((quick)); then
  subject=phantom muscles=3
  model_args='"--phantom"'
  source_args='"--phantom", "--rate", "2", "--phantom-frames", "600"'
  frames=600
else
  trial="$data/vicon-walking/walking_1.c3d"
  [[ -f $trial ]] || skip "the real data is not in $data"
  subject=lhdl_hip_r muscles=4 frames=1732
  log "scaling the LHDL hip to the subject of walking_1.c3d once (msk-scaling --bundle)"
  "$build/bin/msk-scaling" --atlas "$repo/atlas/lhdl_hip.textproto" --data-root "$data" --static-trial "$trial" \
    --mapping "$repo/atlas/lhdl_vicon_walking_mapping.csv" --frames 10 --hip-centre HJC \
    --bundle "$work/patient.mskb" --quiet >&2
  model_args="\"$work/patient.mskb\""
  source_args="\"--c3d\", \"$trial\""
  fusion_extra=', "--mapping", "'$repo'/atlas/lhdl_vicon_walking_mapping.csv", "--cluster", "femur_r=RTHU,RTHD,RTHL,RTHC"'
fi

max_shards=1
for n in $shard_counts; do ((n > max_shards)) && max_shards=$n; done
hosts=(a=10.82.0.1 f=10.82.0.2)
for ((i = 1; i <= max_shards; ++i)); do hosts+=("w$i=10.82.0.$((10 + i))"); done
netns_hosts "${hosts[@]}"

# deployment LAYOUT SHARDS IMPENETRABLE: the run's deployment file on stdout. LAYOUT single
# puts every service on this machine's loopback; netns on the namespace hosts.
deployment() {
  local layout=$1 shards=$2 impenetrable=$3 on_a="" on_f="" wrapping="" bus
  local wrap_args='"--model-subject", "'$subject'", "--quiet"'
  ((impenetrable)) && wrap_args+=', "--impenetrable"'
  if [[ $layout == single ]]; then
    bus="cyclone_config: \"$repo/deploy/cyclonedds/loopback.xml\" fastdds_config: \"$repo/deploy/fastdds/loopback.xml\""
    echo 'host { name: "localhost" }'
  else
    bus='cyclone_config: "cyclonedds-${host}.xml" fastdds_config: "fastdds-${host}.xml"'
    on_a='host: "a"' on_f='host: "f"'
    local i list=""
    for h in a f; do echo "host { name: \"$h\" address: \"${ADDR[$h]}\" netns: \"$(ns "$h")\" }"; done
    for ((i = 1; i <= shards; ++i)); do
      echo "host { name: \"w$i\" address: \"${ADDR[w$i]}\" netns: \"$(ns "w$i")\" }"
      list+="${list:+, }\"w$i\""
    done
    wrapping='host: "w1"'
    ((shards > 1)) && wrapping="replicas { shards: $shards hosts: [$list] }"
  fi
  cat <<END
name: "bench-$layout-$shards"
domain: $domain
bus { vendor: "cyclone" $bus }
service { name: "model" program: "msk-model" $on_a args: ["publish", $model_args] ready_timeout_s: 120 }
service { name: "fusion" program: "msk-fusion" $on_a vendor: "fastdds" after: "model"
          args: ["--model-subject", "$subject"${fusion_extra:-}, "--quiet"] }
service { name: "wrapping" program: "msk-wrapping" after: "model" ready_timeout_s: 600 args: [$wrap_args] $wrapping }
service { name: "fibres" program: "msk-fibres" $on_f vendor: "fastdds" after: "model" ready_timeout_s: 900
          args: ["--model-subject", "$subject", "--quiet"] }
service { name: "recorder" program: "msk-bag" $on_f after: "model"
          args: ["record", "-o", "$work/run.mcap", "--topic", "muscle/fibres", "--quiet"] }
service { name: "source" program: "msk-motion-source" $on_a finite: true after: ["fusion", "wrapping", "fibres", "recorder"]
          args: [$source_args, "--wait-subscribers", "1", "--wait-timeout", "60", "--settle", "2", "--linger", "3", "--quiet"] }
END
}

# Where a run is watched from: host f's namespace, or this machine for the single host.
watch() { # LAYOUT VERB ARGS...
  local layout=$1 verb=$2
  shift 2
  if [[ $layout == single ]]; then
    "$launch" "$verb" "$file" --vendor cyclone --config "$repo/deploy/cyclonedds/loopback.xml" "$@"
  else
    ip netns exec "$(ns f)" "$launch" "$verb" "$file" --vendor cyclone --config "$work/cyclonedds-f.xml" "$@"
  fi
}
cpu_ticks() { # status.json -> "service utime+stime" per running process (clock ticks)
  service_pids < "$1" | while read -r name pid; do
    if [[ -r /proc/$pid/stat ]]; then echo "$name $(awk '{ print $14 + $15 }' "/proc/$pid/stat")"; fi
  done
}

run() { # LAYOUT SHARDS IMPENETRABLE
  local layout=$1 shards=$2 impenetrable=$3
  file="$work/$layout-$shards-$impenetrable.textproto"
  deployment "$@" > "$file"
  rm -f "$work/run.mcap"
  log "run: $layout, $shards wrapping shard(s), impenetrable=$impenetrable"
  "$launch" run "$file" --log-dir "$work/logs" --quiet > "$work/launch.out" 2> "$work/launch.err" &
  launcher=$!
  watch "$layout" wait --timeout 1200 --until 'source.frames_out>=1' > /dev/null 2> "$work/wait.err" ||
    fail "$layout run: the source did not start"
  watch "$layout" status --json > "$work/status0.json"
  cpu_ticks "$work/status0.json" > "$work/cpu0.txt"
  watch "$layout" wait --timeout 1200 --until source.process==done > /dev/null 2> "$work/wait.err" ||
    fail "$layout run: the source did not finish"
  watch "$layout" status --json > "$work/status1.json"
  cpu_ticks "$work/status1.json" > "$work/cpu1.txt"
  kill -TERM "$launcher"
  wait "$launcher" || fail "$layout run: msk-launch exited $? (a service failed)"
  launcher=""
  "$bag" frames --json "$work/run.mcap" > "$work/frames.json"
  "${summarise[@]}" run --layout "$layout" --shards "$shards" --impenetrable "$impenetrable" --frames "$frames" \
    --muscles "$muscles" --hz "$(getconf CLK_TCK)" --status0 "$work/status0.json" --status1 "$work/status1.json" \
    --cpu0 "$work/cpu0.txt" --cpu1 "$work/cpu1.txt" --recording "$work/frames.json" --peers "$work/peers.json"
}

for impenetrable in $impenetrables; do
  run single 1 "$impenetrable"
  for n in $shard_counts; do run netns "$n" "$impenetrable"; done
done

# The soak: the phantom at 200 Hz under the launcher on this machine, resident memory every
# 30 s, the fibre sets of the first and the last minute recorded for their latency.
if ((soak_s > 0)); then
  window=$((soak_s >= 180 ? 60 : soak_s / 3))
  file="$work/soak.textproto"
  cat > "$file" <<END
name: "bench-soak"
domain: $((domain + 1))
bus { vendor: "cyclone" cyclone_config: "$repo/deploy/cyclonedds/loopback.xml" fastdds_config: "$repo/deploy/fastdds/loopback.xml" }
service { name: "scaling" program: "msk-scaling" args: ["--phantom", "--phantom-patient", "--publish", "--quiet"] }
service { name: "fusion" program: "msk-fusion" vendor: "fastdds" after: "scaling" args: ["--model-subject", "phantom", "--quiet"] }
service { name: "wrapping" program: "msk-wrapping" after: "scaling" args: ["--model-subject", "phantom", "--quiet"] }
service { name: "fibres" program: "msk-fibres" vendor: "fastdds" after: "scaling" args: ["--model-subject", "phantom", "--quiet"] }
service { name: "source" program: "msk-motion-source" finite: true after: ["fusion", "wrapping", "fibres"]
          args: ["--phantom", "--loop", "--rate", "2", "--frames", "$((soak_s * 200))", "--wait-subscribers", "1",
                 "--wait-timeout", "60", "--settle", "1", "--linger", "3", "--quiet"] }
END
  log "soak: the phantom at 200 Hz for $soak_s s, latency windows of $window s"
  "$launch" run "$file" --log-dir "$work/logs" --quiet > "$work/launch.out" 2> "$work/launch.err" &
  launcher=$!
  watch single wait --timeout 300 --until 'source.frames_out>=1' > /dev/null 2> "$work/wait.err" ||
    fail "soak: the source did not start"
  record_window() { # NAME: muscle/fibres for $window seconds into $work/NAME.mcap
    "$bag" record -o "$work/$1.mcap" --topic muscle/fibres --seconds "$window" --quiet --domain "$((domain + 1))" \
      --config "$repo/deploy/cyclonedds/loopback.xml" >&2
  }
  record_window first &
  recorders=($!)
  : > "$work/rss.txt"
  start=$(date +%s)
  period=$((soak_s >= 180 ? 30 : 5))  # the sampling period of the memory figures
  while :; do
    watch single status --json > "$work/status.json"
    t=$(($(date +%s) - start))
    service_pids ready < "$work/status.json" | while read -r name pid; do
      echo "$t $name $(awk '/VmRSS/ { print $2 }' "/proc/$pid/status" 2>/dev/null || echo 0)"
    done >> "$work/rss.txt"
    grep -q '"service":"source","host":"[a-z0-9]*","process":"done"' "$work/status.json" && break
    # The last window ends before the source does.
    if ((${#recorders[@]} == 1 && t + period >= soak_s - window - 5)); then
      sleep "$((soak_s - window - 5 - t > 0 ? soak_s - window - 5 - t : 0))"
      record_window last &
      recorders+=($!)
    fi
    sleep "$period"
  done
  wait "${recorders[@]}"
  watch single status --json > "$work/status1.json"
  kill -TERM "$launcher"
  wait "$launcher" || fail "soak: msk-launch exited $? (a service failed)"
  launcher=""
  "$bag" frames --json "$work/first.mcap" > "$work/first.json"
  "$bag" frames --json "$work/last.mcap" > "$work/last.json" 2>/dev/null || : > "$work/last.json"
  "${summarise[@]}" soak --seconds "$soak_s" --frames "$((soak_s * 200))" --status "$work/status1.json" --rss "$work/rss.txt" \
    --first "$work/first.json" --last "$work/last.json" --muscles 3
fi
