# Shared by the CLI test scripts that run the pipeline as processes: a work folder removed at
# exit, background processes (add their ids to `pids`) stopped at exit, `fail` (prints the
# reason, the tail of every log in the work folder, *.log, *.out and *.err, and the reason again
# last, then exits 1) and `wait_for` (runs a
# command every 0.1 s until it succeeds, up to 120 s). Source it after setting `test_name`,
# the prefix of the messages; the Cyclone and Fast DDS loopback configs are $ccfg and $fcfg.
work="$(mktemp -d)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  [ -n "${MSK_KEEP_WORK:-}" ] && echo "kept $work" >&2 || rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "$test_name: $*" >&2
  for f in "$work"/*.log "$work"/*.out "$work"/*.err; do [ -s "$f" ] && { echo "--- $(basename "$f")" >&2; tail -20 "$f" >&2; }; done
  echo "$test_name: $*" >&2
  exit 1
}
wait_for() { for _ in $(seq 1200); do "$@" && return 0; sleep 0.1; done; return 1; }
ccfg="$repo/deploy/cyclonedds/loopback.xml" fcfg="$repo/deploy/fastdds/loopback.xml"
