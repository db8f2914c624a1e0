#!/usr/bin/env node
// Summarises what fusion with whole-model inverse kinematics put on the bus, from a recording
// decoded with Foxglove's own libraries (foxglove_reader.mjs): per motion/joints sample its
// coordinate names and values and its marker errors, and the figures of fusion's
// status/services samples. Prints one JSON line:
//   {"joints": samples, "names": [the first sample's coordinate names], "same_names": every
//    sample has those names and one value per name, "solved": samples with markers used,
//    "rms_max": largest RMS (m), "max_max": largest error (m), "max_markers": {marker: frames
//    it was the largest}, "min": {name: smallest value}, "status_figures": {name: last value}}
// Exits 1 when a message does not decode.
//
// usage: node ik_joints.mjs FILE
import { forEachDecoded } from "./foxglove_reader.mjs";

async function main() {
  const file = process.argv[2];
  if (!file) {
    console.error("usage: node ik_joints.mjs FILE");
    process.exit(2);
  }
  const out = { joints: 0, names: null, same_names: true, solved: 0, rms_max: 0, max_max: 0, max_markers: {}, min: {},
    status_figures: {} };
  const errors = [];
  await forEachDecoded(file, ({ topic, message: m, error }) => {
    if (error !== undefined) {
      errors.push(`${topic}: ${error}`);
      return;
    }
    if (topic === "motion/joints") {
      ++out.joints;
      const names = m.coordinate_names;
      out.names ??= names;
      if (names.join(" ") !== out.names.join(" ") || m.coordinate_values.length !== names.length) out.same_names = false;
      names.forEach((n, i) => {
        out.min[n] = Math.min(out.min[n] ?? Infinity, m.coordinate_values[i]);
      });
      const e = m.marker_errors;
      if (e.markers_used > 0) {
        ++out.solved;
        out.rms_max = Math.max(out.rms_max, e.rms);
        out.max_max = Math.max(out.max_max, e.max);
        out.max_markers[e.max_marker] = (out.max_markers[e.max_marker] ?? 0) + 1;
      }
    } else if (topic === "status/services" && m.service.startsWith("fusion")) {
      for (const f of m.figures) out.status_figures[f.name] = f.value;
    }
  });
  console.log(JSON.stringify(out));
  if (errors.length > 0) {
    console.error(errors.slice(0, 5).join("\n"));
    process.exit(1);
  }
}

main().catch((e) => {
  console.error(e.stack ?? String(e));
  process.exit(1);
});
