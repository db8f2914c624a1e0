#!/usr/bin/env bash
# link_down.sh BUILD_DIR REPO DOMAIN
#
# A network fault mid-stream: two namespace hosts joined by a veth pair (unicast discovery),
# scaling, the motion source (the phantom's walk looped, live at 100 Hz) and a recorder of
# motion/regions on host a, msk-fusion (Fast DDS) on host b. Host b's link goes down for 5 s
# (longer than the 2 s participant lease: each side takes the other for gone) and comes back.
# Checked: no process was restarted or died, frames flow again to the end of the stream, the
# gap is reported (fusion's frames_missed; the recording's missing range on a covers it), and
# the services' resident memory after the fault is printed beside the figure before it.
# Exit 77 (skip) when not root or namespaces are unavailable; MSK_NETNS_REQUIRED=1 fails instead.
set -euo pipefail
readonly SELF=link_down TAG=ld
[[ $# -eq 3 ]] || { echo "usage: $0 BUILD_DIR REPO DOMAIN" >&2; exit 2; }
build=$1 repo=$2 domain=$3
launch="$build/bin/msk-launch" bag="$build/bin/msk-bag"
source "$repo/tests/netns/lib.sh"
netns_hosts a=10.80.0.1 b=10.80.0.2
frames=2000
deployment="$work/link.textproto"
cat > "$deployment" <<END
name: "link"
domain: $domain
bus { vendor: "cyclone" cyclone_config: "cyclonedds-\${host}.xml" fastdds_config: "fastdds-\${host}.xml" }
host { name: "a" address: "${ADDR[a]}" netns: "$(ns a)" }
host { name: "b" address: "${ADDR[b]}" netns: "$(ns b)" }
service { name: "scaling" program: "msk-scaling" host: "a"
          args: ["--phantom", "--phantom-patient", "--publish", "--quiet"] ready_timeout_s: 30 }
service { name: "recorder" program: "msk-bag" host: "a" after: "scaling"
          args: ["record", "-o", "$work/run.mcap", "--topic", "motion/regions", "--quiet"] ready_timeout_s: 30 }
service { name: "fusion" program: "msk-fusion" host: "b" vendor: "fastdds" after: "scaling" ready_timeout_s: 30
          args: ["--model-subject", "phantom", "--quiet"] restart { policy: ON_FAILURE } }
service { name: "source" program: "msk-motion-source" host: "a" finite: true after: ["fusion", "recorder"]
          args: ["--phantom", "--loop", "--frames", "$frames", "--wait-subscribers", "1", "--wait-timeout", "60",
                 "--settle", "1", "--linger", "3", "--quiet"] }
END
"$launch" check "$deployment" > "$work/check.out" || fail "check refused the deployment: $(cat "$work/check.out")"
"$launch" run "$deployment" --log-dir "$work/logs" --quiet > "$work/launch.out" 2> "$work/launch.err" &
launcher=$!
wait_until() {
  ip netns exec "$(ns a)" "$launch" wait "$deployment" --vendor cyclone --config "$work/cyclonedds-a.xml" \
    --timeout "$1" "${@:2}" >> "$work/wait.out" 2>> "$work/wait.err"
}
rss() { # "service=kB ..." of every running service, pids from the launcher's rows
  ip netns exec "$(ns a)" "$launch" status "$deployment" --vendor cyclone --config "$work/cyclonedds-a.xml" --json |
    service_pids ready | while read -r name pid; do echo -n "$name=$(awk '/VmRSS/ {print $2}' "/proc/$pid/status" 2>/dev/null)kB "; done
}
wait_until 120 --until 'source.frames_out>=400' --until 'fusion.frames_out>=350' || fail "the stream did not start"
before=$(rss)
ip -n "$(ns b)" link set veth-b down
sleep 5  # the fault itself: the link stays down this long
ip -n "$(ns b)" link set veth-b up
wait_until 120 --until source.process==done --until "fusion.last_frame==$((frames - 1))" ||
  fail "frames did not flow again to the end after the link came back"
after=$(rss)
ip netns exec "$(ns a)" "$launch" status "$deployment" --vendor cyclone --config "$work/cyclonedds-a.xml" --json \
  > "$work/status.json"
grep -q '"restarts":[1-9]' "$work/status.json" && fail "a process was restarted: $(cat "$work/status.json")"
missed=$(sed -n 's/.*"service":"fusion".*"frames_missed":\([0-9]*\),.*/\1/p' "$work/status.json")
kill -TERM "$launcher"
rc=0
wait "$launcher" || rc=$?
launcher=""
((rc == 0)) || fail "msk-launch exited $rc (a service failed)"
"$bag" frames --json "$work/run.mcap" > "$work/frames.json"
gap=$(sed -n 's|.*"topic":"motion/regions".*"missing":\([0-9]*\),.*|\1|p' "$work/frames.json")
ranges=$(sed -n 's|.*"topic":"motion/regions".*"missing_ranges":"\([^"]*\)".*|\1|p' "$work/frames.json")
last=$(sed -n 's|.*"topic":"motion/regions".*"last":\([0-9]*\),.*|\1|p' "$work/frames.json")
((${missed:-0} > 0)) || fail "fusion reports no missed frames after a 5 s outage: $(cat "$work/status.json")"
((${gap:-0} >= missed)) || fail "the recording misses $gap frames, fusion counts $missed"
((last == frames - 1)) || fail "the recording ends at frame $last"
echo "$SELF: link of host b down 5 s: no restart; fusion counts $missed frames missed, the recording on a misses $gap ($ranges); frames flowed again to $last"
echo "$SELF: resident memory before the fault: $before; after: $after"
echo "$SELF: ok"
