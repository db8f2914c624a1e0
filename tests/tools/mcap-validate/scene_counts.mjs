#!/usr/bin/env node
// Checks the Foxglove scene of a recording against the recorded samples it was made from,
// both decoded with Foxglove's own libraries (foxglove_reader.mjs). Per frame index:
//   muscle/mesh messages       = "muscles/*" entities (one triangle list each)
//   muscle/fibres fibre_count  = line primitives of the "fibres/*" entities
//   motion/markers valid flags = spheres of the "markers" entity
//   muscle/lines lines         = line primitives of the "lines/*" entities
// and over the file: one FrameTransforms per RegionPoses with one transform per pose, a
// "bones/*" entity per rigid mesh part, one FrameSeries per frame sample, the scene channels'
// schema names as Foxglove's 3D panel looks for them. Prints one JSON line of totals; exits 1
// on any difference (the first few listed) or when the scene is empty.
//
// usage: node scene_counts.mjs FILE
import { forEachDecoded } from "./foxglove_reader.mjs";

const FRAME_TOPICS = new Set(["motion/markers", "motion/regions", "motion/joints", "muscle/lines", "muscle/mesh", "muscle/fibres"]);

function add(map, frame, n) {
  map.set(frame, (map.get(frame) ?? 0) + n);
}

async function main() {
  const file = process.argv[2];
  if (!file) {
    console.error("usage: node scene_counts.mjs FILE");
    process.exit(2);
  }
  const kinds = ["muscles", "fibres", "markers", "lines"];
  const published = Object.fromEntries(kinds.map((k) => [k, new Map()]));
  const shown = Object.fromEntries(kinds.map((k) => [k, new Map()]));
  const totals = { frame_samples: 0, series: 0, region_poses: 0, poses: 0, transform_messages: 0, transforms: 0,
    rigid_parts: 0, bones: 0, scene_updates: 0, failed: 0 };
  const problems = [];
  const schemas = {};
  let firstFibres;
  await forEachDecoded(file, ({ topic, schema, message: m, error }) => {
    if (error !== undefined) {
      ++totals.failed;
      if (problems.length < 5) problems.push(`${topic}: ${error}`);
      return;
    }
    if (topic.startsWith("foxglove/")) schemas[topic] = schema;
    const frame = m.header?.frame_index !== undefined ? Number(m.header.frame_index) : undefined;
    if (FRAME_TOPICS.has(topic)) ++totals.frame_samples;
    switch (topic) {
      case "muscle/mesh": add(published.muscles, frame, 1); break;
      case "muscle/fibres": add(published.fibres, frame, m.fibre_count); firstFibres ??= m; break;
      case "motion/markers": add(published.markers, frame, Array.from(m.valid).filter(Boolean).length); break;
      case "muscle/lines": add(published.lines, frame, m.lines.length); break;
      case "motion/regions": ++totals.region_poses; totals.poses += m.poses.length; break;
      case "model/meshes": if (m.kind !== 1 && m.kind !== "PART_MUSCLE") ++totals.rigid_parts; break;
      case "foxglove/transforms": ++totals.transform_messages; totals.transforms += m.transforms.length; break;
      case "foxglove/series":
        ++totals.series;
        if (firstFibres && m.topic === "muscle/fibres" && totals.series_checked === undefined) {
          const v = m.values.find((x) => x.name === "fibre_0_length")?.value;
          totals.series_checked = Math.abs(v - firstFibres.lengths[0]) < 1e-6;
          if (!totals.series_checked) problems.push(`series fibre_0_length ${v}, published ${firstFibres.lengths[0]}`);
        }
        break;
      case "foxglove/scene":
        ++totals.scene_updates;
        for (const e of m.entities) {
          const kind = e.id.split("/")[0];
          if (kind === "bones") { ++totals.bones; continue; }
          const f = Number(e.metadata.find((kv) => kv.key === "frame")?.value);
          if (kind === "muscles") add(shown.muscles, f, e.triangles.length === 1 ? 1 : 1000);
          else if (kind === "fibres") add(shown.fibres, f, e.lines.length);
          else if (kind === "markers") add(shown.markers, f, e.spheres.length);
          else if (kind === "lines") add(shown.lines, f, e.lines.length);
        }
        break;
    }
  });
  const frames = {};
  for (const k of kinds) {
    let p = 0, s = 0;
    const all = new Set([...published[k].keys(), ...shown[k].keys()]);
    for (const f of all) {
      const a = published[k].get(f) ?? 0, b = shown[k].get(f) ?? 0;
      p += a; s += b;
      if (a !== b && problems.length < 10) problems.push(`frame ${f}: ${a} ${k} published, ${b} shown`);
    }
    frames[k] = { frames: all.size, published: p, shown: s };
  }
  const expect = (what, a, b) => { if (a !== b) problems.push(`${what}: ${a} against ${b}`); };
  expect("transform messages / region poses", totals.transform_messages, totals.region_poses);
  expect("transforms / poses", totals.transforms, totals.poses);
  expect("bone entities / rigid mesh parts", totals.bones, totals.rigid_parts);
  expect("series / frame samples", totals.series, totals.frame_samples);
  expect("foxglove/scene schema", schemas["foxglove/scene"], "foxglove::SceneUpdate");
  expect("foxglove/transforms schema", schemas["foxglove/transforms"], "foxglove::FrameTransforms");
  if (totals.scene_updates === 0) problems.push("no scene");
  console.log(JSON.stringify({ file, ...totals, per_frame: frames, problems }));
  process.exit(problems.length > 0 ? 1 : 0);
}

main().catch((e) => {
  console.error(`scene_counts.mjs: ${e.stack ?? e}`);
  process.exit(1);
});
