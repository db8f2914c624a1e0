#!/usr/bin/env bash
# msk-bag end to end as processes:
#   1. a recording killed with SIGKILL mid-write: `info` reads it by a scan, `recover` rebuilds
#      its index with every message of every complete chunk, and an MCAP reader that is not
#      ours (@mcap/core, tests/tools/mcap-validate) validates the recovered file;
#   2. control over recorder/control: a recorder started paused records only after 'start',
#      and ends on 'stop';
#   3. a full disk (the process's file-size limit): the recorder ends with a clean error and
#      the file stays valid up to its last complete chunk;
#   4. play and filter: a recording replayed into a second recorder gives the same counts.
# Usage: msk_bag_cli.sh <msk-bag> <msk-motion-source> <repo> <domain> <node-validate-script|"">
set -euo pipefail
bag="$1" source="$2" repo="$3" domain="$4" validate="${5:-}"
# The files must pass a reader that is not ours: without node that check cannot run.
[ -n "$validate" ] || { echo "msk-bag cli: node not found: the @mcap/core validation cannot run" >&2; exit 1; }
if [ ! -d "$(dirname "$validate")/node_modules/@mcap/core" ]; then
  npm ci --prefix "$(dirname "$validate")" --no-audit --no-fund
fi
test_name="msk-bag cli"
source "$repo/tests/cli/lib.sh"
# validate FILE [ARGS]: @mcap/core on FILE (a node hang, seen once in CI, is retried once).
validate_file() {
  local status=0
  timeout 60 node "$validate" "$@" || status=$?
  if [ "$status" -eq 124 ]; then status=0; timeout 60 node "$validate" "$@" || status=$?; fi
  return "$status"
}
cfg="$repo/deploy/cyclonedds/loopback.xml"
bus=(--vendor cyclone --domain "$domain" --config "$cfg")
messages_of() { sed -n 's/^messages: *\([0-9]*\) in.*/\1/p' "$1"; }
file_size() { stat -c %s "$1" 2>/dev/null || echo 0; }
larger_than() { [ "$(file_size "$1")" -gt "$2" ]; }

# 1. SIGKILL mid-recording.
"$bag" record "${bus[@]}" -o "$work/killed.mcap" --chunk-size 4096 --quiet > "$work/killed-record.out" 2>&1 &
recorder=$!
pids+=("$recorder")
"$source" --phantom --loop --frames 100000 "${bus[@]}" --wait-subscribers 1 --wait-timeout 60 --quiet \
  > "$work/source.out" 2>&1 &
src=$!
pids+=("$src")
wait_for larger_than "$work/killed.mcap" 60000 || fail "the recording did not grow"
kill -9 "$recorder"
wait "$recorder" 2>/dev/null || true
kill "$src"; wait "$src" 2>/dev/null || true
"$bag" info "$work/killed.mcap" > "$work/killed-info.out" 2>&1 || fail "info on the killed file failed"
grep -q "has no summary" "$work/killed-info.out" || fail "info did not notice the missing summary"
scanned="$(messages_of "$work/killed-info.out")"
[ "${scanned:-0}" -gt 0 ] || fail "no message readable in the killed file"
"$bag" recover "$work/killed.mcap" -o "$work/recovered.mcap" > "$work/recover.out" 2>&1 || fail "recover failed"
"$bag" info "$work/recovered.mcap" > "$work/recovered-info.out" 2>&1 || fail "info on the recovered file failed"
grep -q "has no summary" "$work/recovered-info.out" && fail "the recovered file has no summary"
recovered="$(messages_of "$work/recovered-info.out")"
[ "$recovered" = "$scanned" ] || fail "recovered $recovered messages, the killed file's complete chunks hold $scanned"
echo "msk-bag cli: SIGKILL: $scanned messages in the complete chunks, $recovered after recover"
if [ -n "$validate" ]; then
  validate_file "$work/recovered.mcap" > "$work/validate.out" 2>&1 || fail "@mcap/core rejected the recovered file"
  grep -q "\"messages\":$recovered[,}]" "$work/validate.out" || fail "@mcap/core counted other than $recovered messages"
  cat "$work/validate.out"
fi

# 2. Control: paused until 'start', ended by 'stop'.
"$bag" record "${bus[@]}" -o "$work/controlled.mcap" --paused --name ctl --quiet > "$work/ctl-record.out" 2>&1 &
recorder=$!
pids+=("$recorder")
"$source" --phantom --loop --frames 100000 "${bus[@]}" --wait-subscribers 1 --wait-timeout 60 --quiet \
  > "$work/source2.out" 2>&1 &
src=$!
pids+=("$src")
"$bag" control start --recorder ctl "${bus[@]}" --wait 30 > "$work/ctl-start.out" 2>&1 || fail "control start failed"
wait_for larger_than "$work/controlled.mcap" 8000 || fail "nothing recorded after 'start'"
"$bag" control stop --recorder ctl "${bus[@]}" --wait 30 > "$work/ctl-stop.out" 2>&1 || fail "control stop failed"
wait "$recorder" || fail "the recorder exited $? after 'stop'"
kill "$src"; wait "$src" 2>/dev/null || true
grep -q "skipped while paused" "$work/ctl-record.out" || fail "no summary from the controlled recorder"
"$bag" info "$work/controlled.mcap" > "$work/ctl-info.out" 2>&1 || fail "info on the controlled file failed"
[ "$(messages_of "$work/ctl-info.out")" -gt 0 ] || fail "the controlled recording is empty"
echo "msk-bag cli: control: $(grep -o '[0-9]* written' "$work/ctl-record.out") after start, then stopped"

# 3. Disk full: a 300 kB file-size limit.
status=0
( ulimit -f 300 && exec "$bag" record "${bus[@]}" -o "$work/full.mcap" --chunk-size 8192 --compression none --quiet ) \
  > "$work/full-record.out" 2>&1 &
recorder=$!
pids+=("$recorder")
"$source" --phantom --loop --frames 100000 "${bus[@]}" --wait-subscribers 1 --wait-timeout 60 --quiet \
  > "$work/source3.out" 2>&1 &
src=$!
pids+=("$src")
wait "$recorder" || status=$?
kill "$src"; wait "$src" 2>/dev/null || true
[ "$status" -eq 1 ] || fail "the recorder on a full disk exited $status, not 1"
grep -q "disk full" "$work/full-record.out" || fail "no 'disk full' error"
"$bag" info "$work/full.mcap" > "$work/full-info.out" 2>&1 || fail "the file of the full disk does not read"
[ "$(messages_of "$work/full-info.out")" -gt 0 ] || fail "the file of the full disk is empty"
if [ -n "$validate" ]; then
  validate_file "$work/full.mcap" --allow-unindexed > "$work/full-validate.out" 2>&1 ||
    fail "@mcap/core rejected the full-disk file"
  cat "$work/full-validate.out"
fi
echo "msk-bag cli: disk full: $(grep -o 'disk full.*' "$work/full-record.out" | head -1 | cut -c1-100)"
echo "msk-bag cli: disk full: $(messages_of "$work/full-info.out") messages readable"

# 4. Play into a second recorder (Fast DDS), and filter. The player reports its own status on
# status/services too, so the second recorder leaves that topic out and gets the rest.
"$bag" record --vendor fastdds --domain "$domain" --config "$repo/deploy/fastdds/loopback.xml" \
  -o "$work/replayed.mcap" --exclude status/services --quiet > "$work/replay-record.out" 2>&1 &
recorder=$!
pids+=("$recorder")
"$bag" play "$work/recovered.mcap" "${bus[@]}" --fast --wait-readers 30 > "$work/play.out" 2>&1 || fail "play failed"
replayed_n="$(sed -n 's/^msk-bag: published \([0-9]*\) samples.*/\1/p' "$work/play.out")"
[ "$replayed_n" = "$recovered" ] || fail "played $replayed_n of $recovered"
"$bag" control stop "${bus[@]}" --wait 30 > /dev/null 2>&1 || fail "control stop failed"
wait "$recorder" || fail "the second recorder exited $?"
"$bag" info "$work/replayed.mcap" > "$work/replayed-info.out" 2>&1
recovered_status="$(awk '$1 == "status/services" { print $3 }' "$work/recovered-info.out")"
expected=$((recovered - ${recovered_status:-0}))
[ "$(messages_of "$work/replayed-info.out")" = "$expected" ] ||
  fail "the second recorder got $(messages_of "$work/replayed-info.out") of $expected (status/services left out)"
"$bag" verify "$work/replayed.mcap" > "$work/verify.out" 2>&1 || fail "verify found gaps in the replayed recording"
"$bag" filter "$work/recovered.mcap" -o "$work/markers.mcap" --topic motion/markers > "$work/filter.out" 2>&1 || fail "filter failed"
markers="$(awk '$1 == "motion/markers" { print $3 }' "$work/recovered-info.out")"
[ "$(messages_of <("$bag" info "$work/markers.mcap"))" = "$markers" ] || fail "filter kept other than the $markers marker frames"
echo "msk-bag cli: play: $replayed_n samples into a Fast DDS recorder, sequence numbers contiguous; filter: $markers marker frames"
echo "msk-bag cli: ok"
