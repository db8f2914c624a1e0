#!/usr/bin/env bash
# launch_hosts.sh BUILD_DIR REPO DOMAIN [secure]
#
# msk-launch across two hosts: two network namespaces joined by a veth pair (unicast
# discovery only, as in two_hosts.sh) stand for hosts "a" and "b" of one deployment file.
# Scaling, fusion and the motion source run on a, wrapping and fibres on b, each vendor
# config naming its host's own address. `msk-launch run` (no --host) starts a launcher of its
# own inside each namespace (`--host a`, `--host b`); each starts its host's services once
# what they wait for is ready, across the link. Checked from inside host a, on the bus:
# every frame fused on a is wrapped on b and turned into fibres there; the rows name the
# hosts. SIGTERM to the top launcher stops both hosts; exit 0.
# With "secure": the deployment has a security section (msk-security creates its material),
# every participant on both hosts runs with DDS Security, and tcpdump on host b's veth finds
# neither the patient subject nor, outside the permissions documents of the handshakes, the
# patient topics' names in what crossed the link.
# Exit 77 (skip) when not root or namespaces are unavailable; MSK_NETNS_REQUIRED=1 fails instead.
set -euo pipefail
readonly SELF=launch_hosts TAG=lh
[[ $# -eq 3 || $# -eq 4 ]] || { echo "usage: $0 BUILD_DIR REPO DOMAIN [secure]" >&2; exit 2; }
build=$1 repo=$2 domain=$3 secure=${4:-}
launch="$build/bin/msk-launch" bag="$build/bin/msk-bag"
source "$repo/tests/netns/lib.sh"
netns_hosts a=10.78.0.1 b=10.78.0.2
deployment="$work/hosts.textproto"
cat > "$deployment" <<END
name: "hosts"
domain: $domain
host { name: "a" address: "${ADDR[a]}" netns: "$(ns a)" }
host { name: "b" address: "${ADDR[b]}" netns: "$(ns b)" }
service { name: "scaling" program: "msk-scaling" host: "a" config: "cyclonedds-a.xml"
          args: ["--phantom", "--phantom-patient", "--publish", "--quiet"] restart { policy: ON_FAILURE } ready_timeout_s: 30 }
service { name: "fusion" program: "msk-fusion" host: "a" vendor: "fastdds" config: "fastdds-a.xml"
          args: ["--model-subject", "phantom", "--quiet"] after: "scaling" restart { policy: ON_FAILURE } ready_timeout_s: 30 }
service { name: "wrapping" program: "msk-wrapping" host: "b" config: "cyclonedds-b.xml"
          args: ["--model-subject", "phantom", "--quiet"] after: "scaling" restart { policy: ON_FAILURE } ready_timeout_s: 30 }
service { name: "fibres" program: "msk-fibres" host: "b" vendor: "fastdds" config: "fastdds-b.xml"
          args: ["--model-subject", "phantom", "--quiet"] after: "wrapping" restart { policy: ON_FAILURE } ready_timeout_s: 30 }
service { name: "source" program: "msk-motion-source" host: "a" config: "cyclonedds-a.xml" finite: true
          after: ["fusion", "wrapping", "fibres"]
          args: ["--phantom", "--wait-subscribers", "1", "--wait-timeout", "60", "--depth", "4096", "--quiet"] }
END
if [[ -n "$secure" ]]; then
  echo 'security { dir: "sec" }' >> "$deployment"
  "$build/bin/msk-security" create "$deployment" > "$work/security.out" || fail "msk-security create failed"
  ip netns exec "$(ns b)" tcpdump -i veth-b -U -n -w "$work/link.pcap" udp 2> "$work/tcpdump.err" &
  capture=$!
  # tcpdump says "listening on" once it captures; wait for that line (at most 10 s).
  grep -q -m1 "listening on" < <(timeout 10 tail -n +1 -f "$work/tcpdump.err") || fail "tcpdump did not start on veth-b"
fi
"$launch" check "$deployment" > "$work/check.out" || fail "check refused the deployment"
"$launch" run "$deployment" --log-dir "$work/logs" --quiet > "$work/launch.out" 2> "$work/launch.err" &
launcher=$!
ip netns exec "$(ns a)" "$launch" wait "$deployment" --vendor cyclone --config "$work/cyclonedds-a.xml" --timeout 240 \
  --until source.process==done --until fusion.frames_out==source.frames_out --until wrapping.frames_in==240 \
  --until 'wrapping.frames_out+wrapping.frames_dropped==720' \
  --until 'fibres.frames_out+fibres.frames_dropped==wrapping.frames_out' --json > "$work/wait.out" 2> "$work/wait.err" ||
  fail "the pipeline across the hosts did not carry every frame"
grep -q '"service":"wrapping","host":"b","process":"ready","state":"ready"' "$work/wait.out" || fail "wrapping not ready on b"
grep -q '"service":"fusion","host":"a","process":"ready","state":"ready"' "$work/wait.out" || fail "fusion not ready on a"
rx=$(ip netns exec "$(ns b)" cat /sys/class/net/veth-b/statistics/rx_packets)
((rx > 240)) || fail "only $rx packets reached host b"
kill -TERM "$launcher"
rc=0
wait "$launcher" || rc=$?
launcher=""
((rc == 0)) || fail "msk-launch exited $rc"
grep -q "launch@a \[a\] stopped" "$work/launch.out" || fail "host a's launcher was not stopped"
grep -q "launch@b \[b\] stopped" "$work/launch.out" || fail "host b's launcher was not stopped"
grep -q "fibres \[b\] stopped" "$work/logs/launch@b.log" || fail "host b's services were not stopped"
if [[ -n "$secure" ]]; then
  kill -INT "$capture"
  wait "$capture" || true
  for s in motion/regions muscle/lines model/meshes phantom; do
    n=$(python3 "$repo/tests/tools/clear_text.py" "$work/link.pcap" --outside-permissions "$s")
    ((n == 0)) || fail "'$s' crossed the link in clear text ($n times)"
  done
  n=$(python3 "$repo/tests/tools/clear_text.py" "$work/link.pcap" phantom)
  ((n == 0)) || fail "the patient subject crossed the link in clear text ($n times)"
  echo "$SELF: secured: $(stat -c %s "$work/link.pcap") bytes crossed the link, no patient topic name (outside the handshakes' permissions documents) or subject in clear"
fi
echo "$SELF: 240 frames fused on host a, wrapped and turned into fibres on host b ($rx packets into b); both hosts stopped"
echo "$SELF: ok"
