#!/usr/bin/env bash
# failover_hosts.sh BUILD_DIR REPO DOMAIN
#
# Hot standby across hosts: three network namespaces on one bridge stand for hosts a, b and
# c (unicast discovery, each host's vendor configs naming its own address and its peers). One
# deployment file, run by msk-launch: scaling, the motion source (the phantom's walk looped,
# live at 100 Hz) and a recorder of motion/regions on a; msk-fusion on b with a hot standby
# on c (replicas { standby_hosts: ["c"] }: exclusive ownership, strengths 2 and 1, a 300 ms
# lease). Once both are fusing, the primary on b is killed with SIGKILL (and not restarted):
# the recording on a holds the poses of every frame index, from the primary and then the
# standby, and the standby says it is the primary.
# Exit 77 (skip) when not root or namespaces are unavailable; MSK_NETNS_REQUIRED=1 fails instead.
set -euo pipefail
readonly SELF=failover_hosts TAG=fo
[[ $# -eq 3 ]] || { echo "usage: $0 BUILD_DIR REPO DOMAIN" >&2; exit 2; }
build=$1 repo=$2 domain=$3
launch="$build/bin/msk-launch" bag="$build/bin/msk-bag"
source "$repo/tests/netns/lib.sh"
netns_hosts a=10.79.0.1 b=10.79.0.2 c=10.79.0.3
frames=1500
deployment="$work/failover.textproto"
cat > "$deployment" <<END
name: "failover"
domain: $domain
bus { vendor: "cyclone" cyclone_config: "cyclonedds-\${host}.xml" fastdds_config: "fastdds-\${host}.xml" }
host { name: "a" address: "${ADDR[a]}" netns: "$(ns a)" }
host { name: "b" address: "${ADDR[b]}" netns: "$(ns b)" }
host { name: "c" address: "${ADDR[c]}" netns: "$(ns c)" }
service { name: "scaling" program: "msk-scaling" host: "a"
          args: ["--phantom", "--phantom-patient", "--publish", "--quiet"] ready_timeout_s: 30 }
service { name: "recorder" program: "msk-bag" host: "a" vendor: "fastdds" after: "scaling"
          args: ["record", "-o", "$work/run.mcap", "--topic", "motion/regions", "--quiet"] ready_timeout_s: 30 }
service { name: "fusion" program: "msk-fusion" host: "b" vendor: "fastdds" after: "scaling" ready_timeout_s: 30
          args: ["--model-subject", "phantom", "--quiet"]
          replicas { standby_hosts: ["c"] lease_ms: 300 } }
service { name: "source" program: "msk-motion-source" host: "a" finite: true after: ["fusion", "recorder"]
          args: ["--phantom", "--loop", "--frames", "$frames", "--wait-subscribers", "2", "--wait-timeout", "60",
                 "--settle", "1", "--linger", "3", "--quiet"] }
END
"$launch" check "$deployment" > "$work/check.out" || fail "check refused the deployment: $(cat "$work/check.out")"
"$launch" run "$deployment" --log-dir "$work/logs" --quiet > "$work/launch.out" 2> "$work/launch.err" &
launcher=$!
on_a() { ip netns exec "$(ns a)" "$@"; }
wait_until() {
  on_a "$launch" wait "$deployment" --vendor cyclone --config "$work/cyclonedds-a.xml" --timeout "$1" "${@:2}" \
    >> "$work/wait.out" 2>> "$work/wait.err"
}
wait_until 180 --until fusion.role==primary --until fusion-standby.role==standby --until 'source.frames_out>=300' \
  --until 'fusion-standby.frames_out>=250' || fail "the primary and its standby did not both fuse"
on_a "$launch" status "$deployment" --vendor cyclone --config "$work/cyclonedds-a.xml" --json > "$work/status1.json"
pid="$(sed -n 's/.*"service":"fusion","host":"b","process":"[a-z]*","state":"[a-z]*","pid":\([0-9]*\),.*/\1/p' "$work/status1.json")"
[[ -n $pid && $pid -gt 0 ]] || fail "no pid for the primary in status: $(cat "$work/status1.json")"
kill -KILL "$pid"
wait_until 120 --until fusion-standby.role==primary --until source.process==done \
  --until "fusion-standby.last_frame==$((frames - 1))" || fail "the standby did not carry on as the primary"
kill -TERM "$launcher"
wait "$launcher" || true  # 1: the killed primary is a failed service (no restart policy)
launcher=""
grep -q "fusion \[b\] failed: killed by signal 9" "$work/logs/launch@b.log" ||
  fail "host b's launcher did not report the killed primary"

"$bag" frames --json "$work/run.mcap" > "$work/frames.json"
field() { sed -n "s|.*\"topic\":\"motion/regions\".*\"$1\":\\([0-9]*\\).*|\\1|p" "$work/frames.json"; }
[[ $(field first) == 0 && $(field last) == $((frames - 1)) ]] || fail "poses from $(field first) to $(field last): $(cat "$work/frames.json")"
[[ $(field missing) == 0 ]] || fail "frames missing on host a: $(cat "$work/frames.json")"
echo "$SELF: primary on b killed after frame $(sed -n 's/.*"service":"fusion","host":"b".*"last_frame":\([0-9]*\),.*/\1/p' "$work/status1.json")+; the recording on a holds all $frames frames ($(field samples) samples: the standby on c resent the hand-over)"
echo "$SELF: ok"
