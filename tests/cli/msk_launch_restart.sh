#!/usr/bin/env bash
# A stage restarted by the launcher alone (no standby), live at 100 Hz: msk-fusion is killed
# with SIGKILL mid-stream; the launcher restarts it, the new process gets the model from
# transient-local data and fuses again; a recorder records motion/markers and motion/regions.
# The recording shows exactly which frames have no poses (msk-bag frames); the restarted
# process's status counts the frames it never got (frames_missed, from the frame file the
# process before left in $MSK_STATE_DIR): every frame the recording lacks, and at most the few
# of the killed process's last spin besides (the new process holds its output until the readers
# the one before had have matched it, so nothing it puts out is lost to discovery). Prints
# the time from the kill to the first poses of the new process (a figure, not a check).
# usage: msk_launch_restart.sh BUILD_DIR REPO DOMAIN
set -euo pipefail
build="$1" repo="$2" domain="$3"
test_name=msk_launch_restart
source "$repo/tests/cli/lib.sh"
launch="$build/bin/msk-launch" bag="$build/bin/msk-bag"
frames=1500

deployment="$work/restart.textproto"
cat > "$deployment" <<END
name: "restarttest"
domain: $domain
bus { vendor: "cyclone" cyclone_config: "$ccfg" fastdds_config: "$fcfg" }
service { name: "scaling" program: "msk-scaling" args: ["--phantom", "--phantom-patient", "--publish", "--quiet"] }
service { name: "recorder" program: "msk-bag" vendor: "fastdds" after: "scaling"
          args: ["record", "-o", "$work/run.mcap", "--topic", "motion/markers", "--topic", "motion/regions", "--quiet"] }
service { name: "fusion" program: "msk-fusion" args: ["--model-subject", "phantom", "--quiet"] after: "scaling"
          restart { policy: ON_FAILURE max_restarts: 3 backoff_s: 0.2 } }
service { name: "source" program: "msk-motion-source" finite: true after: ["fusion", "recorder"]
          args: ["--phantom", "--loop", "--frames", "$frames", "--wait-subscribers", "2", "--wait-timeout", "60",
                 "--settle", "1", "--linger", "2", "--quiet"] }
END
"$launch" run "$deployment" --log-dir "$work/logs" --quiet > "$work/launch.out" 2> "$work/launch.err" &
launcher=$!
pids+=("$launcher")
wait_until() { "$launch" wait "$deployment" --timeout "$1" "${@:2}" >> "$work/wait.out" 2>> "$work/wait.err"; }

wait_until 120 --until 'source.frames_out>=300' --until 'fusion.frames_out>=250' ||
  fail "the stream did not start (see wait.err)"
"$launch" status "$deployment" --json > "$work/status1.json"
old_pid="$(sed -n 's/.*"service":"fusion","host":"localhost","process":"[a-z]*","state":"[a-z]*","pid":\([0-9]*\),.*/\1/p' "$work/status1.json")"
[ -n "$old_pid" ] && [ "$old_pid" -gt 0 ] || fail "no pid for fusion in status"
kill -KILL "$old_pid"
killed_at="$(date +%s.%N)"
wait_until 60 --until fusion.restarts==1 --until "fusion.pid!=$old_pid" --until 'fusion.frames_out>0' ||
  fail "fusion was not restarted or fused nothing (see wait.err)"
back_at="$(date +%s.%N)"
echo "$test_name: fusion (pid $old_pid) killed; the restarted process put out poses $(echo "$back_at - $killed_at" | bc) s later (as seen by msk-launch wait, which polls)"

last=$((frames - 1))
wait_until 120 --until source.process==done --until "fusion.last_frame==$last" ||
  fail "the restarted fusion did not reach frame $last (see wait.err)"
"$launch" status "$deployment" --json > "$work/status2.json"
missed_status="$(sed -n 's/.*"service":"fusion".*"frames_missed":\([0-9]*\),.*/\1/p' "$work/status2.json")"
kill -TERM "$launcher"
wait "$launcher" || fail "msk-launch did not stop cleanly"

"$bag" frames --json "$work/run.mcap" > "$work/frames.json"
field() { sed -n "s|.*\"topic\":\"$1\".*\"$2\":\\([0-9]*\\).*|\\1|p" "$work/frames.json"; }
[ "$(field motion/markers missing)" = 0 ] || fail "the recording lost markers: $(cat "$work/frames.json")"
missed_recording="$(field motion/regions missing)"
[ "$(field motion/regions last)" = "$last" ] || fail "poses end at $(field motion/regions last), not $last"
[ "${missed_recording:-0}" -gt 0 ] || fail "no poses missing: the kill came to nothing? $(cat "$work/frames.json")"
# The restarted process counts every frame the recording lacks. It can count a few more: the
# killed process writes its frame file once per spin, after publishing, so frames it put out
# in the spin it was killed in are counted as missed too (one CI run: 27 counted, 26 missing).
[ "${missed_status:-0}" -gt 0 ] && [ "$missed_status" -ge "$missed_recording" ] &&
  [ "$missed_status" -le $((missed_recording + 5)) ] ||
  fail "the restarted fusion counts ${missed_status:-?} missed frames, the recording misses $missed_recording ($(cat "$work/frames.json"))"
echo "$test_name: $missed_recording of $frames frames have no poses ($(sed -n 's|.*"topic":"motion/regions".*"missing_ranges":"\([^"]*\)".*|\1|p' "$work/frames.json")); the restarted fusion counts $missed_status"
