#!/usr/bin/env bash
# msk-launch end to end, every service a real process on the bus:
#   1. the phantom pipeline from a deployment file (scaling and wrapping on Cyclone DDS, fusion
#      and fibres on Fast DDS, a finite motion source): every service becomes ready, every
#      frame sent is fused and wrapped, every deformed surface is turned into fibres (or
#      superseded by a newer one), read from status/services, not from log text;
#   2. wrapping is killed with SIGKILL: the launcher restarts it (restart counted on
#      status/launch), the new process gets the model again, and a second pass of the source
#      flows through it (fusion fuses every frame; the new wrapping takes what reaches it
#      once its reader is matched, and all it deforms becomes fibres);
#   3. SIGTERM stops everything in reverse start order, exit 0;
#   4. a service that keeps failing: restarted up to its limit, then the launcher exits 1
#      naming it.
# usage: msk_launch.sh BUILD_DIR REPO DOMAIN
set -euo pipefail
build="$1" repo="$2" domain="$3"
test_name=msk_launch
source "$repo/tests/cli/lib.sh"
launch="$build/bin/msk-launch"
[ -x "$launch" ] || fail "no $launch"

deployment="$work/pipeline.textproto"
cat > "$deployment" <<END
name: "launchtest"
domain: $domain
bus { vendor: "cyclone" cyclone_config: "$ccfg" fastdds_config: "$fcfg" }
service { name: "scaling" program: "msk-scaling" args: ["--phantom", "--phantom-patient", "--publish", "--quiet"]
          restart { policy: ON_FAILURE max_restarts: 3 } }
service { name: "wrapping" program: "msk-wrapping" args: ["--model-subject", "phantom", "--quiet"] after: "scaling"
          restart { policy: ON_FAILURE max_restarts: 3 backoff_s: 0.2 } }
service { name: "fibres" program: "msk-fibres" vendor: "fastdds" args: ["--model-subject", "phantom", "--quiet"]
          after: "scaling" restart { policy: ON_FAILURE max_restarts: 3 } }
service { name: "fusion" program: "msk-fusion" vendor: "fastdds" args: ["--model-subject", "phantom", "--quiet"]
          after: "scaling" restart { policy: ON_FAILURE max_restarts: 3 } }
service { name: "source" program: "msk-motion-source" finite: true after: ["fusion", "wrapping", "fibres"]
          args: ["--phantom", "--wait-subscribers", "1", "--wait-timeout", "60", "--depth", "4096", "--quiet"] }
END
"$launch" check "$deployment" > "$work/check.out" || fail "check refused the test deployment"

"$launch" run "$deployment" --log-dir "$work/logs" --quiet > "$work/launch.out" 2> "$work/launch.err" &
launcher=$!
pids+=("$launcher")
wait_until() { "$launch" wait "$deployment" --timeout "$1" "${@:2}" >> "$work/wait.out" 2>> "$work/wait.err"; }

# 1. Every frame through the pipeline. The source sends the phantom's 240 frames once; the
# phantom has 3 muscles, so wrapping deforms (or supersedes) 720 surfaces.
wait_until 240 --until source.process==done --until source.frames_out==240 --until fusion.frames_out==240 \
  --until wrapping.frames_in==240 --until 'wrapping.frames_out+wrapping.frames_dropped==720' \
  --until 'fibres.frames_out+fibres.frames_dropped==wrapping.frames_out' ||
  fail "the pipeline did not carry every frame (see wait.err)"
"$launch" status "$deployment" --json > "$work/status1.json"
for s in scaling wrapping fibres fusion; do
  grep -q "\"service\":\"$s\",\"host\":\"localhost\",\"process\":\"ready\",\"state\":\"ready\"" "$work/status1.json" ||
    fail "$s is not ready: $(grep "\"$s\"" "$work/status1.json")"
done
fibre_sets="$(sed -n 's/.*"service":"fibres".*"frames_out":\([0-9]*\),.*/\1/p' "$work/status1.json")"
[ "${fibre_sets:-0}" -gt 0 ] || fail "no fibre sets"
echo "$test_name: pass 1: 240 of 240 frames fused and wrapped, $fibre_sets fibre sets"

# 2. SIGKILL wrapping; the launcher restarts it.
old_pid="$(sed -n 's/.*"service":"wrapping","host":"localhost","process":"[a-z]*","state":"[a-z]*","pid":\([0-9]*\),.*/\1/p' "$work/status1.json")"
[ -n "$old_pid" ] && [ "$old_pid" -gt 0 ] || fail "no pid for wrapping in status"
kill -KILL "$old_pid"
wait_until 60 --until wrapping.restarts==1 --until wrapping.process==ready --until "wrapping.pid!=$old_pid" \
  --until wrapping.last_exit==137 || fail "wrapping was not restarted (see wait.err)"
echo "$test_name: wrapping (pid $old_pid) killed, restarted once, ready again"
# A second pass of the source flows through the new process.
"$build/bin/msk-motion-source" --phantom --vendor cyclone --domain "$domain" --config "$ccfg" \
  --wait-subscribers 1 --wait-timeout 60 --depth 4096 --quiet > "$work/source2.out" 2>&1 ||
  fail "the second source pass failed"
# Fusion fuses all of it; the new wrapping process takes what reaches it (a volatile reader
# misses what fusion sends before the two have matched: failover without loss is a standby's
# job), and everything it deforms is turned into fibres.
old_out="$(sed -n 's/.*"service":"wrapping".*"frames_out":\([0-9]*\),.*/\1/p' "$work/status1.json")"
wait_until 120 --until fusion.frames_out==480 --until 'wrapping.frames_in>=200' --until wrapping.restarts==1 \
  --until 'wrapping.frames_out+wrapping.frames_dropped==wrapping.frames_in*3' \
  --until "fibres.frames_out+fibres.frames_dropped==wrapping.frames_out+$old_out" ||
  fail "the pipeline did not flow again after the restart (see wait.err)"
"$launch" status "$deployment" > "$work/status2.txt"
grep -E '^wrapping +localhost +ready +ready' "$work/status2.txt" | grep -qE ' 1 +' || fail "status: $(cat "$work/status2.txt")"
"$launch" status "$deployment" --json > "$work/status2.json"
echo "$test_name: pass 2: $(sed -n 's/.*"service":"wrapping".*"frames_in":\([0-9]*\),.*/\1/p' "$work/status2.json") of 240 frames through the restarted wrapping"

# 3. SIGTERM: everything stops, in reverse start order, exit 0.
kill -TERM "$launcher"
rc=0
wait "$launcher" || rc=$?
[ "$rc" -eq 0 ] || fail "msk-launch exited $rc after SIGTERM"
order="$(grep -oE '^msk-launch: [a-z]+ \[localhost\] stopped' "$work/launch.out" | awk '{print $2}' | paste -sd' ')"
[ "$order" = "fusion fibres wrapping scaling" ] || fail "stop order '$order'"
grep -q "deployment 'launchtest' stopped" "$work/launch.out" || fail "no final line"

# 4. A service that cannot run: restarted up to its limit, then the launcher names it.
cat > "$work/failing.textproto" <<END
name: "failing"
domain: $((domain + 1))
bus { cyclone_config: "$ccfg" }
service { name: "fusion" program: "msk-fusion" args: ["--no-such-option"] restart { policy: ON_FAILURE max_restarts: 2 backoff_s: 0.1 } }
END
rc=0
"$launch" run "$work/failing.textproto" --log-dir "$work/logs2" --quiet > "$work/failing.out" 2> "$work/failing.err" || rc=$?
[ "$rc" -eq 1 ] || fail "a failing deployment exited $rc"
grep -q "msk-launch: failed: fusion" "$work/failing.err" || fail "the failed service was not named"
grep -q "no restart left (2 of 2 done)" "$work/failing.out" || fail "restarts not counted: $(cat "$work/failing.out")"
echo "$test_name: a failing service: 2 restarts, then named, exit 1"
echo "$test_name: ok"
