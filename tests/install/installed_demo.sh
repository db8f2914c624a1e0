#!/usr/bin/env bash
# The product as a lab installs it, away from the build tree:
#   1. `cmake --install` into a temporary prefix; the programs, the viewer's page, the atlas
#      manifests and the deployment files are there;
#   2. the Debian package (`cpack -G DEB`) is built and its file list checked;
#   3. the build tree is moved away, and the demo deployment (phantom) runs from the prefix
#      under msk-launch: every service ready, every frame through, checked on the bus;
#   4. the deployment exported as systemd units for the prefix passes `systemd-analyze verify`.
# usage: installed_demo.sh BUILD_DIR DOMAIN
set -euo pipefail
build="$(realpath "$1")" domain="$2"
name=installed_demo
work="$(mktemp -d)"
prefix="$work/prefix"
moved="$build.moved-$$"
launcher=""
cleanup() {
  [ -n "$launcher" ] && kill "$launcher" 2>/dev/null && wait "$launcher" 2>/dev/null
  [ -d "$moved" ] && mv "$moved" "$build"
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "$name: $*" >&2
  for f in "$work"/*.out "$work"/*.err "$work"/logs/*.log; do [ -s "$f" ] && { echo "--- $f" >&2; tail -20 "$f" >&2; }; done
  exit 1
}

# 1. Install.
cmake --install "$build" --prefix "$prefix" > "$work/install.out" || fail "cmake --install failed"
programs=(msk-launch msk-scaling msk-model msk-motion-source msk-fusion msk-wrapping msk-fibres msk-fibres-sweep
          msk-viewer msk-bag msk-bus-demo msk-security)
for p in "${programs[@]}"; do [ -x "$prefix/bin/$p" ] || fail "not installed: bin/$p"; done
for f in share/msk/viewer/www/index.html share/msk/viewer/www/three/build/three.module.js \
         share/msk/deploy/demo.textproto share/msk/deploy/demo-real-data.textproto \
         share/msk/deploy/cyclonedds/loopback.xml share/msk/deploy/fastdds/loopback.xml \
         share/msk/atlas/lhdl_hip.textproto; do
  [ -f "$prefix/$f" ] || fail "not installed: $f"
done
echo "$name: installed $(find "$prefix" -type f | wc -l) files into $prefix"

# 2. The Debian package and its file list.
(cd "$build" && cpack -G DEB > "$work/cpack.out" 2>&1) || fail "cpack failed"
deb="$(ls "$build"/msk_*.deb | head -1)"
[ -f "$deb" ] || fail "no .deb in $build"
dpkg-deb -c "$deb" | awk '{print $6}' > "$work/deb-files.out"
for p in "${programs[@]}"; do grep -qx "./usr/bin/$p" "$work/deb-files.out" || fail "$deb lacks /usr/bin/$p"; done
for f in ./usr/share/msk/viewer/www/index.html ./usr/share/msk/deploy/demo.textproto ./usr/share/msk/atlas/lhdl_hip.textproto; do
  grep -qx "$f" "$work/deb-files.out" || fail "$deb lacks $f"
done
depends="$(dpkg-deb -f "$deb" Depends)"
for lib in libfastrtps libddsc libprotobuf; do
  [[ $depends == *"$lib"* ]] || fail "$deb does not depend on $lib: $depends"
done
echo "$name: $(basename "$deb"): $(wc -l < "$work/deb-files.out") entries; depends on $depends"

# 3. The build tree away; the demo deployment from the prefix (its own domain, no viewer port).
mv "$build" "$moved"
deploy="$prefix/share/msk/deploy"
sed -e "s/^domain: .*/domain: $domain/" -e 's/^  port: 8080$/  port: 18080/' "$deploy/demo.textproto" > "$deploy/installed-test.textproto"
launch="$prefix/bin/msk-launch"
"$launch" check "$deploy/installed-test.textproto" > "$work/check.out" || fail "check failed"
"$launch" run "$deploy/installed-test.textproto" --log-dir "$work/logs" --quiet > "$work/launch.out" 2> "$work/launch.err" &
launcher=$!
"$launch" wait "$deploy/installed-test.textproto" --timeout 300 --until source.process==done \
  --until fusion.frames_out==source.frames_out --until wrapping.frames_in==source.frames_out \
  --until 'wrapping.frames_out+wrapping.frames_dropped==720' \
  --until 'fibres.frames_out+fibres.frames_dropped==wrapping.frames_out' --until viewer.state==ready \
  > "$work/wait.out" 2> "$work/wait.err" || fail "the installed pipeline did not carry every frame"
kill -TERM "$launcher"
rc=0
wait "$launcher" || rc=$?
launcher=""
[ "$rc" -eq 0 ] || fail "msk-launch exited $rc"
grep -q "msk-launch: fusion \[localhost\] ready" "$work/launch.out" || fail "fusion never ready"
mv "$moved" "$build"
echo "$name: the demo deployment ran from the prefix with the build tree moved away"

# 4. systemd units for that prefix, verified by systemd itself.
"$launch" export systemd "$deploy/demo.textproto" --host localhost --prefix "$prefix" --out "$work/units" \
  > "$work/export.out" || fail "export failed"
ls "$work/units"/*.service > /dev/null || fail "no units"
SYSTEMD_LOG_LEVEL=notice systemd-analyze verify --man=no "$work/units"/*.service "$work/units"/*.target \
  > "$work/verify.out" 2> "$work/verify.err" || fail "systemd-analyze verify: $(cat "$work/verify.err")"
if grep -v '^$' "$work/verify.err" | grep -q .; then fail "systemd-analyze verify warned: $(cat "$work/verify.err")"; fi
echo "$name: $(ls "$work/units" | wc -l) systemd units verified by systemd-analyze"
echo "$name: ok"
