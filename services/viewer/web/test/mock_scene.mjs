// A synthetic pipeline for testing the page without the C++ bridge: pelvis and femur boxes
// as bones, ellipsoid "muscles" on the thighs that stretch and wobble as the hips swing,
// fibres inside them, lines of action, markers (one of them now and then occluded) and hip
// and knee joints. Messages are encoded from PROTOCOL.md here, independently of the page's
// decoder, so a misreading of the protocol on one side does not cancel out on the other.
// routeMockBridge() plays the bridge to a page through Playwright's WebSocket routing.

const TEXT = new TextEncoder();

// ---- encoding (PROTOCOL.md: "MSKV", version 1, header length, header, array area) ----

class ArrayRef {
  constructor(message, rel, count, type) { Object.assign(this, { message, rel, count, type }); }
  // Offsets are from the start of the message, known only once the header length is.
  toJSON() { return { offset: this.message.base + this.rel, count: this.count, type: this.type }; }
}

export class MessageBuilder {
  constructor() { this.chunks = []; this.size = 0; this.base = 0; }

  add(typed) {
    const type = typed instanceof Float32Array ? 'f32' : typed instanceof Uint32Array ? 'u32'
      : typed instanceof Uint8Array ? 'u8' : null;
    if (!type) throw new Error('arrays are Float32Array, Uint32Array or Uint8Array');
    this.size = (this.size + 3) & ~3;
    const ref = new ArrayRef(this, this.size, typed.length, type);
    this.chunks.push([this.size, new Uint8Array(typed.buffer, typed.byteOffset, typed.byteLength)]);
    this.size += typed.byteLength;
    return ref;
  }

  encode(header) {
    // The header's length depends on the offsets written in it, and they on its length:
    // grow the guess until the header fits.
    let H = 0, json;
    for (;;) {
      this.base = 12 + H;
      json = TEXT.encode(JSON.stringify(header));
      if (json.length <= H) break;
      H = (json.length + 3) & ~3;
    }
    const out = new Uint8Array(12 + H + ((this.size + 3) & ~3));
    out.set(TEXT.encode('MSKV'), 0);
    const dv = new DataView(out.buffer);
    dv.setUint32(4, 1, true);
    dv.setUint32(8, H, true);
    out.fill(0x20, 12, 12 + H);
    out.set(json, 12);
    for (const [rel, bytes] of this.chunks) out.set(bytes, 12 + H + rel);
    return Buffer.from(out.buffer);
  }
}

// ---- small vector / quaternion helpers ([w, x, y, z], as on the wire) ----

const qmul = (a, b) => [
  a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
  a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
  a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
  a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
];
const qconj = (q) => [q[0], -q[1], -q[2], -q[3]];
const qaxis = (axis, angle) => [Math.cos(angle / 2), ...axis.map((c) => c * Math.sin(angle / 2))];
const qrot = (q, v) => qmul(qmul(q, [0, ...v]), qconj(q)).slice(1);
const add = (a, b) => a.map((c, i) => c + b[i]);
const sub = (a, b) => a.map((c, i) => c - b[i]);
const apply = (pose, v) => add(qrot(pose.q, v), pose.t);

// Y-up is built; Z-up is the same scene turned +90° about X (x, y, z) → (x, −z, y).
const Q_ZUP = qaxis([1, 0, 0], Math.PI / 2);

// ---- geometry ----

function box(min, max) {
  const v = [], t = [];
  const c = min.map((m, i) => (m + max[i]) / 2), h = min.map((m, i) => (max[i] - m) / 2);
  for (let a = 0; a < 3; a++) {
    for (const s of [1, -1]) {
      // u × v = s·e_a, so the quad below is counter-clockwise seen from outside.
      let u = (a + 1) % 3, w = (a + 2) % 3;
      if (s < 0) [u, w] = [w, u];
      const base = v.length / 3;
      for (const [du, dw] of [[-1, -1], [1, -1], [1, 1], [-1, 1]]) {
        const p = [0, 0, 0];
        p[a] = c[a] + s * h[a]; p[u] = c[u] + du * h[u]; p[w] = c[w] + dw * h[w];
        v.push(...p);
      }
      t.push(base, base + 1, base + 2, base, base + 2, base + 3);
    }
  }
  return { vertices: v, triangles: t };
}

// Unit sphere (radius 1, long axis y) as rings: the muscles deform it per frame.
function sphere(rings, segments) {
  const v = [0, 1, 0], t = [];
  for (let i = 1; i < rings; i++) {
    const th = (Math.PI * i) / rings;
    for (let j = 0; j < segments; j++) {
      const ph = (2 * Math.PI * j) / segments;
      v.push(Math.sin(th) * Math.cos(ph), Math.cos(th), Math.sin(th) * Math.sin(ph));
    }
  }
  v.push(0, -1, 0);
  const ring = (i, j) => 1 + (i - 1) * segments + (j % segments);
  const bottom = v.length / 3 - 1;
  for (let j = 0; j < segments; j++) {
    t.push(0, ring(1, j + 1), ring(1, j));
    for (let i = 1; i < rings - 1; i++) {
      t.push(ring(i, j), ring(i, j + 1), ring(i + 1, j));
      t.push(ring(i, j + 1), ring(i + 1, j + 1), ring(i + 1, j));
    }
    t.push(ring(rings - 1, j), ring(rings - 1, j + 1), bottom);
  }
  return { vertices: v, triangles: t };
}

const MUSCLE_NAMES = ['vasti_r', 'vasti_l', 'hamstrings_r', 'hamstrings_l', 'sartorius_r', 'sartorius_l', 'gracilis_r', 'gracilis_l'];
const MARKERS = {
  RASI: ['pelvis', [0.06, 0.98, 0.11]], LASI: ['pelvis', [0.06, 0.98, -0.11]],
  RPSI: ['pelvis', [-0.1, 1.0, 0.05]], LPSI: ['pelvis', [-0.1, 1.0, -0.05]],
  RTHI: ['femur_r', [0.0, 0.7, 0.14]], LTHI: ['femur_l', [0.0, 0.7, -0.14]],
  RKNE: ['femur_r', [0.0, 0.48, 0.13]], LKNE: ['femur_l', [0.0, 0.48, -0.13]],
};
const PERIOD_S = 2; // every motion of the scene repeats after this
const IDENTITY = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0];
const HIP = { femur_r: [0, 0.9, 0.09], femur_l: [0, 0.9, -0.09] };

// opts: {muscles (≤ 8), rings, segments (surface detail), fibres (per muscle), segmentsPerFibre,
//        zUp, revision, subject, walk (metres walked forward, +x, in each PERIOD_S before the
//        subject is back at its rest place: as a recorded trial walks it through the lab;
//        2.4 m, i.e. 1.2 m/s, like the phantom trial; 0: on the spot)}
export class MockScene {
  constructor(opts = {}) {
    this.o = { muscles: 2, rings: 24, segments: 32, fibres: 16, segmentsPerFibre: 10, zUp: false,
      revision: 1, subject: 'mock', walk: 2.4, ...opts };
    this.start = performance.timeOrigin + performance.now();
    this.frameIndex = 1000;
    this.unit = sphere(this.o.rings, this.o.segments);
    this.muscles = MUSCLE_NAMES.slice(0, this.o.muscles).map((name, k) => {
      const femur = k % 2 === 0 ? 'femur_r' : 'femur_l';
      const hip = HIP[femur];
      const front = Math.floor(k / 2) % 2 === 0 ? 1 : -1;
      const lateral = Math.floor(k / 4) ? (femur === 'femur_r' ? 0.03 : -0.03) : 0;
      return { name, femur, centre: [front * 0.04, 0.69, hip[2] + lateral], axes: [0.035, 0.17, 0.04], phase: k * 0.9 };
    });
  }

  toModel(p) { return this.o.zUp ? qrot(Q_ZUP, p) : p; }
  poseToModel(pose) {
    return this.o.zUp ? { q: qmul(qmul(Q_ZUP, pose.q), qconj(Q_ZUP)), t: qrot(Q_ZUP, pose.t) } : pose;
  }

  modelMessage() {
    const b = new MessageBuilder();
    const mesh = (name, kind, region, g) => ({ name, kind, region,
      vertices: b.add(new Float32Array(this.points(g.vertices))), triangles: b.add(new Uint32Array(g.triangles)) });
    const meshes = [
      mesh('pelvis', 'bone', 'pelvis', box([-0.1, 0.88, -0.14], [0.08, 1.02, 0.14])),
      mesh('femur_r', 'bone', 'femur_r', box([-0.018, 0.46, 0.072], [0.018, 0.92, 0.108])),
      mesh('femur_l', 'bone', 'femur_l', box([-0.018, 0.46, -0.108], [0.018, 0.92, -0.072])),
    ];
    for (const m of this.muscles) {
      meshes.push({ name: `${m.name}_mesh`, kind: 'muscle', region: m.femur,
        vertices: b.add(this.muscleSurface(m, 0, false, this.matrix({ q: [1, 0, 0, 0], t: [0, 0, 0] }))),
        triangles: b.add(new Uint32Array(this.unit.triangles)) });
    }
    return b.encode({
      type: 'model', subject: this.o.subject, revision: this.o.revision, source: 'mock_scene',
      regions: [
        { name: 'pelvis', parent: '', rest: { q: [1, 0, 0, 0], t: [0, 0, 0] } },
        { name: 'femur_r', parent: 'pelvis', rest: { q: [1, 0, 0, 0], t: [0, 0, 0] } },
        { name: 'femur_l', parent: 'pelvis', rest: { q: [1, 0, 0, 0], t: [0, 0, 0] } },
      ],
      meshes,
      muscles: this.muscles.map((m) => ({ name: m.name, mesh: `${m.name}_mesh`, origin: 'pelvis', insertion: m.femur,
        lines: [`${m.name}_a`, `${m.name}_b`], fibre_count: this.o.fibres, fibre_segments: this.o.segmentsPerFibre })),
      joints: [
        { name: 'hip_r', parent: 'pelvis', child: 'femur_r', coordinates: ['hip_flexion_r', 'hip_adduction_r', 'hip_rotation_r'] },
        { name: 'hip_l', parent: 'pelvis', child: 'femur_l', coordinates: ['hip_flexion_l', 'hip_adduction_l', 'hip_rotation_l'] },
        { name: 'knee_r', parent: 'femur_r', child: 'tibia_r', coordinates: ['knee_angle_r'] },
      ],
      markers: Object.keys(MARKERS),
    });
  }

  points(flat) {
    if (!this.o.zUp) return flat;
    const out = [];
    for (let i = 0; i < flat.length; i += 3) out.push(...this.toModel([flat[i], flat[i + 1], flat[i + 2]]));
    return out;
  }

  // Rest (Y-up) shape of muscle m at time t, written into out (flat x y z) after the rigid
  // transform M (a 3×4 row-major matrix): stretched along its axis by s, thinner by 1/√s
  // (volume kept), with a travelling ripple when `wobble`. Typed arrays and no per-point
  // objects: the mock must cost little next to the page it is measuring.
  deformInto(m, unit, t, wobble, M, out, stretchOf) {
    const w = 2 * Math.PI * 0.5 * t;
    const s = wobble ? 1 + 0.12 * Math.sin(w + m.phase) : 1;
    const [cx, cy, cz] = m.centre, [ax, ay, az] = m.axes;
    for (let i = 0; i < unit.length; i += 3) {
      const extra = stretchOf ? stretchOf(i / 3) : 1;
      const ly = unit[i + 1] * extra;
      const ripple = wobble ? 1 + 0.04 * Math.sin(10 * ly - 2 * Math.PI * t) : 1;
      const r = ripple / Math.sqrt(s);
      const x = cx + unit[i] * ax * r, y = cy + ly * ay * s, z = cz + unit[i + 2] * az * r;
      out[i] = M[0] * x + M[1] * y + M[2] * z + M[3];
      out[i + 1] = M[4] * x + M[5] * y + M[6] * z + M[7];
      out[i + 2] = M[8] * x + M[9] * y + M[10] * z + M[11];
    }
    return out;
  }

  muscleSurface(m, t, wobble, M = IDENTITY) {
    return this.deformInto(m, this.unit.vertices, t, wobble, M, new Float32Array(this.unit.vertices.length));
  }

  // Unit-sphere coordinates of the fibres: straight lines along the long axis, spread over the
  // cross-section, ending short of the poles.
  unitFibres() {
    if (this._unitFibres) return this._unitFibres;
    const F = this.o.fibres, S = this.o.segmentsPerFibre, u = new Float32Array(F * (S + 1) * 3);
    for (let f = 0, i = 0; f < F; f++) {
      const rho = 0.7 * Math.sqrt((f + 0.5) / F), ang = f * 2.39996;
      for (let k = 0; k <= S; k++, i += 3) {
        const y = -0.85 + (1.7 * k) / S, shrink = Math.sqrt(1 - y * y);
        u[i] = rho * Math.cos(ang) * shrink; u[i + 1] = y; u[i + 2] = rho * Math.sin(ang) * shrink;
      }
    }
    return (this._unitFibres = u);
  }

  fibrePoints(m, t, wobble, M = IDENTITY) {
    const S1 = this.o.segmentsPerFibre + 1;
    const w = 2 * Math.PI * 0.5 * t;
    // Each fibre gets its own extra stretch, so the colours along the muscle vary.
    const stretchOf = wobble ? (p) => 1 + 0.08 * Math.sin(w + Math.floor(p / S1)) : null;
    const u = this.unitFibres();
    return this.deformInto(m, u, t, wobble, M, new Float32Array(u.length), stretchOf);
  }

  // Y-up poses at time t: the pelvis walks forward, bobs and turns a little, the femurs swing
  // about the hips.
  poses(t) {
    const w = 2 * Math.PI * 0.5 * t;
    const forward = this.o.walk * ((((t % PERIOD_S) + PERIOD_S) % PERIOD_S) / PERIOD_S);
    const pelvis = { q: qaxis([0, 1, 0], 0.05 * Math.sin(w)), t: [forward, 0.01 * Math.sin(2 * w), 0] };
    const angles = {
      femur_r: [0.45 * Math.sin(w), 0.05 * Math.sin(w + 1), 0.02 * Math.sin(2 * w)],
      femur_l: [-0.45 * Math.sin(w), -0.05 * Math.sin(w + 1), -0.02 * Math.sin(2 * w)],
    };
    const out = { pelvis, angles };
    for (const [femur, [flex, add_, rot]] of Object.entries(angles)) {
      const qr = qmul(qmul(qaxis([0, 0, 1], flex), qaxis([1, 0, 0], femur === 'femur_r' ? -add_ : add_)), qaxis([0, 1, 0], rot));
      const c = HIP[femur];
      out[femur] = { q: qmul(pelvis.q, qr), t: add(qrot(pelvis.q, sub(c, qrot(qr, c))), pelvis.t) };
    }
    return out;
  }

  // 3×4 matrix taking Y-up rest points through `pose` into the model frame.
  matrix(pose) {
    const q = this.o.zUp ? qmul(Q_ZUP, pose.q) : pose.q;
    const t = this.toModel(pose.t);
    const [w, x, y, z] = q;
    return [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y), t[0],
      2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x), t[1],
      2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y), t[2]];
  }

  // The frame's content at phase time t (the motion repeats every PERIOD_S), with
  // placeholders for the stamps: frameMessage() fills them in.
  compose(t, withMarkers) {
    const b = new MessageBuilder();
    const poses = this.poses(t);
    const items = [];
    const item = (fields) => { const it = { frame: 0, source_stamp_ms: 0, ...fields }; items.push(it); return it; };
    const h = { type: 'frame', revision: this.o.revision, frame: 0, source_stamp_ms: 0, sent_ms: 0, skipped: 0 };
    h.poses = item({ regions: ['pelvis', 'femur_r', 'femur_l'].map((name) => ({ name, ...this.poseToModel(poses[name]),
      quality: 'good', residual_rms: 0.003 })) });
    const hip = (side) => poses.angles[`femur_${side}`];
    h.joints = item({ joints: [{ name: 'hip_r', coordinates: hip('r') }, { name: 'hip_l', coordinates: hip('l') },
      { name: 'knee_r', coordinates: [0.3 + 0.3 * Math.sin(Math.PI * t)] }] });
    if (withMarkers) {
      const names = Object.keys(MARKERS);
      const pos = new Float32Array(names.length * 3), valid = new Uint8Array(names.length);
      names.forEach((n, i) => {
        const [region, p] = MARKERS[n];
        pos.set(this.toModel(apply(poses[region], p)), i * 3);
        valid[i] = n === 'RTHI' && t % PERIOD_S < 0.5 ? 0 : 1; // occluded a quarter of the time
      });
      h.markers = item({ positions: b.add(pos), valid: b.add(valid) });
    }
    h.meshes = [];
    h.fibres = [];
    h.lines = [];
    for (const m of this.muscles) {
      const pose = poses[m.femur];
      const M = this.matrix(pose);
      h.meshes.push(item({ muscle: m.name, vertices: b.add(this.muscleSurface(m, t, true, M)),
        volume_error_percent: 1.5 * Math.sin(Math.PI * t + m.phase), penetrating_vertices: 0 }));
      // Lengths from the Y-up shapes before the rigid motion, which does not change them.
      const rest = this.fibrePoints(m, 0, false), now = this.fibrePoints(m, t, true);
      const S1 = this.o.segmentsPerFibre + 1;
      const lengths = new Float32Array(this.o.fibres), restLengths = new Float32Array(this.o.fibres);
      for (let f = 0; f < this.o.fibres; f++) {
        for (let k = 1; k < S1; k++) {
          const i = (f * S1 + k) * 3, j = i - 3;
          lengths[f] += Math.hypot(now[i] - now[j], now[i + 1] - now[j + 1], now[i + 2] - now[j + 2]);
          restLengths[f] += Math.hypot(rest[i] - rest[j], rest[i + 1] - rest[j + 1], rest[i + 2] - rest[j + 2]);
        }
      }
      h.fibres.push(item({ muscle: m.name, fibre_count: this.o.fibres, segment_count: this.o.segmentsPerFibre,
        points: b.add(this.fibrePoints(m, t, true, M)), lengths: b.add(lengths), rest_lengths: b.add(restLengths) }));
      const origin = apply(poses.pelvis, [m.centre[0] * 0.5, 0.97, m.centre[2]]);
      const insertion = apply(pose, [m.centre[0], 0.5, m.centre[2]]);
      const lines = ['a', 'b'].map((suffix, li) => {
        const n = 12, p = new Float32Array(n * 3);
        let length = 0, prev = null;
        for (let k = 0; k < n; k++) {
          const u = k / (n - 1), bulge = Math.sin(Math.PI * u) * (0.03 + 0.015 * li) * Math.sign(m.centre[0] || 1);
          const q = add(add(origin, sub(insertion, origin).map((c) => c * u)), [bulge, 0, (li - 0.5) * 0.02]);
          if (prev) length += Math.hypot(...sub(q, prev));
          prev = q;
          p.set(this.toModel(q), k * 3);
        }
        return { name: `${m.name}_${suffix}`, length, wrapped: li === 1, points: b.add(p) };
      });
      h.lines.push(item({ muscle: m.name, lines }));
    }
    return { b, h, items };
  }

  // The next frame message, stamped now. With `rate` given, the content of each phase of
  // the PERIOD_S-long motion is computed once and replayed: only the header is new.
  frameMessage({ full = true, rate = 0 } = {}) {
    const now = performance.timeOrigin + performance.now();
    const frame = ++this.frameIndex;
    const withMarkers = full || frame % 2 === 0; // markers only every other frame: "only what changed"
    let c;
    if (rate > 0) {
      const phases = Math.round(PERIOD_S * rate);
      const k = frame % phases;
      const key = `${k}:${withMarkers}`;
      this.cache = this.cache || new Map();
      c = this.cache.get(key);
      if (!c) this.cache.set(key, (c = this.compose(k / rate, withMarkers)));
    } else {
      c = this.compose((now - this.start) / 1000, withMarkers);
    }
    const stamp = now - 2; // as if the pipeline took 2 ms before the bridge saw it
    for (const it of c.items) { it.frame = frame; it.source_stamp_ms = stamp; }
    Object.assign(c.h, { frame, source_stamp_ms: stamp, sent_ms: now });
    return c.b.encode(c.h);
  }
}

// Plays the bridge to `page` over its /ws WebSocket: the model on connect, then frames at
// `rate` Hz; honours pause / resume / model. Returns counters and stop().
export async function routeMockBridge(page, { rate = 30, ...sceneOpts } = {}) {
  const stats = { connections: 0, modelsSent: 0, framesSent: 0, bytesSent: 0, commands: [] };
  const sessions = new Set();
  const sockets = new Set();
  await page.routeWebSocket(/\/ws(\?.*)?$/, (ws) => {
    const scene = new MockScene(sceneOpts);
    sockets.add(ws);
    let paused = false, full = true;
    const send = (buf) => { ws.send(buf); stats.bytesSent += buf.length; };
    stats.connections++;
    send(scene.modelMessage());
    stats.modelsSent++;
    const timer = setInterval(() => {
      if (paused) return;
      send(scene.frameMessage({ full, rate }));
      full = false;
      stats.framesSent++;
    }, 1000 / rate);
    sessions.add(timer);
    ws.onMessage((m) => {
      const text = String(m);
      stats.commands.push(text);
      if (text === 'pause') paused = true;
      else if (text === 'resume') { paused = false; full = true; }
      else if (text === 'model') { send(scene.modelMessage()); stats.modelsSent++; full = true; }
    });
    ws.onClose(() => { clearInterval(timer); sessions.delete(timer); sockets.delete(ws); });
  });
  return {
    stats,
    // Options of the scenes of the next connections (e.g. a new revision).
    set(opts) { Object.assign(sceneOpts, opts); },
    // Drops every connection, as a bridge restart would.
    async disconnect() {
      for (const t of sessions) clearInterval(t);
      sessions.clear();
      await Promise.all([...sockets].map((ws) => ws.close({ code: 1001, reason: 'mock restart' }).catch(() => {})));
      sockets.clear();
    },
    stop() { for (const t of sessions) clearInterval(t); sessions.clear(); },
  };
}
