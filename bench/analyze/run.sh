#!/usr/bin/env bash
# bench/analyze/run.sh [--quick] [--domain D]
#
# msk-analyze on one host: the real-data trial (walking_1.c3d, 1732 frames, the LHDL hip scaled
# to its subject, deploy/demo-real-data.textproto) through the pipeline losslessly, with the
# fibres' moment arms, without and then with bone impenetrability (msk-wrapping --impenetrable).
# Per run: frames per second through every stage (first frame sent to the last fibre set, from
# the services' status, so to about a second), the seconds to turn the recording into the
# results folder, and the whole command's wall time. One JSON object per line; logs to stderr.
# --quick: the phantom's walk through deploy/demo.textproto, without bone impenetrability, and
# the same walk in process (--model phantom --in-process, the same tables) beside it (CI runs it).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${MSK_BUILD_DIR:-$repo/build}"
data="${MSK_DATA_ROOT:-$repo/../shared/data}"
quick=0 domain=183
while (($#)); do
  case "$1" in
    --quick) quick=1; shift ;;
    --domain) domain=$2; shift 2 ;;
    -h | --help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench/analyze/run.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
if ((quick)); then
  shipped="$repo/deploy/demo.textproto" trial=(--phantom-walk) name=phantom_walk
else
  shipped="$repo/deploy/demo-real-data.textproto" trial=(--c3d "$data/vicon-walking/walking_1.c3d") name=walking_1
fi
# The same deployment with the wrapping service keeping the muscles out of the bones.
sed '/program: "msk-wrapping"/{n;s/"--quiet"\]/"--impenetrable", "--quiet"]/}' "$shipped" > "$work/impenetrable.textproto"
grep -q -- '--impenetrable' "$work/impenetrable.textproto" || { echo "bench-analyze: no wrapping args to extend" >&2; exit 1; }
variants="plain impenetrable"
((quick)) && variants="plain in_process"
for variant in $variants; do
  pipeline=(--deploy "$shipped" --deploy-dir "$repo/deploy") d=$domain
  [ "$variant" = impenetrable ] && pipeline=(--deploy "$work/impenetrable.textproto" --deploy-dir "$repo/deploy") d=$((domain + 1))
  [ "$variant" = in_process ] && pipeline=(--model phantom --in-process --cyclone-config "$repo/deploy/cyclonedds/loopback.xml")
  start=$(date +%s.%N)
  "$build/bin/msk-analyze" "${pipeline[@]}" "${trial[@]}" --data-root "$data" \
    --out "$work/$variant" --domain "$d" --quiet --timeout 3000 >&2
  end=$(date +%s.%N)
  python3 - "$work/$variant/${name}_summary.json" "$variant" "$start" "$end" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
r, variant = s["run"], sys.argv[2]
common = {"bench": "analyze", "trial": s["trial"], "frames": s["frames"], "muscles": len(s["muscles"]),
          "bone_impenetrability": variant == "impenetrable",
          "host": "one process" if variant == "in_process" else "one (loopback)"}
for metric, value, unit in (("pipeline_frames_per_second", r["frames_per_second"], "frames/s"),
                            ("pipeline_seconds", r["pipeline_s"], "s"),
                            ("results_folder_seconds", r["analysis_s"], "s"),
                            ("wall_seconds", float(sys.argv[4]) - float(sys.argv[3]), "s")):
    print(json.dumps({**common, "metric": metric, "value": round(value, 3), "unit": unit}))
PY
done
