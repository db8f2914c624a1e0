// The newest value of every frame item (poses, joints, markers, and lines / mesh / fibres per
// muscle). A frame message carries only what changed, so the items are merged here on
// receipt and written to the scene once per rendered frame: a burst of messages between two
// animation frames costs one scene update, and a rebuilt scene (the same model re-sent) gets
// the current state back at once.

export class FrameState {
  constructor() {
    this.reset();
  }

  reset() {
    this.poses = null;
    this.joints = null;
    this.markers = null;
    this.lines = new Map();
    this.meshes = new Map();
    this.fibres = new Map();
    this.dirty = new Set(); // 'poses', 'markers', 'lines:NAME', 'meshes:NAME', 'fibres:NAME'
  }

  // Resolves the array references of a frame header into typed arrays (views of the message)
  // and merges the items. Throws on a malformed item before anything of it is merged.
  merge(h, arrays) {
    const resolved = { lines: [], meshes: [], fibres: [] };
    if (h.poses) {
      if (!Array.isArray(h.poses.regions)) throw new Error('poses without regions');
      resolved.poses = { stamp: h.poses.source_stamp_ms, regions: h.poses.regions };
    }
    if (h.joints) {
      if (!Array.isArray(h.joints.joints)) throw new Error('joints without joints');
      resolved.joints = { stamp: h.joints.source_stamp_ms, joints: h.joints.joints };
    }
    if (h.markers) {
      resolved.markers = { stamp: h.markers.source_stamp_ms,
        positions: arrays(h.markers.positions, 'f32'), valid: arrays(h.markers.valid, 'u8') };
    }
    for (const item of h.lines || []) {
      resolved.lines.push({ muscle: item.muscle, stamp: item.source_stamp_ms,
        lines: (item.lines || []).map((l) => ({ name: l.name, length: l.length, wrapped: !!l.wrapped,
          points: arrays(l.points, 'f32') })) });
    }
    for (const item of h.meshes || []) {
      resolved.meshes.push({ muscle: item.muscle, stamp: item.source_stamp_ms,
        vertices: arrays(item.vertices, 'f32'), volumeError: item.volume_error_percent,
        penetrating: item.penetrating_vertices });
    }
    for (const item of h.fibres || []) {
      resolved.fibres.push({ muscle: item.muscle, stamp: item.source_stamp_ms,
        fibreCount: item.fibre_count, segmentCount: item.segment_count,
        points: arrays(item.points, 'f32'), lengths: arrays(item.lengths, 'f32'),
        restLengths: arrays(item.rest_lengths, 'f32') });
    }
    if (resolved.poses) { this.poses = resolved.poses; this.dirty.add('poses'); }
    if (resolved.joints) this.joints = resolved.joints;
    if (resolved.markers) { this.markers = resolved.markers; this.dirty.add('markers'); }
    for (const [kind, map] of [['lines', this.lines], ['meshes', this.meshes], ['fibres', this.fibres]]) {
      for (const item of resolved[kind]) {
        map.set(item.muscle, item);
        this.dirty.add(`${kind}:${item.muscle}`);
      }
    }
    return resolved;
  }

  // Everything becomes dirty: for a scene that was just rebuilt.
  markAllDirty() {
    if (this.poses) this.dirty.add('poses');
    if (this.markers) this.dirty.add('markers');
    for (const [kind, map] of [['lines', this.lines], ['meshes', this.meshes], ['fibres', this.fibres]]) {
      for (const muscle of map.keys()) this.dirty.add(`${kind}:${muscle}`);
    }
  }

  // Writes the dirty items to the scene; returns the problems met, one string each (an item
  // that does not fit the model is skipped, the rest still applied).
  applyTo(scene) {
    const problems = [];
    for (const key of this.dirty) {
      const colon = key.indexOf(':');
      const kind = colon < 0 ? key : key.slice(0, colon);
      const muscle = colon < 0 ? '' : key.slice(colon + 1);
      try {
        if (kind === 'poses') scene.applyPoses(this.poses.regions);
        else if (kind === 'markers') scene.applyMarkers(this.markers.positions, this.markers.valid);
        else if (kind === 'lines') scene.applyLines(muscle, this.lines.get(muscle).lines);
        else if (kind === 'meshes') {
          const m = this.meshes.get(muscle);
          scene.applyMuscleMesh(muscle, m.vertices, m.volumeError);
        } else if (kind === 'fibres') {
          const f = this.fibres.get(muscle);
          scene.applyFibres(muscle, f.fibreCount, f.segmentCount, f.points, f.lengths, f.restLengths);
        }
      } catch (e) {
        problems.push(e.message);
      }
    }
    this.dirty.clear();
    return problems;
  }
}
