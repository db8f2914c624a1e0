#!/usr/bin/env bash
# analyze_hosts.sh BUILD_DIR REPO DOMAIN DATA_ROOT
#
# msk-analyze sharded over two network-namespace hosts gives the files of a single-host run.
# The phantom's walk (240 frames; MSK_ANALYZE_REAL_DATA=1: the first MSK_ANALYZE_FRAMES, default
# all 1732, of walking_1.c3d on the LHDL hip scaled to its subject):
#   - single host: deploy/demo.textproto (demo-real-data.textproto) on this machine's loopback
#     (domain DOMAIN);
#   - two hosts a and b (domain DOMAIN+1): scaling and fusion on a, wrapping in two shards (a, b),
#     fibres in two shards (b, a); msk-analyze itself, its recorder and the trial on a.
# Checked: every frame of every muscle through both runs (none dropped), and every table (.sto,
# .mot, .csv) of the two results folders byte for byte the same.
# Exit 77 (skip) when not root, namespaces are unavailable or the data is missing;
# MSK_NETNS_REQUIRED=1 fails instead.
set -euo pipefail
readonly SELF=analyze_hosts TAG=ah
[[ $# -eq 4 ]] || { echo "usage: $0 BUILD_DIR REPO DOMAIN DATA_ROOT" >&2; exit 2; }
build=$1 repo=$2 domain=$3 data=$4
analyze="$build/bin/msk-analyze"
source "$repo/tests/netns/lib.sh"
if [[ ${MSK_ANALYZE_REAL_DATA:-0} == 1 ]]; then
  trial="$data/vicon-walking/walking_1.c3d"
  [[ -f $trial && -d $data/lhdl-hip ]] || skip "the real data is not in $data"
  frames=${MSK_ANALYZE_FRAMES:-1732} muscles=4 subject=lhdl_hip_r single="$repo/deploy/demo-real-data.textproto"
  input=(--c3d "$trial" --frames "$frames")
  scaling='"--atlas", "'$repo'/atlas/lhdl_hip.textproto", "--data-root", "'$data'", "--static-trial", "'$trial'",
           "--mapping", "'$repo'/atlas/lhdl_vicon_walking_mapping.csv", "--frames", "10", "--hip-centre", "HJC",
           "--publish", "--quiet"'
  fusion='"--model-subject", "'$subject'", "--mapping", "'$repo'/atlas/lhdl_vicon_walking_mapping.csv",
          "--cluster", "femur_r=RTHU,RTHD,RTHL,RTHC", "--quiet"'
else
  frames=240 muscles=3 subject=phantom single="$repo/deploy/demo.textproto" input=(--phantom-walk)
  scaling='"--phantom", "--phantom-patient", "--publish", "--quiet"'
  fusion='"--model-subject", "phantom", "--quiet"'
fi

"$analyze" --deploy "$single" "${input[@]}" --data-root "$data" \
  --out "$work/single" --domain "$domain" --quiet --timeout 1200 > "$work/single.out" 2>&1 ||
  fail "the single-host analysis failed"

netns_hosts a=10.82.0.1 b=10.82.0.2
cat > "$work/hosts.textproto" <<END
name: "hosts"
bus { vendor: "cyclone" cyclone_config: "cyclonedds-\${host}.xml" fastdds_config: "fastdds-\${host}.xml" }
host { name: "a" address: "${ADDR[a]}" netns: "$(ns a)" }
host { name: "b" address: "${ADDR[b]}" netns: "$(ns b)" }
service { name: "scaling" program: "msk-scaling" host: "a" ready_timeout_s: 900 args: [$scaling] }
service { name: "fusion" program: "msk-fusion" host: "a" vendor: "fastdds" after: "scaling" args: [$fusion] }
service { name: "wrapping" program: "msk-wrapping" after: "scaling" ready_timeout_s: 600
          replicas { shards: 2 hosts: ["a", "b"] } args: ["--model-subject", "$subject", "--quiet"] }
service { name: "fibres" program: "msk-fibres" vendor: "fastdds" after: "scaling" ready_timeout_s: 900
          replicas { shards: 2 hosts: ["b", "a"] } args: ["--model-subject", "$subject", "--quiet"] }
END
mkdir -p "$work/hosts/run/logs" && ln -s "$work/hosts/run/logs" "$work/logs"  # shown by fail
ip netns exec "$(ns a)" "$analyze" --deploy "$work/hosts.textproto" --host a "${input[@]}" \
  --data-root "$data" --out "$work/hosts" --domain $((domain + 1)) --quiet --timeout 1500 > "$work/hosts.out" 2>&1 ||
  fail "the analysis over two hosts failed"
expected="$frames frames sent, $frames fused; $muscles muscles ($muscles with surfaces): $((frames * muscles)) deformed surfaces, $((frames * muscles)) fibre sets"
for run in single hosts; do
  grep -q "$expected" "$work/$run.out" || fail "$run: not every frame through: $(cat "$work/$run.out")"
done
# Each shard ran on its host and took its share of the muscles.
for process in wrapping-1 wrapping-2 fibres-1 fibres-2; do
  grep -q "following" "$work/hosts/run/logs/$process.log" 2>/dev/null ||
    fail "$process did not follow the model: $(tail -3 "$work/hosts/run/logs/$process.log" 2>&1)"
done
tables=0
for f in "$work"/single/*.sto "$work"/single/*.mot "$work"/single/*.csv; do
  cmp -s "$f" "$work/hosts/$(basename "$f")" || fail "$(basename "$f") differs between one host and two"
  tables=$((tables + 1))
done
((tables >= 5 * muscles)) || fail "only $tables tables written"
echo "$SELF: $frames frames x $muscles muscles of ${input[*]}, one host and sharded over two: $tables tables byte for byte the same"
echo "$SELF: ok"
