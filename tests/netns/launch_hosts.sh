#!/usr/bin/env bash
# launch_hosts.sh BUILD_DIR REPO DOMAIN
#
# msk-launch across two hosts: two network namespaces joined by a veth pair (unicast
# discovery only, as in two_hosts.sh) stand for hosts "a" and "b" of one deployment file.
# Scaling, fusion and the motion source run on a, wrapping and fibres on b, each vendor
# config naming its host's own address. `msk-launch run` (no --host) starts a launcher of its
# own inside each namespace (`--host a`, `--host b`); each starts its host's services once
# what they wait for is ready, across the link. Checked from inside host a, on the bus:
# every frame fused on a is wrapped on b and turned into fibres there; the rows name the
# hosts. SIGTERM to the top launcher stops both hosts; exit 0.
# Exit 77 (skip) when not root or namespaces are unavailable; MSK_NETNS_REQUIRED=1 fails instead.
set -euo pipefail
readonly SELF=launch_hosts
[[ $# -eq 3 ]] || { echo "usage: $0 BUILD_DIR REPO DOMAIN" >&2; exit 2; }
build=$1 repo=$2 domain=$3
launch="$build/bin/msk-launch"
skip() {
  if [[ ${MSK_NETNS_REQUIRED:-0} == 1 ]]; then echo "$SELF: FAILED (MSK_NETNS_REQUIRED=1): $*" >&2; exit 1; fi
  echo "$SELF: SKIPPED: $*" >&2
  exit 77
}
((EUID == 0)) || skip "needs root to create network namespaces (running as uid $EUID)"
command -v ip >/dev/null 2>&1 || skip "'ip' (iproute2) is not installed"
ip netns list >/dev/null 2>&1 || skip "'ip netns' is not available"

readonly NS_A="msk-lh-$$-a" NS_B="msk-lh-$$-b" ADDR_A=10.78.0.1 ADDR_B=10.78.0.2
work=$(mktemp -d "${TMPDIR:-/tmp}/msk-launch-hosts.XXXXXX")
launcher=""
cleanup() {
  local rc=$?
  trap - EXIT
  set +e
  [[ -n $launcher ]] && kill -TERM "$launcher" 2>/dev/null && wait "$launcher" 2>/dev/null
  for ns in "$NS_A" "$NS_B"; do
    if ip netns list 2>/dev/null | grep -qw -- "$ns"; then
      for pid in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$pid" 2>/dev/null; done
      ip netns del "$ns" 2>/dev/null
    fi
  done
  rm -rf -- "$work"
  exit "$rc"
}
trap cleanup EXIT
fail() {
  echo "$SELF: $*" >&2
  for f in "$work"/*.out "$work"/*.err "$work"/logs/*.log; do [[ -s $f ]] && { echo "--- $f" >&2; tail -15 "$f" >&2; }; done
  exit 1
}
# Namespaces an earlier run killed with SIGKILL left behind (their creator is gone).
for stale in $(ip netns list 2>/dev/null | sed -nE 's/^(msk-lh-[0-9]+-[ab])( .*)?$/\1/p'); do
  pid=${stale#msk-lh-}
  pid=${pid%-*}
  kill -0 "$pid" 2>/dev/null || ip netns del "$stale" 2>/dev/null || true
done
ip netns add "$NS_A" 2>"$work/netns.err" || skip "cannot create a network namespace: $(cat "$work/netns.err")"
ip netns add "$NS_B"
ip link add veth-a netns "$NS_A" type veth peer name veth-b netns "$NS_B"
for side in A B; do
  ns_var=NS_$side addr_var=ADDR_$side ifc=veth-${side,,}
  ip -n "${!ns_var}" link set lo up
  ip -n "${!ns_var}" addr add "${!addr_var}/24" dev "$ifc"
  ip -n "${!ns_var}" link set "$ifc" multicast off
  ip -n "${!ns_var}" link set "$ifc" up
done
for v in cyclonedds fastdds; do
  sed -e "s/@SELF_ADDR@/$ADDR_A/g" -e "s/@PEER_ADDR@/$ADDR_B/g" "$repo/deploy/netns/$v.xml.in" > "$work/$v-a.xml"
  sed -e "s/@SELF_ADDR@/$ADDR_B/g" -e "s/@PEER_ADDR@/$ADDR_A/g" "$repo/deploy/netns/$v.xml.in" > "$work/$v-b.xml"
done

# Fast DDS leaves out an interface that is not up yet ("All whitelist interfaces were filtered
# out") and never looks again: start nothing before every link is up.
for nsif in "$NS_A:veth-a" "$NS_B:veth-b"; do
  for _ in $(seq 100); do
    ip -n "${nsif%%:*}" link show "${nsif#*:}" | grep -q "state UP" && break
    sleep 0.05
  done
done
deployment="$work/hosts.textproto"
cat > "$deployment" <<END
name: "hosts"
domain: $domain
host { name: "a" address: "$ADDR_A" netns: "$NS_A" }
host { name: "b" address: "$ADDR_B" netns: "$NS_B" }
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
"$launch" check "$deployment" > "$work/check.out" || fail "check refused the deployment"
"$launch" run "$deployment" --log-dir "$work/logs" --quiet > "$work/launch.out" 2> "$work/launch.err" &
launcher=$!
ip netns exec "$NS_A" "$launch" wait "$deployment" --vendor cyclone --config "$work/cyclonedds-a.xml" --timeout 240 \
  --until source.process==done --until fusion.frames_out==source.frames_out --until wrapping.frames_in==240 \
  --until 'wrapping.frames_out+wrapping.frames_dropped==720' \
  --until 'fibres.frames_out+fibres.frames_dropped==wrapping.frames_out' --json > "$work/wait.out" 2> "$work/wait.err" ||
  fail "the pipeline across the hosts did not carry every frame"
grep -q '"service":"wrapping","host":"b","process":"ready","state":"ready"' "$work/wait.out" || fail "wrapping not ready on b"
grep -q '"service":"fusion","host":"a","process":"ready","state":"ready"' "$work/wait.out" || fail "fusion not ready on a"
rx=$(ip netns exec "$NS_B" cat /sys/class/net/veth-b/statistics/rx_packets)
((rx > 240)) || fail "only $rx packets reached host b"
kill -TERM "$launcher"
rc=0
wait "$launcher" || rc=$?
launcher=""
((rc == 0)) || fail "msk-launch exited $rc"
grep -q "launch@a \[a\] stopped" "$work/launch.out" || fail "host a's launcher was not stopped"
grep -q "launch@b \[b\] stopped" "$work/launch.out" || fail "host b's launcher was not stopped"
grep -q "fibres \[b\] stopped" "$work/logs/launch@b.log" || fail "host b's services were not stopped"
echo "$SELF: 240 frames fused on host a, wrapped and turned into fibres on host b ($rx packets into b); both hosts stopped"
echo "$SELF: ok"
