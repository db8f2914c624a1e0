#!/usr/bin/env bash
# What a secured run shows on the wire, captured with tcpdump on the loopback: the phantom's
# walk streamed by msk-motion-source to a recorder (msk-bag record), once plain and once with
# DDS Security from msk-security's material, for both vendor directions. The plain capture must
# contain the patient topics' names, the patient subject and marker names (so the test can
# fail); the secured one none of them, although the secured recorder got every frame, for a
# Cyclone and a Fast DDS source. By the
# specification, participant announcements and handshakes stay in clear: participant names,
# certificate subjects (which name the service, not the patient) and each identity's
# permissions document, which lists the topics it may use. Topic names are looked for outside
# those documents; the patient subject and marker names anywhere.
# usage: secure_wire.sh BUILD_DIR REPO DOMAIN
set -euo pipefail
build="$1" repo="$2" domain="$3"
test_name=secure_wire
source "$repo/tests/cli/lib.sh"
bin="$build/bin"
command -v tcpdump > /dev/null || fail "tcpdump is not installed (scripts/install-deps)"
frames=240
# RTPS ports of domain D: 7400 + 250 D and the 250 after it (the specification's defaults).
ports="udp portrange $((7400 + 250 * domain))-$((7400 + 250 * domain + 249))"
patient_strings=(motion/markers motion/marker_set phantom RASI LASI RTHU)

# run NAME SOURCE_VENDOR RECORDER_VENDOR [SECURITY_DIR]: one capture of one stream.
run() {
  local name="$1" source_vendor="$2" recorder_vendor="$3" sec="${4:-}"
  local source_flags=(--vendor "$source_vendor" --domain "$domain" --config "$(config_of "$source_vendor")")
  local recorder_flags=(--vendor "$recorder_vendor" --domain "$domain" --config "$(config_of "$recorder_vendor")")
  [ -z "$sec" ] || { source_flags+=(--security "$sec/source"); recorder_flags+=(--security "$sec/recorder"); }
  tcpdump -i lo -U -n -w "$work/$name.pcap" "$ports" 2> "$work/$name-tcpdump.err" &
  local capture=$!
  pids+=("$capture")
  wait_for grep -q "listening on lo" "$work/$name-tcpdump.err" || fail "tcpdump did not start"
  "$bin/msk-bag" record "${recorder_flags[@]}" --topic motion/markers --topic motion/marker_set \
    -o "$work/$name.mcap" --quiet > "$work/$name-record.out" 2>&1 &
  local recorder=$!
  pids+=("$recorder")
  "$bin/msk-motion-source" "${source_flags[@]}" --phantom --fast --wait-subscribers 1 --wait-timeout 60 --quiet \
    > "$work/$name-source.out" 2>&1 || fail "$name: the source failed"
  "$bin/msk-bag" info "$work/$name.mcap" > /dev/null 2>&1 || true
  kill -INT "$recorder"
  wait "$recorder" || fail "$name: the recorder exited $?"
  kill -INT "$capture"
  wait "$capture" || true
  "$bin/msk-bag" frames --json "$work/$name.mcap" > "$work/$name-frames.json" || fail "$name: msk-bag frames failed"
  grep -q "\"topic\":\"motion/markers\".*\"frames\":$frames," "$work/$name-frames.json" ||
    fail "$name: the recorder did not get the $frames frames: $(cat "$work/$name-frames.json")"
}
config_of() { if [ "$1" = cyclone ]; then echo "$ccfg"; else echo "$fcfg"; fi; }
in_capture() { python3 "$repo/tests/tools/clear_text.py" "$work/$1.pcap" "$2"; }
# Outside the permissions documents the handshake carries in clear (tests/tools/clear_text.py).
outside_permissions() { python3 "$repo/tests/tools/clear_text.py" "$work/$1.pcap" --outside-permissions "$2"; }

cat > "$work/wire.textproto" <<END
name: "wiretest"
domain: $domain
bus { cyclone_config: "$ccfg" fastdds_config: "$fcfg" }
service { name: "source" program: "msk-motion-source" args: ["--phantom"] finite: true }
service { name: "recorder" program: "msk-bag" vendor: "fastdds" args: ["record"] }
END
# A Cyclone recorder does not get a secured Fast DDS writer's samples (README, "Limits"): the
# directions are Cyclone -> Fast DDS and Fast DDS -> Fast DDS.
for order in "cyclone fastdds" "fastdds fastdds"; do
  read -r src rec <<< "$order"
  sed -i "s/program: \"msk-motion-source\"\( vendor: \"[a-z]*\"\)\?/program: \"msk-motion-source\" vendor: \"$src\"/; s/program: \"msk-bag\" vendor: \"[a-z]*\"/program: \"msk-bag\" vendor: \"$rec\"/" \
    "$work/wire.textproto"
  rm -rf "$work/sec"
  "$bin/msk-security" create "$work/wire.textproto" --out "$work/sec" > /dev/null || fail "msk-security create failed"
  run "plain-$src" "$src" "$rec"
  run "secured-$src" "$src" "$rec" "$work/sec"
  for s in "${patient_strings[@]}"; do
    [ "$(in_capture "plain-$src" "$s")" -gt 0 ] || fail "$src->$rec: the plain capture has no '$s' (the test would prove nothing)"
    [ "$(outside_permissions "secured-$src" "$s")" -eq 0 ] || fail "$src->$rec: '$s' is in clear text in the secured capture"
  done
  # The patient's own names are in no permissions document either: nowhere at all.
  for s in phantom RASI LASI RTHU; do
    [ "$(in_capture "secured-$src" "$s")" -eq 0 ] || fail "$src->$rec: '$s' is in the secured capture"
  done
  in_handshake=$(in_capture "secured-$src" "<topic>motion/markers</topic>")
  echo "$test_name: $src -> $rec: ${patient_strings[*]} in the plain capture ($(stat -c %s "$work/plain-$src.pcap") bytes), none in the secured one ($(stat -c %s "$work/secured-$src.pcap") bytes) but for the topic names of the permissions documents in the handshakes ($in_handshake times); $frames of $frames frames recorded both times"
done
echo "$test_name: ok"
