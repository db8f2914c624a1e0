#!/usr/bin/env bash
# msk-fusion with whole-model inverse kinematics as processes across vendors, as an OpenSim
# user runs it: the gait2392 subject01 model published from its .osim (Cyclone), msk-fusion
# --ik-setup subject01_Setup_IK.xml (Fast DDS), the walk streamed from its TRC (Cyclone).
# Retargeting is asked for too and runs on every frame; --frames ends the run. Checked: every region solved in all 151 frames; the .mot has OpenSim's header, every
# coordinate of the .osim (the pelvis's six included) in the model's order and the setup's
# time range (121 rows, 0.5 to 2.5 s); the pelvis stands about a metre up; the marker errors
# .sto has OpenSim's three columns with RMS errors below 3 cm. Then the round trip: that .mot
# played through the model's own kinematics (msk-motion-source --mot --osim: its 39 markers as
# the markers) and fused back by msk-fusion --osim gives every coordinate back within 0.01°
# and 0.01 mm. Last, the walk with 10 % of its marker samples removed and two markers swapped
# for 20 frames: every frame solved, no NaN, each coordinate's change from the clean run printed.
# usage: fusion_ik.sh BUILD_DIR REPO DOMAIN DATA_ROOT
set -euo pipefail
build="$1" repo="$2" domain="$3" data="$4"
test_name=fusion_ik
source "$repo/tests/cli/lib.sh"
dir="$data/gait2392-subject01"
[[ -f $dir/subject01_Setup_IK.xml ]] || fail "the gait2392 subject01 data is not in $data"
bin="$build/bin"
cyclone=(--vendor cyclone --domain "$domain" --config "$ccfg")
fastdds=(--vendor fastdds --domain "$domain" --config "$fcfg")
command -v node > /dev/null || fail "node not found: Foxglove's libraries cannot run"
# motion/joints and fusion's status recorded (Cyclone), to read them as Foxglove does.
"$bin/msk-bag" record "${cyclone[@]}" --topic motion/joints --topic status/services -o "$work/ik.mcap" --quiet \
  > "$work/record.out" 2>&1 &
recorder=$!
pids+=("$recorder")
"$bin/msk-model" publish --osim "$dir/subject01_simbody.osim" "${cyclone[@]}" --seconds 120 > "$work/model.out" 2>&1 &
pids+=($!)
"$bin/msk-fusion" "${fastdds[@]}" --ik-setup "$dir/subject01_Setup_IK.xml" --retarget --write-mot "$work/walk1_ik.mot" \
  --write-marker-errors "$work/walk1_ik_marker_errors.sto" --frames 151 --seconds 100 > "$work/fusion.out" 2>&1 &
fusion=$!
pids+=("$fusion")
"$bin/msk-motion-source" "${cyclone[@]}" --trc "$dir/subject01_walk1.trc" --fast --wait-subscribers 1 \
  --wait-timeout 60 > "$work/source.out" 2>&1 || fail "the source failed"
wait "$fusion" || fail "msk-fusion exited $?"
[ "$(grep -c "solved 151/151 frames" "$work/fusion.out")" = 12 ] || fail "not every region solved in every frame"
grep -q "inverse kinematics converged in 151/151 frames" "$work/fusion.out" || fail "not every frame converged"
# The Kalman retargeting runs on this model too (its toes, without markers or geometry, keep
# their solved motion), every frame.
grep -q "retargeted 151/151 frames onto a skeleton of 13 points" "$work/fusion.out" ||
  fail "the retargeting did not run on every frame"
grep -q "retargeting is off" "$work/fusion.out" && fail "the retargeting was switched off"
grep -q "done: 151 frames fused" "$work/fusion.out" || fail "the run did not fuse its 151 frames"
kill -INT "$recorder"
wait "$recorder" || fail "msk-bag record exited $?"

mot="$work/walk1_ik.mot"
[ "$(sed -n 1p "$mot")" = Coordinates ] && grep -qx "nRows=121" "$mot" && grep -qx "nColumns=24" "$mot" &&
  grep -qx "inDegrees=yes" "$mot" || fail "the .mot header: $(head -6 "$mot")"
# The .osim's coordinates, in its order (the <Coordinate name="..."> elements).
want="time $(grep -o '<Coordinate name="[^"]*"' "$dir/subject01_simbody.osim" | sed 's/.*name="\(.*\)"/\1/' | paste -sd' ')"
got="$(sed -n '/^endheader$/{n;p;q}' "$mot" | tr '\t' ' ')"
[ "$got" = "$want" ] || fail "the .mot columns are
  $got
not the .osim's
  $want"
awk -F'\t' 'f && NR > 0 { n++; t[n] = $1; ty[n] = $6 } /^time/ { f = 1 }
  END { if (n != 121 || t[1] != 0.5 || t[n] < 2.49 || t[n] > 2.51) exit 1; for (i = 1; i <= n; ++i) if (ty[i] < 0.8) exit 2 }' \
  "$mot" || fail "the .mot rows: times 0.5..2.5 s and pelvis_ty above 0.8 m expected"

errors="$work/walk1_ik_marker_errors.sto"
[ "$(sed -n '/^endheader$/{n;p;q}' "$errors" | tr '\t' ' ')" = "time total_squared_error marker_error_RMS marker_error_max" ] ||
  fail "the marker errors columns: $(sed -n '/^endheader$/{n;p;q}' "$errors")"
rms_max=$(awk -F'\t' 'f { if ($3 > m) m = $3 } /^time/ { f = 1 } END { print m }' "$errors")
awk -v m="$rms_max" 'BEGIN { exit !(m > 0 && m < 0.03) }' || fail "the largest marker RMS is $rms_max m"
# On the bus as Foxglove decodes it: every motion/joints frame carries every coordinate of the
# .osim by name, in its order, and OpenSim's marker errors; fusion's status the same figures.
node "$repo/tests/tools/mcap-validate/ik_joints.mjs" "$work/ik.mcap" > "$work/ik.json" ||
  fail "Foxglove's libraries did not decode the recording: $(cat "$work/ik.json")"
python3 - "$work/ik.json" "${want#time }" <<'PY' || fail "motion/joints or status/services: $(cat "$work/ik.json")"
import json, sys
j, want = json.load(open(sys.argv[1])), sys.argv[2].split()
assert j["joints"] == 151 and j["solved"] == 151, (j["joints"], j["solved"])
assert j["names"] == want and j["same_names"], j["names"]
assert 0 < j["rms_max"] < 0.03 and j["rms_max"] <= j["max_max"] < 0.15, (j["rms_max"], j["max_max"])
assert j["min"]["pelvis_ty"] > 0.8, j["min"]["pelvis_ty"]
f = j["status_figures"]
assert f["markers_used"] > 30 and 0 < f["marker_error_rms"] < 0.03 and f["marker_error_max"] >= f["marker_error_rms"], f
print("fusion_ik: motion/joints: 151 frames of %d coordinates, RMS at most %.1f mm, the largest error most often at %s"
      % (len(want), j["rms_max"] * 1e3, max(j["max_markers"], key=j["max_markers"].get)))
PY
echo "$test_name: 151 frames solved, 121 rows of the .osim's 23 coordinates from 0.5 to 2.5 s, marker RMS at most $rms_max m"

# The round trip, the vendors the other way round.
"$bin/msk-fusion" "${cyclone[@]}" --osim "$dir/subject01_simbody.osim" --write-mot "$work/back.mot" --frames 121 \
  --seconds 100 > "$work/back.out" 2>&1 &
fusion=$!
pids+=("$fusion")
"$bin/msk-motion-source" "${fastdds[@]}" --mot "$mot" --osim "$dir/subject01_simbody.osim" --fast \
  --wait-subscribers 1 --wait-timeout 60 > "$work/source-mot.out" 2>&1 || fail "the .mot source failed"
wait "$fusion" || fail "msk-fusion --osim exited $?"
# Row by row (the times differ: the second run starts at frame 0), the largest difference per
# kind of column: degrees for the rotations, metres for the pelvis translations.
worst=$(paste <(sed -n '/^time/,$p' "$mot") <(sed -n '/^time/,$p' "$work/back.mot") | awk -F'\t' '
  NR == 1 { n = NF / 2; for (c = 2; c <= n; ++c) { if ($c != $(c + n)) bad = 1; tr[c] = ($c ~ /_t[xyz]$/) }; next }
  { rows++; for (c = 2; c <= n; ++c) { d = $c - $(c + n); if (d < 0) d = -d; if (tr[c]) { if (d > t) t = d } else if (d > r) r = d } }
  END { if (bad || rows != 121) print "columns or rows differ"; else printf "%.2e %.2e\n", r, t }')
case "$worst" in *differ*) fail "the round trip: $worst";; esac
read -r rotation translation <<< "$worst"
awk -v r="$rotation" -v t="$translation" 'BEGIN { exit !(r < 0.01 && t < 1e-5) }' ||
  fail "the round trip: rotations within $rotation deg, translations within $translation m"
echo "$test_name: round trip through the model's markers: every coordinate within $rotation deg and $translation m"
# Marker gaps and a labelling error through the bus: the same trial with 10 % of its marker
# samples removed at random and two thigh markers swapped in rows 60..79 (1.0..1.3 s): no
# NaN, every frame solved, and how far each coordinate moved from the clean run.
"$bin/msk-fusion" "${fastdds[@]}" --ik-setup "$dir/subject01_Setup_IK.xml" --write-mot "$work/gaps.mot" \
  --frames 151 --seconds 100 > "$work/gaps.out" 2>&1 &
fusion=$!
pids+=("$fusion")
"$bin/msk-motion-source" "${cyclone[@]}" --trc "$dir/subject01_walk1.trc" --drop-fraction 0.1 --drop-seed 3 \
  --swap R.Thigh.Upper,R.Thigh.Front:60:20 --fast --wait-subscribers 1 --wait-timeout 60 > "$work/source-gaps.out" 2>&1 ||
  fail "the source with gaps failed"
wait "$fusion" || fail "msk-fusion on the trial with gaps exited $?"
grep -q "removed [0-9]* of [0-9]* marker samples at random" "$work/source-gaps.out" || fail "no samples removed"
[ "$(grep -c "solved 151/151 frames" "$work/gaps.out")" = 12 ] || fail "with gaps, not every region solved in every frame"
grep -q "inverse kinematics converged in 151/151 frames" "$work/gaps.out" || fail "with gaps, not every frame converged"
grep -qi "nan" "$work/gaps.mot" && fail "NaN in the .mot of the trial with gaps"
# Per coordinate, the largest change from the clean run over all rows and over rows from 1.45 s
# on (past the swap); rotations in degrees, translations in mm.
paste <(sed -n '/^time/,$p' "$mot") <(sed -n '/^time/,$p' "$work/gaps.mot") | awk -F'\t' '
  NR == 1 { n = NF / 2; for (c = 2; c <= n; ++c) { name[c] = $c; tr[c] = ($c ~ /_t[xyz]$/) }; next }
  { rows++; for (c = 2; c <= n; ++c) { d = $c - $(c + n); if (d < 0) d = -d; if (tr[c]) d *= 1000
      if (d > all[c]) all[c] = d; if ($1 >= 1.45 && d > after[c]) after[c] = d } }
  END { if (rows != 121) { print "rows " rows; exit 1 }
    for (c = 2; c <= n; ++c) printf "%s %.3f %.3f %s\n", name[c], all[c], after[c], tr[c] ? "mm" : "deg" }' \
  > "$work/gaps-change.txt" || fail "the .mot with gaps: $(cat "$work/gaps-change.txt")"
echo "$test_name: 10 % of the samples removed, R.Thigh.Upper/R.Thigh.Front swapped in rows 60-79: largest change"
echo "$test_name: from the clean run per coordinate (all rows; from 1.45 s on):"
awk '{ printf "  %-18s %8.3f %8.3f %s\n", $1, $2, $3, $4 }' "$work/gaps-change.txt"
# Reported, not bounded: with three pelvis markers, losing one leaves the pelvis's tilt to the
# legs and trunk, and the acromia (about 80 mm from the model's) set the lumbar rotation; the
# gaps must be seen, though.
awk '$2 > 0 { seen = 1 } END { exit !seen }' "$work/gaps-change.txt" || fail "the gaps changed nothing"
echo "$test_name: ok"
