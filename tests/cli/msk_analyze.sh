#!/usr/bin/env bash
# msk-analyze end to end, as processes under msk-launch:
# 1. the phantom's walk through deploy/demo.textproto (vendors alternating), twice: every
#    frame of every muscle through (the summary's samples), the storage files valid by OpenSim's
#    format (tests/tools/sto_check.py, not our reader) and byte-identical between the two runs,
#    a .pvd per muscle listing every frame, the fibres' moment arms about each hip coordinate;
#    and a recording of the walk's markers played as the trial gives the same tables; the
#    fibres in kinematic mode get moment arms too;
#    the quick run (--in-process, the phantom model) gives the same tables;
# 2. gait2392 subject01_walk1 on its .osim (lines of action only) with its IK setup: the
#    MuscleAnalysis_MomentArm_hip_flexion_r.sto of its 92 muscles, flexors positive and
#    extensors negative; in process the same tables.
# usage: msk_analyze.sh BUILD_DIR REPO DOMAIN (uses DOMAIN, DOMAIN+1, DOMAIN+2)
set -euo pipefail
build="$1" repo="$2" domain="$3"
test_name=msk_analyze
source "$repo/tests/cli/lib.sh"
analyze="$build/bin/msk-analyze"
check="$repo/tests/tools/sto_check.py"
data="${MSK_DATA_ROOT:-$repo/../shared/data}"

for run in a b; do
  d=$((domain + $([ "$run" = a ] && echo 0 || echo 1)))
  "$analyze" --deploy "$repo/deploy/demo.textproto" --phantom-walk --out "$work/$run" --domain "$d" --quiet \
    --timeout 300 > "$work/analyze-$run.out" 2>&1 || fail "run $run failed: $(tail -5 "$work/analyze-$run.out")"
done
grep -q "240 frames sent, 240 fused; 3 muscles (3 with surfaces): 720 deformed surfaces, 720 fibre sets" \
  "$work/analyze-a.out" || fail "not every frame through: $(cat "$work/analyze-a.out")"
python3 "$check" "$work"/a/*.sto "$work"/a/*.mot > "$work/sto.json" || fail "a storage file breaks OpenSim's format"
python3 - "$work/a" "$work/sto.json" <<'PY' || fail "the results are not what the run delivered"
import json, sys, os, xml.etree.ElementTree as ET
out = sys.argv[1]
s = json.load(open(os.path.join(out, "phantom_walk_summary.json")))
assert s["frames"] == 240 and s["missing_cells"] == 0 and not s["problems"], s
assert s["samples"] == {"motion/joints": 240, "muscle/lines": 720, "muscle/mesh": 720, "muscle/fibres": 720}, s["samples"]
files = {j["file"].rsplit("/", 1)[1]: j for j in map(json.loads, open(sys.argv[2]))}
for q in ("hip_flexion_r", "hip_adduction_r", "hip_rotation_r"):
    f = files["phantom_walk_MuscleAnalysis_MomentArm_%s.sto" % q]
    assert f["rows"] == 240 and f["name"] == "MomentArm_" + q and len(f["labels"]) == 3, f
    for m in s["muscles"]:
        assert files["phantom_walk_%s_FibreMomentArm_%s.sto" % (m, q)]["rows"] == 240
for m in s["muscles"]:
    for kind in ("surfaces", "fibres"):
        steps = ET.parse(os.path.join(out, kind, m + ".pvd")).getroot().findall(".//DataSet")
        assert len(steps) == 240, (kind, m, len(steps))
        assert all(os.path.exists(os.path.join(out, kind, d.get("file"))) for d in steps)
PY
# The fibres in kinematic mode (seed 001's blend) get their moment arms too.
sed '/program: "msk-fibres"/{n;n;s/"--quiet"\]/"--mode", "kinematic", "--quiet"]/}' "$repo/deploy/demo.textproto" \
  > "$work/kinematic.textproto"
grep -q '"kinematic"' "$work/kinematic.textproto" || fail "no fibres service to put in kinematic mode"
"$analyze" --deploy "$work/kinematic.textproto" --deploy-dir "$repo/deploy" --phantom-walk --out "$work/k" \
  --domain $((domain + 1)) --quiet --timeout 300 > "$work/analyze-k.out" 2>&1 || fail "the kinematic run failed"
# Moment arms by their definition, end to end: along the trial each line's and each fibre's
# length changes from frame to frame by -sum_q r_q dq (midpoint arms, the .mot's coordinates).
for run in a k; do
python3 - "$work/$run" <<'PY' || fail "$run: the moment arms do not predict the lengths along the trial"
import math, statistics, sys
d = sys.argv[1] + "/phantom_walk"
def read(f):
    lines = open(f).read().split("\n")
    i = lines.index("endheader")
    return lines[i + 1].split("\t"), [list(map(float, l.split("\t"))) for l in lines[i + 2:] if l]
coords = ("hip_flexion_r", "hip_adduction_r", "hip_rotation_r")
names, ik = read(d + "_ik.mot")
q = {c: [r[names.index(c)] * math.pi / 180 for r in ik] for c in coords}
def check(what, length_file, arm_file):
    cols, L = read(length_file)
    R = {c: read(arm_file(c))[1] for c in coords}
    for k in range(1, len(cols)):
        steps, errors = [], []
        for t in range(len(L) - 1):
            dl = L[t + 1][k] - L[t][k]
            predicted = -sum(0.5 * (R[c][t][k] + R[c][t + 1][k]) * (q[c][t + 1] - q[c][t]) for c in coords)
            steps.append(abs(dl)), errors.append(abs(dl - predicted))
        step, error = statistics.median(steps), statistics.median(errors)
        print(f"{what} {cols[k]}: median step {1e6 * step:.1f} um, misprediction {1e6 * error:.3f} um")
        assert error < 0.002 * step, (what, cols[k], step, error)
check("line", d + "_MuscleAnalysis_Length.sto", lambda c: d + "_MuscleAnalysis_MomentArm_" + c + ".sto")
for m in ("iliopsoas_r", "gluteus_r", "adductor_r"):
    check(m, d + "_" + m + "_FibreLength.sto", lambda c: d + "_" + m + "_FibreMomentArm_" + c + ".sto")
PY
done
for f in "$work"/a/*.sto "$work"/a/*.mot "$work"/a/*.csv; do
  cmp -s "$f" "$work/b/$(basename "$f")" || fail "$(basename "$f") differs between two runs of the same trial"
done

# The quick run: the same nodes in msk-analyze's own process (Fast DDS here; the deployment
# alternates vendors) give the same tables, byte for byte.
"$analyze" --model phantom --phantom-walk --in-process --vendor fastdds --fastdds-config "$fcfg" --out "$work/i" \
  --domain "$domain" --quiet --timeout 300 > "$work/analyze-i.out" 2>&1 || fail "the in-process run failed"
grep -q "240 frames sent, 240 fused; 3 muscles (3 with surfaces): 720 deformed surfaces, 720 fibre sets" \
  "$work/analyze-i.out" || fail "not every frame through in process: $(cat "$work/analyze-i.out")"
for f in "$work"/a/*.sto "$work"/a/*.mot "$work"/a/*.csv; do
  cmp -s "$f" "$work/i/$(basename "$f")" || fail "$(basename "$f") of the in-process run differs from the launched run's"
done

# A recording of the same walk's markers (msk-bag) as the trial: the same tables, byte for byte.
cyclone=(--vendor cyclone --domain $((domain + 2)) --config "$ccfg")
"$build/bin/msk-bag" record "${cyclone[@]}" --topic motion/marker_set --topic motion/markers -o "$work/markers.mcap" \
  --quiet > "$work/record.out" 2>&1 &
recorder=$!
pids+=("$recorder")
"$build/bin/msk-motion-source" "${cyclone[@]}" --phantom --fast --wait-subscribers 1 --wait-timeout 60 --settle 1 \
  --linger 1 --quiet > "$work/source.out" 2>&1 || fail "the marker source failed"
kill -INT "$recorder"
wait "$recorder" || fail "msk-bag record exited $?"
"$analyze" --deploy "$repo/deploy/demo.textproto" --replay "$work/markers.mcap" --trial phantom_walk \
  --out "$work/replay" --domain $((domain + 2)) --quiet --timeout 300 > "$work/analyze-replay.out" 2>&1 ||
  fail "the replay failed: $(tail -5 "$work/analyze-replay.out")"
for f in "$work"/a/*.sto "$work"/a/*.mot "$work"/a/*.csv; do
  cmp -s "$f" "$work/replay/$(basename "$f")" || fail "$(basename "$f") of the replayed recording differs from the trial's"
done

osim="$data/gait2392-subject01"
"$analyze" --model "$osim/subject01_simbody.osim" --trc "$osim/subject01_walk1.trc" \
  --fusion-arg=--ik-setup --fusion-arg="$osim/subject01_Setup_IK.xml" --cyclone-config "$ccfg" \
  --out "$work/g" --domain $((domain + 2)) --quiet --timeout 300 > "$work/analyze-g.out" 2>&1 ||
  fail "gait2392 failed: $(tail -5 "$work/analyze-g.out")"
"$analyze" --model "$osim/subject01_simbody.osim" --trc "$osim/subject01_walk1.trc" --in-process \
  --fusion-arg=--ik-setup --fusion-arg="$osim/subject01_Setup_IK.xml" --cyclone-config "$ccfg" \
  --out "$work/gi" --domain $((domain + 2)) --quiet --timeout 300 > "$work/analyze-gi.out" 2>&1 ||
  fail "gait2392 in process failed: $(tail -5 "$work/analyze-gi.out")"
for f in "$work"/g/*.sto "$work"/g/*.mot; do
  cmp -s "$f" "$work/gi/$(basename "$f")" || fail "gait2392: $(basename "$f") in process differs from the launched run's"
done
python3 "$check" "$work/g/subject01_walk1_MuscleAnalysis_MomentArm_hip_flexion_r.sto" > "$work/g.json" ||
  fail "gait2392's moment arm file breaks OpenSim's format"
python3 - "$work/g" <<'PY' || fail "gait2392's hip flexion moment arms are wrong"
import sys
lines = open(sys.argv[1] + "/subject01_walk1_MuscleAnalysis_MomentArm_hip_flexion_r.sto").read().split("\n")
i = lines.index("endheader")
labels = lines[i + 1].split("\t")[1:]
rows = [list(map(float, l.split("\t")))[1:] for l in lines[i + 2:] if l]
# The setup's time_range (0.5 to 2.5 s) keeps 121 of the 151 frames, as OpenSim's IK tool does.
assert len(labels) == 92 and len(rows) == 121, (len(labels), len(rows))
times = [float(l.split("\t")[0]) for l in lines[i + 2:] if l]
assert abs(times[0] - 0.5) < 1e-9 and abs(times[-1] - 2.5) < 1e-9, (times[0], times[-1])
mean = {m: sum(r[k] for r in rows) / len(rows) for k, m in enumerate(labels)}
for flexor in ("psoas_r", "iliacus_r", "rect_fem_r", "sar_r"):
    assert 0.02 < mean[flexor] < 0.07, (flexor, mean[flexor])
for extensor in ("glut_max1_r", "glut_max3_r", "semimem_r", "bifemlh_r"):
    assert -0.09 < mean[extensor] < -0.03, (extensor, mean[extensor])
assert all(mean[m] == 0 for m in labels if m.endswith("_l")), "left muscles cross no right hip"
PY
echo "$test_name: phantom 240 frames x 3 muscles twice and in process, byte-identical tables; gait2392 92 muscles"
