#!/usr/bin/env bash
# two_hosts.sh MSK_BUS_DEMO DEPLOY_NETNS_DIR
#
# The smallest form of "services on different hosts": two network namespaces ("host A" and
# "host B") joined by one veth pair, each with its own address, no route anywhere else and
# multicast switched off on the link. For every writer/reader vendor pair, a subscriber runs in
# B and a publisher in A, each with a vendor config generated from DEPLOY_NETNS_DIR/*.xml.in
# that restricts it to its own veth address and names the other host as unicast peer.
#
# A pair passes when
#   - the publisher matched the reader (it exits 2 if no reader matched within 20 s),
#   - the subscriber received every frame it asked for (frames 0..M-1, each exactly once),
#   - packets crossed the veth in both directions while the pair ran (discovery and data
#     really went between the namespaces, not through some shared channel such as /dev/shm).
# Exception, fastdds -> cyclone only: see ACCEPT_LEADING_LOSS below.
#
# Exit status: 0 all pairs passed, 1 a pair failed, 2 usage error, 77 (ctest SKIP) when not
# root or network namespaces are unavailable. Set MSK_NETNS_REQUIRED=1 (e.g. in CI) to turn
# the skip into a failure. MSK_NETNS_FRAMES (default 20) sets the frames per pair,
# MSK_NETNS_DOMAIN_BASE (default 60) the first of the four domain ids, MSK_NETNS_KEEP=1 keeps
# the logs and generated configs.
set -euo pipefail

readonly SELF=two_hosts

usage() {
  echo "usage: $0 MSK_BUS_DEMO DEPLOY_NETNS_DIR" >&2
  exit 2
}
[[ $# -eq 2 ]] || usage
DEMO=$1
DEPLOY=$2
[[ -x $DEMO ]] || { echo "$SELF: '$DEMO' is not an executable" >&2; exit 2; }
for t in cyclonedds.xml.in fastdds.xml.in; do
  [[ -r $DEPLOY/$t ]] || { echo "$SELF: missing template $DEPLOY/$t" >&2; exit 2; }
done

FRAMES=${MSK_NETNS_FRAMES:-20}
DOMAIN_BASE=${MSK_NETNS_DOMAIN_BASE:-60}
[[ $FRAMES =~ ^[1-9][0-9]*$ ]] || { echo "$SELF: MSK_NETNS_FRAMES must be a positive integer" >&2; exit 2; }
if ! [[ $DOMAIN_BASE =~ ^[0-9]+$ ]] || ((DOMAIN_BASE + 3 > 232)); then
  echo "$SELF: MSK_NETNS_DOMAIN_BASE must be 0..229" >&2
  exit 2
fi

skip() {
  if [[ ${MSK_NETNS_REQUIRED:-0} == 1 ]]; then
    echo "$SELF: FAILED (MSK_NETNS_REQUIRED=1): $*" >&2
    exit 1
  fi
  echo "$SELF: SKIPPED: $*" >&2
  exit 77
}
((EUID == 0)) || skip "needs root to create network namespaces (running as uid $EUID)"
command -v ip >/dev/null 2>&1 || skip "'ip' (iproute2) is not installed"
ip netns list >/dev/null 2>&1 || skip "'ip netns' is not available"
command -v timeout >/dev/null 2>&1 || skip "'timeout' (coreutils) is not installed"

# Addresses exist only inside the two namespaces (their own network stacks), so they cannot
# clash with the machine's networks or with a parallel run; the namespace names carry $$.
readonly NS_A="msk-2h-$$-a" NS_B="msk-2h-$$-b"
readonly IF_A=veth-a IF_B=veth-b
readonly ADDR_A=10.77.0.1 ADDR_B=10.77.0.2 PREFIX=24

WORK=$(mktemp -d "${TMPDIR:-/tmp}/msk-two-hosts.XXXXXX")
CHILDREN=()

cleanup() {
  local rc=$?
  trap - EXIT INT TERM HUP
  set +e
  # Our background children (timeout wrappers; timeout forwards the signal to its command)...
  for pid in "${CHILDREN[@]}"; do kill -TERM "$pid" 2>/dev/null; done
  # ...and whatever still runs inside our namespaces (only we started processes there).
  for ns in "$NS_A" "$NS_B"; do
    if ip netns list 2>/dev/null | grep -qw -- "$ns"; then
      for pid in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$pid" 2>/dev/null; done
      ip netns del "$ns" 2>/dev/null   # also deletes the veth end inside it, hence the pair
    fi
  done
  for pid in "${CHILDREN[@]}"; do wait "$pid" 2>/dev/null; done
  if [[ ${MSK_NETNS_KEEP:-0} == 1 ]]; then
    echo "$SELF: logs and configs kept in $WORK" >&2
  else
    rm -rf -- "$WORK"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
trap 'exit 129' HUP

# --- the two hosts -------------------------------------------------------------------------
# A run killed with SIGKILL (e.g. by a test timeout) cannot clean up: delete namespaces that an
# earlier run of this script left behind, recognisable by their name and a dead creator pid.
for stale in $(ip netns list 2>/dev/null | sed -nE 's/^(msk-2h-[0-9]+-[ab])( .*)?$/\1/p'); do
  pid=${stale#msk-2h-}
  pid=${pid%-*}
  if ! kill -0 "$pid" 2>/dev/null; then
    for p in $(ip netns pids "$stale" 2>/dev/null); do kill -KILL "$p" 2>/dev/null || true; done
    ip netns del "$stale" 2>/dev/null && echo "$SELF: deleted namespace $stale left by an earlier run" >&2
  fi
done
ip netns add "$NS_A" 2>"$WORK/netns.err" || skip "cannot create a network namespace: $(cat "$WORK/netns.err")"
ip netns add "$NS_B"
# Create the pair directly inside the namespaces: no interface ever appears in the root
# namespace, so fixed interface names cannot clash between parallel runs.
ip link add "$IF_A" netns "$NS_A" type veth peer name "$IF_B" netns "$NS_B"
for side in A B; do
  ns_var=NS_$side if_var=IF_$side addr_var=ADDR_$side
  ns=${!ns_var} ifc=${!if_var} addr=${!addr_var}
  ip -n "$ns" link set lo up
  ip -n "$ns" addr add "$addr/$PREFIX" dev "$ifc"
  # Unicast peers only: prove that discovery does not depend on multicast.
  ip -n "$ns" link set "$ifc" multicast off
  ip -n "$ns" link set "$ifc" up
done
# Wait for both ends to be up (veth carrier comes up once both ends are up).
for _ in $(seq 50); do
  if ip -n "$NS_A" -br link show "$IF_A" | grep -qw UP && ip -n "$NS_B" -br link show "$IF_B" | grep -qw UP; then
    break
  fi
  sleep 0.1
done
ip -n "$NS_A" -br link show "$IF_A" | grep -qw UP || { echo "$SELF: $IF_A did not come up" >&2; exit 1; }
ip -n "$NS_B" -br link show "$IF_B" | grep -qw UP || { echo "$SELF: $IF_B did not come up" >&2; exit 1; }

# --- per-host vendor configs from the templates ---------------------------------------------
render() {  # render TEMPLATE SELF_ADDR PEER_ADDR OUT
  sed -e "s/@SELF_ADDR@/$2/g" -e "s/@PEER_ADDR@/$3/g" "$1" >"$4"
  if grep -q '@[A-Z_]*@' "$4"; then
    echo "$SELF: unsubstituted placeholder in $4" >&2
    exit 1
  fi
}
for v in cyclonedds fastdds; do
  render "$DEPLOY/$v.xml.in" "$ADDR_A" "$ADDR_B" "$WORK/$v-a.xml"
  render "$DEPLOY/$v.xml.in" "$ADDR_B" "$ADDR_A" "$WORK/$v-b.xml"
done
config_for() {  # config_for VENDOR a|b
  case $1 in
    cyclone) echo "$WORK/cyclonedds-$2.xml" ;;
    fastdds) echo "$WORK/fastdds-$2.xml" ;;
  esac
}

link_packets() {  # link_packets NS IFACE rx|tx
  ip netns exec "$1" cat "/sys/class/net/$2/statistics/$3_packets"
}

# Fast DDS writer -> volatile Cyclone reader: start-up loss of the first frame (vendor
# behaviour, see docs/interop.md, "Start-up loss"). The demo publisher writes as soon
# as *its* side has matched the reader; if frame 0 reaches Cyclone before Cyclone has processed
# the Fast DDS writer's SEDP publication, Cyclone drops it (data from an unknown writer), and
# when it then matches the writer its volatile reader starts the stream at the next sample it
# sees: a Cyclone trace showed it acknowledging sequence numbers 1..2 without requesting #1
# although Fast DDS's heartbeat still offered 1..2 (the writer keeps the last 8 samples).
# Measured here (2 vCPUs): never without CPU contention (0 of ~25 runs, including three runs of
# this script in parallel), frame 0 lost in 6 of 37 runs with two busy loops competing for the
# CPUs; never more than frame 0, never in the other three directions. So for this direction only, and only at its start, a loss of at most
# ACCEPT_LEADING_LOSS frames is accepted; every later frame must arrive, in order. Such a run's
# subscriber never gets its 20th frame and waits out its timeout, so the pair takes ~27 s.
readonly ACCEPT_LEADING_LOSS=1

passed=0
failed=0

run_pair() {  # run_pair WRITER_VENDOR READER_VENDOR DOMAIN
  local writer=$1 reader=$2 domain=$3
  local tag="$writer-$reader"
  local sub_log="$WORK/$tag.sub.log" pub_log="$WORK/$tag.pub.log"
  local sub_timeout=25
  local problems=()

  local rx0 tx0
  rx0=$(link_packets "$NS_B" "$IF_B" rx)
  tx0=$(link_packets "$NS_B" "$IF_B" tx)

  # The subscriber first, in B; the demo publisher waits for a matched reader anyway, but
  # starting the reader first is the order the services would have in a deployment.
  timeout -k 5 $((sub_timeout + 10)) \
    ip netns exec "$NS_B" "$DEMO" subscribe --vendor "$reader" --domain "$domain" \
    --config "$(config_for "$reader" b)" --frames "$FRAMES" --timeout "$sub_timeout" \
    >"$sub_log" 2>&1 &
  local sub_pid=$!
  CHILDREN+=("$sub_pid")

  # Wait (up to 10 s) until the subscriber's participant has bound its UDP sockets in B.
  local _
  for _ in $(seq 100); do
    if ip netns exec "$NS_B" ss -H -uln 2>/dev/null | grep -q .; then break; fi
    if ! kill -0 "$sub_pid" 2>/dev/null; then break; fi
    sleep 0.1
  done

  local t0 t1 pub_rc=0 sub_rc=0
  t0=$(date +%s.%N)
  # In the background too, so that a signal to this script is handled at once (bash runs
  # traps only between foreground commands, but interrupts `wait`).
  timeout -k 5 40 \
    ip netns exec "$NS_A" "$DEMO" publish --vendor "$writer" --domain "$domain" \
    --config "$(config_for "$writer" a)" --frames "$FRAMES" --wait-readers 1 \
    >"$pub_log" 2>&1 &
  local pub_pid=$!
  CHILDREN+=("$pub_pid")
  wait "$pub_pid" || pub_rc=$?
  t1=$(date +%s.%N)
  wait "$sub_pid" || sub_rc=$?

  local rx1 tx1
  rx1=$(link_packets "$NS_B" "$IF_B" rx)
  tx1=$(link_packets "$NS_B" "$IF_B" tx)
  local rx=$((rx1 - rx0)) tx=$((tx1 - tx0))

  # Parse the subscriber: its summary line and the indices of the frames it printed.
  local got="?" want="$FRAMES"
  local line
  line=$(grep -E '^subscriber: received [0-9]+ of [0-9]+ frames$' "$sub_log" | tail -n 1 || true)
  if [[ $line =~ received\ ([0-9]+)\ of\ ([0-9]+)\ frames ]]; then
    got=${BASH_REMATCH[1]} want=${BASH_REMATCH[2]}
  else
    problems+=("no summary line from the subscriber (exit $sub_rc)")
  fi
  local indices
  indices=$(sed -nE "s/^subscriber\[[a-z]+\]: frame ([0-9]+) of .*/\1/p" "$sub_log" | tr '\n' ' ')
  local -a idx=()
  read -r -a idx <<<"$indices" || true

  # Expected: 0..FRAMES-1 in order, or (fastdds -> cyclone) first..FRAMES-1 with first <= allowance.
  local first=0
  if [[ $writer == fastdds && $reader == cyclone && ${#idx[@]} -gt 0 ]]; then
    first=${idx[0]}
    ((first <= ACCEPT_LEADING_LOSS)) || first=0
  fi
  local expect="" k
  for ((k = first; k < FRAMES; k++)); do expect+="$k "; done
  local missing=""
  for ((k = 0; k < FRAMES; k++)); do
    [[ " $indices " == *" $k "* ]] || missing+="$k "
  done

  if ((pub_rc == 2)); then
    problems+=("publisher exited 2: no reader matched across the namespaces within 20 s")
  elif ((pub_rc != 0)); then
    problems+=("publisher exited $pub_rc")
  fi
  ((sub_rc == 0)) || problems+=("subscriber exited $sub_rc")
  [[ $want == "$FRAMES" ]] || problems+=("subscriber asked for $want frames, not $FRAMES")
  if [[ $indices != "$expect" ]]; then
    problems+=("frames received: [${indices% }], expected [${expect% }]")
  elif [[ $got != "$((FRAMES - first))" ]]; then
    problems+=("summary says $got frames but it printed ${#idx[@]}")
  fi
  # Discovery and data crossed the link both ways: B received at least the frames, and sent
  # (discovery, acknowledgements) back to A.
  ((rx >= FRAMES - first)) || problems+=("only $rx packets arrived on $IF_B")
  ((tx > 0)) || problems+=("no packets left $IF_B")

  local note=""
  [[ -n $missing ]] && note=" (lost frames: ${missing% })"
  ((first > 0)) && note=" (lost frames: ${missing% }; accepted: Fast DDS -> volatile Cyclone start-up loss)"
  local took
  took=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')
  echo "$SELF: $writer -> $reader: received $got of $want$note [domain $domain, publisher ${took} s, veth B rx $rx / tx $tx packets]"
  if ((${#problems[@]} == 0)); then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    local p
    for p in "${problems[@]}"; do echo "$SELF:   FAIL: $p"; done
    echo "$SELF:   --- subscriber log ($sub_log, last 15 lines) ---"
    tail -n 15 "$sub_log" | sed "s/^/$SELF:   | /"
    echo "$SELF:   --- publisher log ($pub_log, last 15 lines) ---"
    tail -n 15 "$pub_log" | sed "s/^/$SELF:   | /"
  fi
}

echo "$SELF: host A = netns $NS_A ($IF_A $ADDR_A/$PREFIX), host B = netns $NS_B ($IF_B $ADDR_B/$PREFIX), unicast only"
domain=$DOMAIN_BASE
for pair in cyclone:cyclone fastdds:fastdds cyclone:fastdds fastdds:cyclone; do
  run_pair "${pair%%:*}" "${pair##*:}" "$domain"
  domain=$((domain + 1))
done

echo "$SELF: $passed passed, $failed failed"
((failed == 0))
