#!/usr/bin/env bash
# Writes a zstd, an lz4 and an uncompressed recording with our Writer and validates each with
# the reference TypeScript reader (tests/tools/mcap-validate: @mcap/core indexed and streamed).
# Installs the validator's node_modules with `npm ci` when they are missing.
# usage: validate_node.sh MCAP_SAMPLE_WRITER VALIDATE_DIR [NODE]
set -euo pipefail
writer="$1"
tool="$2"
node="${3:-node}"
if [ ! -d "$tool/node_modules/@mcap/core" ]; then
  echo "mcap_validate_node: npm ci --prefix $tool"
  npm ci --prefix "$tool" --no-audit --no-fund
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for compression in zstd lz4 none; do
  expect="$("$writer" "$work/sample-$compression.mcap" "$compression")"
  # Node has once hung here at 0 % CPU in CI (never reproduced): a hang is retried once.
  status=0
  timeout 60 "$node" "$tool/validate.mjs" "$work/sample-$compression.mcap" --expect "$expect" || status=$?
  if [ "$status" -eq 124 ]; then
    echo "mcap_validate_node: node hung on $compression; once more" >&2
    status=0
    timeout 60 "$node" "$tool/validate.mjs" "$work/sample-$compression.mcap" --expect "$expect" || status=$?
  fi
  [ "$status" -eq 0 ] || exit "$status"
done
