#!/usr/bin/env python3
"""Runs a benchmark command and checks that it exits 0 and that its stdout is JSON lines.

Usage: check_json_lines.py [--timeout SECONDS] COMMAND [ARGS...]

Exit 77 (ctest's skip) when the command exits 77.

Every stdout line must be a JSON object with "bench", "metric", "value" and "unit", and
there must be at least one. No timing thresholds: benchmarks are not timed tests.
"""
import json
import subprocess
import sys


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    command, timeout = argv[1:], 110
    if command[0] == "--timeout":
        command, timeout = command[2:], float(command[1])
    proc = subprocess.run(command, stdout=subprocess.PIPE, text=True, timeout=timeout)
    if proc.returncode == 77:
        print("skipped (exit 77)", file=sys.stderr)
        return 77
    lines = [l for l in proc.stdout.splitlines() if l.strip()]
    ok = proc.returncode == 0
    if not ok:
        print(f"command exited with {proc.returncode}", file=sys.stderr)
    if not lines:
        print("no output lines", file=sys.stderr)
        ok = False
    for n, line in enumerate(lines, 1):
        try:
            obj = json.loads(line)
        except json.JSONDecodeError as e:
            print(f"line {n} is not JSON ({e}): {line}", file=sys.stderr)
            ok = False
            continue
        missing = [k for k in ("bench", "metric", "value", "unit") if not isinstance(obj, dict) or k not in obj]
        if missing:
            print(f"line {n} lacks {missing}: {line}", file=sys.stderr)
            ok = False
    print(f"{len(lines)} JSON lines", file=sys.stderr)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
