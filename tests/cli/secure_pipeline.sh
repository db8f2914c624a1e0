#!/usr/bin/env bash
# The phantom pipeline with DDS Security on, every service a process started by msk-launch
# from a deployment file with a security section, the vendors alternating stage by stage
# (scaling, wrapping, the viewer and the source on Cyclone DDS; fusion, fibres and the recorder
# on Fast DDS), frames lossless:
#   1. msk-security creates the material: one identity per service instance and tool, private
#      keys mode 0600, each identity's folder checked as a participant would;
#   2. every one of the walk's 240 frames is fused, wrapped and turned into fibres for each of
#      the 3 muscles (read from status/services through the secured monitor identity), and the
#      secured recorder has every line set, surface and fibre set of every frame;
#   3. the recording replayed by a secured player (an identity with the player's permissions,
#      Cyclone) into a second secured recorder (Cyclone; see the README's limits for the
#      mixed pairs of a player and a recorder): every fibre set again;
#   4. a plain (unsecured) monitor of the same domain sees no service at all.
# usage: secure_pipeline.sh BUILD_DIR REPO DOMAIN PORT
set -euo pipefail
build="$1" repo="$2" domain="$3" port="$4"
test_name=secure_pipeline
source "$repo/tests/cli/lib.sh"
bin="$build/bin"
deployment="$work/secure.textproto"
frames=240 muscles=3
# In about 1 run of 9 a Fast DDS service never authenticated with its Cyclone peers (README,
# "Limits"): as in any deployment, the launcher restarts a service not ready in time.
retry='restart { policy: ON_FAILURE max_restarts: 2 } ready_timeout_s: 30'
cat > "$deployment" <<END
name: "securetest"
domain: $domain
bus { vendor: "cyclone" cyclone_config: "$ccfg" fastdds_config: "$fcfg" stream_mode: "lossless" }
security { dir: "sec" }
service { name: "scaling" program: "msk-scaling" args: ["--phantom", "--phantom-patient", "--publish", "--quiet"] }
service { name: "fusion" program: "msk-fusion" vendor: "fastdds" args: ["--model-subject", "phantom", "--quiet"]
          after: "scaling" $retry }
service { name: "wrapping" program: "msk-wrapping" args: ["--model-subject", "phantom", "--quiet"] after: "scaling"
          $retry }
service { name: "fibres" program: "msk-fibres" vendor: "fastdds" args: ["--model-subject", "phantom", "--quiet"]
          after: "scaling" $retry }
service { name: "viewer" program: "msk-viewer" port: $port args: ["--model-subject", "phantom", "--quiet"] }
service { name: "recorder" program: "msk-bag" vendor: "fastdds"
          args: ["record", "--topic", "motion/regions", "--topic", "muscle/lines", "--topic", "muscle/mesh",
                 "--topic", "muscle/fibres", "-o", "$work/run.mcap", "--ready-when-matched", "muscle/fibres",
                 "--quiet"] after: "scaling" }
service { name: "source" program: "msk-motion-source" finite: true
          after: ["fusion", "wrapping", "fibres", "viewer", "recorder"]
          args: ["--phantom", "--fast", "--wait-subscribers", "2", "--wait-timeout", "60", "--quiet"] }
END
"$bin/msk-launch" check "$deployment" > "$work/check.out" || fail "check refused the secured deployment"

# 1. The material.
"$bin/msk-security" create "$deployment" > "$work/create.out" || fail "msk-security create failed"
sec="$work/sec"
for s in scaling fusion wrapping fibres viewer recorder source launcher-cyclone monitor-cyclone; do
  [ "$(stat -c %a "$sec/$s/key.pem")" = 600 ] || fail "$s's private key is mode $(stat -c %a "$sec/$s/key.pem")"
  "$bin/msk-security" check "$sec/$s" > /dev/null || fail "$s's identity does not check"
done
[ "$(stat -c %a "$sec/ca")" = 700 ] || fail "the CA folder is mode $(stat -c %a "$sec/ca")"
grep -q "CN=fusion,OU=fastdds-" "$work/create.out" || fail "fusion's subject: $(grep fusion "$work/create.out")"

# 2. The pipeline, secured.
"$bin/msk-launch" run "$deployment" --log-dir "$work/logs" --quiet > "$work/launch.out" 2> "$work/launch.err" &
launcher=$!
pids+=("$launcher")
# Each wait is a new monitor participant: a secured status stream from a Fast DDS service
# sometimes stops reaching one monitor for good while it reaches a new one (README, "Limits").
carried=""
for _ in 1 2 3 4 5 6 7 8; do
  if "$bin/msk-launch" wait "$deployment" --timeout 30 --until source.process==done --until fusion.frames_out==$frames \
    --until wrapping.frames_out==$((frames * muscles)) --until fibres.frames_out==$((frames * muscles)) \
    --until recorder.frames_in==$((frames * (1 + 3 * muscles))) > "$work/wait.out" 2> "$work/wait.err"; then
    carried=1
    break
  fi
done
[ -n "$carried" ] ||
  fail "the secured pipeline did not carry every frame (see wait.err; logs: $(tail -n 3 "$work"/logs/*.log | tr '\n' ' '))"
"$bin/msk-launch" status "$deployment" --json > "$work/status.json"
# The permissions are the table of what each program really does: every service's participant
# writes a topic of each pattern its grant allows, and nothing else (the writers side; a grant
# missing a topic would have failed the service at start).
"$bin/msk-security" add "$deployment" observer --as "msk-bag record" --vendor fastdds > /dev/null || fail "add observer"
MSK_DDS_SECURITY="$sec/observer" "$build/tests/msk-secure-peer" fastdds "$domain" "" "$fcfg" writers 60 \
  scaling fusion wrapping fibres viewer recorder \
  > "$work/writers.out" 2> "$work/writers.err" || fail "msk-secure-peer writers failed"
for s in scaling fusion wrapping fibres viewer recorder; do
  openssl smime -verify -text -in "$sec/$s/permissions.p7s" -CAfile "$sec/$s/permissions_ca.pem" \
    > "$work/$s-permissions.xml" 2> /dev/null || fail "$s's permissions do not verify"
done
python3 - "$work" scaling fusion wrapping fibres viewer recorder <<'PY' || fail "writers and grants differ: $(cat "$work/writers.out")"
import fnmatch, re, sys
work, services = sys.argv[1], sys.argv[2:]
writes = {l.split()[1]: set(l.split()[2].split(",")) for l in open(work + "/writers.out") if l.startswith("writes ")}
for s in services:
    xml = open("%s/%s-permissions.xml" % (work, s)).read()
    grants = re.findall(r"<topic>([^<]*)</topic>", re.search(r"<publish>(.*?)</publish>", xml, re.S).group(1))
    actual = writes.get(s, set())
    assert actual, (s, "no writer seen")
    for t in actual:
        assert any(fnmatch.fnmatchcase(t, g) for g in grants), (s, t, "written but not granted", grants)
    for g in grants:
        assert any(fnmatch.fnmatchcase(t, g) for t in actual), (s, g, "granted but never written", sorted(actual))
    print("secure_pipeline: %s writes %s, as its grant allows (%s)" % (s, ",".join(sorted(actual)), ",".join(grants)))
PY
# 4. A plain monitor of the same domain sees none of it.
"$bin/msk-launch" status --domain "$domain" --vendor cyclone --config "$ccfg" --json --listen 3 > "$work/plain.json" \
  2> "$work/plain.err" || true
if grep -q '"service":"fusion"' "$work/plain.json"; then fail "an unsecured monitor read the secured status"; fi
kill -TERM "$launcher"
rc=0
wait "$launcher" || rc=$?
[ "$rc" -eq 0 ] || fail "msk-launch exited $rc after SIGTERM"
"$bin/msk-bag" frames --json "$work/run.mcap" > "$work/frames.json" || fail "msk-bag frames failed"
check_frames() {
  python3 - "$1" "$frames" "$muscles" "${@:2}" <<'PY' || fail "frames missing in $1: $(head -c 2000 "$1")"
import json, sys
rows, frames, muscles = [json.loads(l) for l in open(sys.argv[1]) if l.strip()], int(sys.argv[2]), int(sys.argv[3])
for topic in sys.argv[4:]:
    got = [r for r in rows if r["topic"] == topic]
    assert len(got) == (1 if topic.startswith("motion/") else muscles), (topic, len(got))
    for r in got:
        assert r["first"] == 0 and r["last"] == frames - 1 and r["frames"] == frames and r["missing"] == 0, (topic, r)
PY
}
check_frames "$work/frames.json" motion/regions muscle/lines muscle/mesh muscle/fibres
echo "$test_name: secured, vendors alternating: $frames of $frames frames x $muscles muscles fused, wrapped, decomposed and recorded"

# 3. A secured player into a second secured recorder.
"$bin/msk-security" add "$deployment" player --as "msk-bag play" --vendor cyclone > /dev/null || fail "add player"
"$bin/msk-security" add "$deployment" replay-recorder --as "msk-bag record" --vendor cyclone > /dev/null ||
  fail "add replay-recorder"
MSK_SERVICE_NAME=replay-recorder "$bin/msk-bag" record --vendor cyclone --domain "$domain" --config "$ccfg" --security "$sec/replay-recorder" \
  --topic muscle/fibres -o "$work/replay.mcap" --quiet > "$work/replay-record.out" 2>&1 &
recorder=$!
pids+=("$recorder")
"$bin/msk-bag" play "$work/run.mcap" --vendor cyclone --domain "$domain" --config "$ccfg" --security "$sec/player" \
  --topic muscle/fibres --fast --wait-readers 60 > "$work/play.out" 2>&1 || fail "the secured player failed: $(tail -3 "$work/play.out")"
wait_for grep -q "published $((frames * muscles)) samples" "$work/play.out" || fail "the player did not publish every fibre set"
"$bin/msk-launch" wait --vendor cyclone --domain "$domain" --config "$ccfg" --security "$sec/monitor-cyclone" \
  --timeout 60 --until replay-recorder.frames_in==$((frames * muscles)) >> "$work/wait.out" 2>> "$work/wait.err" ||
  fail "the replay recorder did not receive every fibre set (see wait.err)"
kill -INT "$recorder"
wait "$recorder" || fail "the replay recorder exited $?"
"$bin/msk-bag" frames --json "$work/replay.mcap" > "$work/replay-frames.json" || fail "msk-bag frames (replay) failed"
check_frames "$work/replay-frames.json" muscle/fibres
echo "$test_name: a secured player into a secured recorder: every fibre set of every frame"
echo "$test_name: ok"
