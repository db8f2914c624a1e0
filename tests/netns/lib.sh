# Shared by the namespace-host tests that run a deployment (launch_hosts.sh, failover_hosts.sh,
# link_down.sh). Source it after setting SELF (the messages' prefix) and TAG (two letters
# naming the test's namespaces, msk-TAG-PID-HOST). It
#   - skips (exit 77) when not root or without `ip netns`, failing instead with
#     MSK_NETNS_REQUIRED=1 (CI);
#   - makes $work, and at exit stops $launcher, kills what runs in the namespaces, deletes
#     them and $work; deletes the namespaces an earlier run killed with SIGKILL left behind;
#   - gives `fail` (prints the reason and the tail of every output and service log, exit 1),
#   - `netns_hosts NAME=ADDR ...`: one namespace per host, all on one link (a veth pair for
#     two hosts, a bridge in namespace msk-TAG-PID-sw for more), each its own /24 address,
#     multicast off, every link up before it returns (Fast DDS leaves out for good an
#     interface that is not up when it starts: "All whitelist interfaces were filtered out");
#   - fills ADDR[NAME] and writes $work/cyclonedds-NAME.xml and $work/fastdds-NAME.xml per host from
#     deploy/netns/*.xml.in: its own address, every host as a unicast peer.
# `ns NAME` is a host's namespace. `service_pids [STATE]` reads `msk-launch status --json` rows
# on stdin and prints "service pid" for each process in STATE (a sed pattern; default any).
[[ -n ${SELF:-} && -n ${TAG:-} ]] || { echo "lib.sh: set SELF and TAG first" >&2; exit 2; }
skip() {
  if [[ ${MSK_NETNS_REQUIRED:-0} == 1 ]]; then echo "$SELF: FAILED (MSK_NETNS_REQUIRED=1): $*" >&2; exit 1; fi
  echo "$SELF: SKIPPED: $*" >&2
  exit 77
}
((EUID == 0)) || skip "needs root to create network namespaces (running as uid $EUID)"
command -v ip >/dev/null 2>&1 || skip "'ip' (iproute2) is not installed"
ip netns list >/dev/null 2>&1 || skip "'ip netns' is not available"

readonly NS_PREFIX="msk-$TAG-$$"
work=$(mktemp -d "${TMPDIR:-/tmp}/msk-$SELF.XXXXXX")
launcher=""
ns() { echo "$NS_PREFIX-$1"; }
netns_cleanup() {
  local rc=$?
  trap - EXIT
  set +e
  [[ -n $launcher ]] && kill -TERM "$launcher" 2>/dev/null && wait "$launcher" 2>/dev/null
  for n in $(ip netns list 2>/dev/null | sed -nE "s/^($NS_PREFIX-[a-z0-9]+)( .*)?$/\1/p"); do
    for pid in $(ip netns pids "$n" 2>/dev/null); do kill -KILL "$pid" 2>/dev/null; done
    ip netns del "$n" 2>/dev/null
  done
  rm -rf -- "$work"
  exit "$rc"
}
trap netns_cleanup EXIT
fail() {
  echo "$SELF: $*" >&2
  for f in "$work"/*.out "$work"/*.err "$work"/logs/*.log; do [[ -s $f ]] && { echo "--- $f" >&2; tail -15 "$f" >&2; }; done
  exit 1
}
for stale in $(ip netns list 2>/dev/null | sed -nE "s/^(msk-$TAG-[0-9]+-[a-z0-9]+)( .*)?$/\1/p"); do
  pid=${stale#msk-$TAG-}
  pid=${pid%%-*}
  kill -0 "$pid" 2>/dev/null || ip netns del "$stale" 2>/dev/null || true
done

declare -gA ADDR=()  # host name -> address, filled by netns_hosts
netns_hosts() {
  local names=() addrs=() spec
  for spec in "$@"; do names+=("${spec%%=*}") addrs+=("${spec#*=}") ADDR[${spec%%=*}]=${spec#*=}; done
  local i n=${#names[@]}
  ip netns add "$(ns "${names[0]}")" 2>"$work/netns.err" || skip "cannot create a network namespace: $(cat "$work/netns.err")"
  for ((i = 1; i < n; ++i)); do ip netns add "$(ns "${names[i]}")"; done
  if ((n == 2)); then
    ip link add "veth-${names[0]}" netns "$(ns "${names[0]}")" type veth peer name "veth-${names[1]}" netns "$(ns "${names[1]}")"
  else
    ip netns add "$(ns sw)"
    ip -n "$(ns sw)" link add br0 type bridge
    ip -n "$(ns sw)" link set br0 up
    for ((i = 0; i < n; ++i)); do
      ip link add "veth-${names[i]}" netns "$(ns "${names[i]}")" type veth peer name "port-${names[i]}" netns "$(ns sw)"
      ip -n "$(ns sw)" link set "port-${names[i]}" master br0 up
    done
  fi
  for ((i = 0; i < n; ++i)); do
    local h=${names[i]}
    ip -n "$(ns "$h")" link set lo up
    ip -n "$(ns "$h")" addr add "${addrs[i]}/24" dev "veth-$h"
    ip -n "$(ns "$h")" link set "veth-$h" multicast off
    ip -n "$(ns "$h")" link set "veth-$h" up
  done
  for ((i = 0; i < n; ++i)); do
    local up=0
    for _ in $(seq 100); do
      ip -n "$(ns "${names[i]}")" link show "veth-${names[i]}" | grep -q "state UP" && { up=1; break; }
      sleep 0.05
    done
    ((up)) || fail "the link of host ${names[i]} did not come up"
  done
  for ((i = 0; i < n; ++i)); do
    awk -v self="${addrs[i]}" -v peers="${addrs[*]}" '
      /@PEER_ADDR@/ { k = split(peers, p, " "); for (j = 1; j <= k; ++j) { l = $0; gsub(/@PEER_ADDR@/, p[j], l); print l } next }
      /<Peer address="@SELF_ADDR@"\/>/ { next }
      { gsub(/@SELF_ADDR@/, self); print }' "$repo/deploy/netns/cyclonedds.xml.in" > "$work/cyclonedds-${names[i]}.xml"
    awk -v self="${addrs[i]}" -v peers="${addrs[*]}" '
      /<locator>/ { buf = $0 "\n"; inloc = 1; next }
      inloc { buf = buf $0 "\n"
              if ($0 ~ /<\/locator>/) {
                inloc = 0
                if (buf ~ /@PEER_ADDR@/) { k = split(peers, p, " "); for (j = 1; j <= k; ++j) { b = buf; gsub(/@PEER_ADDR@/, p[j], b); printf "%s", b } }
              }
              next }
      { gsub(/@SELF_ADDR@/, self); print }' "$repo/deploy/netns/fastdds.xml.in" > "$work/fastdds-${names[i]}.xml"
  done
}
service_pids() {
  sed -n "s/.*\"service\":\"\([a-z0-9-]*\)\",\"host\":\"[a-z0-9]*\",\"process\":\"${1:-[a-z]*}\",\"state\":\"[a-z]*\",\"pid\":\([1-9][0-9]*\),.*/\1 \2/p"
}
