// The three.js objects of one model revision: bone meshes moved by region poses, muscle
// surfaces, fibres, lines of action and markers. Frame items are written into the existing
// buffer attributes (a new BufferGeometry only when a size changes), because frames come at
// tens of hertz with thousands of vertices each.

import * as THREE from 'three';
import { muscleColour, fibreChangeColour, volumeErrorCss } from './colours.js';

export const LAYERS = ['bones', 'muscles', 'fibres', 'lines', 'markers'];

const MARKER_RADIUS = 0.007; // metres: a real marker ball is about 14 mm across
const MUSCLE_OPACITY = 0.6; // translucent, so the fibres inside them show
const SELECTED_OPACITY = 0.9;

const NON_MUSCLE_MATERIAL = {
  bone: () => new THREE.MeshLambertMaterial({ color: '#e6dfcc' }),
  obstacle: () => new THREE.MeshLambertMaterial({ color: '#8a919c', transparent: true, opacity: 0.5, depthWrite: false }),
  skin: () => new THREE.MeshLambertMaterial({ color: '#d8c0a8', transparent: true, opacity: 0.12, depthWrite: false }),
};

function checkedVertices(arrays, ref, what) {
  const v = arrays(ref, 'f32');
  if (v.length % 3 !== 0) throw new Error(`${what}: ${v.length} vertex values is not a multiple of 3`);
  return v;
}

function checkedTriangles(arrays, ref, vertexCount, what) {
  const t = arrays(ref, 'u32');
  if (t.length % 3 !== 0) throw new Error(`${what}: ${t.length} triangle indices is not a multiple of 3`);
  for (let i = 0; i < t.length; i++) {
    if (t[i] >= vertexCount) throw new Error(`${what}: triangle index ${t[i]} ≥ vertex count ${vertexCount}`);
  }
  return t;
}

// Area-weighted vertex normals straight on the typed arrays: three's computeVertexNormals
// goes through Vector3 objects and costs several times more per frame.
function computeNormals(pos, index, normals) {
  normals.fill(0);
  for (let i = 0; i < index.length; i += 3) {
    const a = index[i] * 3, b = index[i + 1] * 3, c = index[i + 2] * 3;
    const e1x = pos[b] - pos[a], e1y = pos[b + 1] - pos[a + 1], e1z = pos[b + 2] - pos[a + 2];
    const e2x = pos[c] - pos[a], e2y = pos[c + 1] - pos[a + 1], e2z = pos[c + 2] - pos[a + 2];
    const nx = e1y * e2z - e1z * e2y, ny = e1z * e2x - e1x * e2z, nz = e1x * e2y - e1y * e2x;
    normals[a] += nx; normals[a + 1] += ny; normals[a + 2] += nz;
    normals[b] += nx; normals[b + 1] += ny; normals[b + 2] += nz;
    normals[c] += nx; normals[c + 1] += ny; normals[c + 2] += nz;
  }
  for (let i = 0; i < normals.length; i += 3) {
    const l = Math.hypot(normals[i], normals[i + 1], normals[i + 2]) || 1;
    normals[i] /= l; normals[i + 1] /= l; normals[i + 2] /= l;
  }
}

// On software WebGL a rigid mesh of more triangles than this is drawn simplified (see
// simplifyForDisplay; main.js decides): SwiftShader draws some 2–4 million small triangles a
// second on two cores, and the LHDL pelvis alone has 270 000 on some 40 000 pixels of the
// view, most of them smaller than a pixel. At 30 000 the pelvis is drawn from cells of ~5 mm,
// not told apart from the full mesh at the usual zoom.
export const DISPLAY_TRIANGLES = 30000;

// Direction class of a normal: its largest component and that component's sign (0 … 5).
function normalClass(nx, ny, nz) {
  const ax = Math.abs(nx), ay = Math.abs(ny), az = Math.abs(nz);
  if (ax >= ay && ax >= az) return nx >= 0 ? 0 : 1;
  if (ay >= az) return ny >= 0 ? 2 : 3;
  return nz >= 0 ? 4 : 5;
}

// One vertex-clustering pass: vertices in the same cube of side `cell` whose normals fall in
// the same direction class merge into one, at their mean position with their mean normal;
// triangles that lose a corner that way are dropped, and so are repeats of a triangle. The
// direction classes keep the two faces of a thin plate (an iliac wing, a cortex a few mm
// thick) apart, so they are not merged into one sheet with cancelling normals.
function clusterOnce(pos, index, normals, min, cell) {
  const n = pos.length / 3;
  const clusterOf = new Int32Array(n);
  const ids = new Map();
  let dimX = 1, dimY = 1;
  {
    let maxX = -Infinity, maxY = -Infinity;
    for (let i = 0; i < pos.length; i += 3) { if (pos[i] > maxX) maxX = pos[i]; if (pos[i + 1] > maxY) maxY = pos[i + 1]; }
    dimX = Math.floor((maxX - min[0]) / cell) + 1;
    dimY = Math.floor((maxY - min[1]) / cell) + 1;
  }
  for (let v = 0, i = 0; v < n; v++, i += 3) {
    const cx = Math.floor((pos[i] - min[0]) / cell), cy = Math.floor((pos[i + 1] - min[1]) / cell);
    const cz = Math.floor((pos[i + 2] - min[2]) / cell);
    const key = ((cz * dimY + cy) * dimX + cx) * 6 + normalClass(normals[i], normals[i + 1], normals[i + 2]);
    let id = ids.get(key);
    if (id === undefined) { id = ids.size; ids.set(key, id); }
    clusterOf[v] = id;
  }
  const count = ids.size;
  const out = new Uint32Array(index.length);
  const seen = new Set();
  // A triangle's key is a number while count³ is an exact double, else a string.
  const numeric = count < 200000;
  let k = 0;
  for (let t = 0; t < index.length; t += 3) {
    const a = clusterOf[index[t]], b = clusterOf[index[t + 1]], c = clusterOf[index[t + 2]];
    if (a === b || b === c || a === c) continue;
    // The same corners rotated are the same triangle; reversed, they are its back, which is
    // kept (it may be the other side of a thin part). Keyed from the smallest corner on.
    let p = c, q = a, r = b;
    if (a < b && a < c) { p = a; q = b; r = c; } else if (b < c) { p = b; q = c; r = a; }
    const key = numeric ? (p * count + q) * count + r : `${p},${q},${r}`;
    if (seen.has(key)) continue;
    seen.add(key);
    out[k++] = a; out[k++] = b; out[k++] = c;
  }
  return { clusterOf, count, index: out.subarray(0, k) };
}

// A lighter copy of a rigid surface for drawing, of at most about `maxTriangles` triangles,
// or null if it has no more than that already. The cell size starts from the surface's area
// (a triangulated surface has about two triangles per vertex) and grows until the result fits.
export function simplifyForDisplay(pos, index, normals, maxTriangles = DISPLAY_TRIANGLES) {
  if (index.length / 3 <= maxTriangles || pos.length < 9) return null;
  let area = 0;
  const min = [Infinity, Infinity, Infinity];
  for (let i = 0; i < pos.length; i += 3) {
    for (let a = 0; a < 3; a++) if (pos[i + a] < min[a]) min[a] = pos[i + a];
  }
  for (let i = 0; i < index.length; i += 3) {
    const a = index[i] * 3, b = index[i + 1] * 3, c = index[i + 2] * 3;
    const e1x = pos[b] - pos[a], e1y = pos[b + 1] - pos[a + 1], e1z = pos[b + 2] - pos[a + 2];
    const e2x = pos[c] - pos[a], e2y = pos[c + 1] - pos[a + 1], e2z = pos[c + 2] - pos[a + 2];
    area += 0.5 * Math.hypot(e1y * e2z - e1z * e2y, e1z * e2x - e1x * e2z, e1x * e2y - e1y * e2x);
  }
  if (!(area > 0)) return null;
  let cell = Math.sqrt((2 * area) / maxTriangles);
  let result = null;
  for (let attempt = 0; attempt < 6; attempt++) {
    result = clusterOnce(pos, index, normals, min, cell);
    const triangles = result.index.length / 3;
    if (triangles <= maxTriangles) break;
    cell *= Math.sqrt(triangles / maxTriangles) * 1.05;
  }
  const { clusterOf, count } = result;
  const sum = new Float64Array(count * 3), nsum = new Float64Array(count * 3), members = new Uint32Array(count);
  for (let v = 0; v < clusterOf.length; v++) {
    const c = clusterOf[v] * 3, i = v * 3;
    sum[c] += pos[i]; sum[c + 1] += pos[i + 1]; sum[c + 2] += pos[i + 2];
    nsum[c] += normals[i]; nsum[c + 1] += normals[i + 1]; nsum[c + 2] += normals[i + 2];
    members[clusterOf[v]]++;
  }
  const outPos = new Float32Array(count * 3), outNormals = new Float32Array(count * 3);
  for (let c = 0; c < count; c++) {
    const i = c * 3, m = members[c];
    outPos[i] = sum[i] / m; outPos[i + 1] = sum[i + 1] / m; outPos[i + 2] = sum[i + 2] / m;
    const l = Math.hypot(nsum[i], nsum[i + 1], nsum[i + 2]) || 1;
    outNormals[i] = nsum[i] / l; outNormals[i + 1] = nsum[i + 1] / l; outNormals[i + 2] = nsum[i + 2] / l;
  }
  return { vertices: outPos, normals: outNormals, triangles: result.index.slice(), cell };
}

// The geometry a rigid (non-muscle) mesh is drawn with: as sent, or simplified when it has
// more than `maxTriangles` triangles (0: never). Returns {geometry, sentTriangles, drawnTriangles}.
function rigidGeometry(vertices, triangles, maxTriangles) {
  const full = surfaceGeometry(vertices, triangles, false);
  const sent = triangles.length / 3;
  const simple = maxTriangles > 0
    ? simplifyForDisplay(full.attributes.position.array, full.index.array, full.attributes.normal.array, maxTriangles)
    : null;
  if (!simple) return { geometry: full, sentTriangles: sent, drawnTriangles: sent };
  full.dispose();
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(simple.vertices, 3));
  g.setAttribute('normal', new THREE.BufferAttribute(simple.normals, 3));
  g.setIndex(new THREE.BufferAttribute(simple.triangles, 1));
  return { geometry: g, sentTriangles: sent, drawnTriangles: simple.triangles.length / 3 };
}

function surfaceGeometry(vertices, triangles, dynamic) {
  const g = new THREE.BufferGeometry();
  const pos = new THREE.BufferAttribute(new Float32Array(vertices), 3);
  const nrm = new THREE.BufferAttribute(new Float32Array(vertices.length), 3);
  if (dynamic) { pos.setUsage(THREE.DynamicDrawUsage); nrm.setUsage(THREE.DynamicDrawUsage); }
  g.setAttribute('position', pos);
  g.setAttribute('normal', nrm);
  g.setIndex(new THREE.BufferAttribute(new Uint32Array(triangles), 1));
  computeNormals(pos.array, g.index.array, nrm.array);
  return g;
}

export class ModelScene {
  // options: {displayTriangles: the most triangles a rigid mesh is drawn with (0: as sent)}
  constructor(model, arrays, { displayTriangles = 0 } = {}) {
    this.model = model;
    this.displayTriangles = displayTriangles;
    // Triangles of the rigid meshes: in the model, and drawn (fewer where simplified).
    this.rigidTriangles = { sent: 0, drawn: 0 };
    this.root = new THREE.Group();
    this.layers = {};
    for (const name of LAYERS) {
      this.layers[name] = new THREE.Group();
      this.layers[name].name = name;
      this.root.add(this.layers[name]);
    }
    this.bounds = new THREE.Box3();
    this.regionMeshes = new Map(); // region name → rigid meshes drawn with its pose
    this.muscles = new Map(); // muscle name → {name, colour, mesh, fibres, lines, volumeError}
    this.colourMode = 'muscle';
    this.selected = '';
    this.markerNames = Array.isArray(model.markers) ? model.markers : [];
    this.fibresShown = 0;
    this.buildMeshes(arrays);
    this.buildMarkers();
    // Where the subject is now: the centre of the rest bounds carried by the pose of the root
    // region (the one without a parent, else the first listed). A recorded trial walks the
    // subject metres away from its rest place, so the camera follows this point (scene.js).
    this.restCentre = this.bounds.getCenter(new THREE.Vector3());
    const regions = Array.isArray(model.regions) ? model.regions : [];
    const root = regions.find((r) => r && !r.parent) || regions[0];
    this.anchorRegion = root && typeof root.name === 'string' ? root.name : null;
    this.anchor = null; // null until a pose of the anchor region arrives
  }

  buildMeshes(arrays) {
    const meshes = new Map((this.model.meshes || []).map((m) => [m.name, m]));
    const muscleOfMesh = new Map();
    (this.model.muscles || []).forEach((m, i) => {
      const entry = { name: m.name, colour: muscleColour(i), mesh: null, vertexValues: 0, fibres: null,
        lines: new Map(), volumeError: NaN };
      this.muscles.set(m.name, entry);
      if (m.mesh) muscleOfMesh.set(m.mesh, entry);
    });
    for (const info of meshes.values()) {
      const vertices = checkedVertices(arrays, info.vertices, `mesh ${info.name}`);
      const triangles = checkedTriangles(arrays, info.triangles, vertices.length / 3, `mesh ${info.name}`);
      const v = new THREE.Vector3();
      for (let i = 0; i < vertices.length; i += 3) this.bounds.expandByPoint(v.fromArray(vertices, i));
      const muscle = muscleOfMesh.get(info.name);
      if (muscle || info.kind === 'muscle') {
        // A muscle mesh no muscle names is still drawn, at rest, in grey.
        const colour = muscle ? muscle.colour : '#9a9a9a';
        const EXP = new Set((globalThis.location ? new URLSearchParams(globalThis.location.search).get('exp') || '' : '').split(','));
        const material = new THREE.MeshLambertMaterial({ color: colour, transparent: !EXP.has('opaque') && !EXP.has('opaquedw'), opacity: MUSCLE_OPACITY,
          depthWrite: EXP.has('opaquedw'), emissive: colour, emissiveIntensity: 0 });
        const mesh = new THREE.Mesh(surfaceGeometry(vertices, triangles, true), material);
        if (EXP.has('opaque')) mesh.renderOrder = 1;
        mesh.name = info.name;
        mesh.frustumCulled = false; // deformed vertices may leave the rest bounding sphere
        this.layers.muscles.add(mesh);
        if (muscle) { muscle.mesh = mesh; muscle.vertexValues = vertices.length; }
      } else {
        const make = NON_MUSCLE_MATERIAL[info.kind] || NON_MUSCLE_MATERIAL.bone;
        const { geometry, sentTriangles, drawnTriangles } = rigidGeometry(vertices, triangles, this.displayTriangles);
        this.rigidTriangles.sent += sentTriangles;
        this.rigidTriangles.drawn += drawnTriangles;
        const mesh = new THREE.Mesh(geometry, make());
        mesh.name = info.name;
        mesh.matrixAutoUpdate = false; // its matrix is the region pose, set directly
        this.layers.bones.add(mesh);
        if (!this.regionMeshes.has(info.region)) this.regionMeshes.set(info.region, []);
        this.regionMeshes.get(info.region).push(mesh);
      }
    }
    if (this.bounds.isEmpty()) this.bounds.set(new THREE.Vector3(-0.5, -0.5, -0.5), new THREE.Vector3(0.5, 0.5, 0.5));
  }

  // Room for `capacity` marker balls (a few pixels across at the usual zoom: 10 × 6 facets
  // are plenty, and software WebGL pays for every triangle).
  buildMarkers(capacity = this.markerNames.length) {
    if (this.markers) {
      this.layers.markers.remove(this.markers);
      this.markers.geometry.dispose();
      this.markers.dispose();
    }
    this.markerMaterial = this.markerMaterial || new THREE.MeshLambertMaterial({ color: '#f4f4f4' });
    this.markers = new THREE.InstancedMesh(new THREE.SphereGeometry(MARKER_RADIUS, 10, 6), this.markerMaterial,
      Math.max(1, capacity));
    this.markerCapacity = Math.max(1, capacity);
    this.markers.count = 0; // nothing to show until positions arrive
    this.markers.frustumCulled = false;
    this.layers.markers.add(this.markers);
    this.markersShown = 0;
  }

  applyPoses(regions) {
    const q = new THREE.Quaternion(), t = new THREE.Vector3(), one = new THREE.Vector3(1, 1, 1);
    // Without an anchor region in the model, the first region of the poses stands in.
    const anchorName = this.anchorRegion ?? (regions[0] && regions[0].name);
    for (const r of regions) {
      const meshes = this.regionMeshes.get(r.name);
      const isAnchor = r.name === anchorName;
      if ((!meshes && !isAnchor) || !Array.isArray(r.q) || !Array.isArray(r.t)) continue;
      q.set(r.q[1], r.q[2], r.q[3], r.q[0]).normalize(); // wire order is [w, x, y, z]
      t.set(r.t[0], r.t[1], r.t[2]);
      if (isAnchor && Number.isFinite(q.x + q.y + q.z + q.w + t.x + t.y + t.z)) {
        this.anchor = (this.anchor || new THREE.Vector3()).copy(this.restCentre).applyQuaternion(q).add(t);
      }
      for (const m of meshes || []) { m.matrix.compose(t, q, one); m.matrixWorldNeedsUpdate = true; }
    }
  }

  applyMuscleMesh(name, vertices, volumeError) {
    const m = this.muscles.get(name);
    if (!m) return;
    m.volumeError = volumeError;
    if (m.mesh && vertices.length === m.vertexValues) {
      const g = m.mesh.geometry;
      g.attributes.position.array.set(vertices);
      computeNormals(g.attributes.position.array, g.index.array, g.attributes.normal.array);
      g.attributes.position.needsUpdate = true;
      g.attributes.normal.needsUpdate = true;
    } else if (m.mesh) {
      throw new Error(`muscle ${name}: ${vertices.length / 3} vertices, its mesh has ${m.vertexValues / 3}`);
    }
    if (this.colourMode === 'volume') this.updateColours();
  }

  applyFibres(name, fibreCount, segmentCount, points, lengths, restLengths) {
    const m = this.muscles.get(name);
    if (!m) return;
    const perFibre = segmentCount + 1;
    if (points.length !== fibreCount * perFibre * 3) {
      throw new Error(`fibres of ${name}: ${points.length} values for ${fibreCount} × ${perFibre} points`);
    }
    if (lengths.length !== fibreCount || restLengths.length !== fibreCount) {
      throw new Error(`fibres of ${name}: ${lengths.length} lengths, ${restLengths.length} rest lengths for ${fibreCount} fibres`);
    }
    if (!m.fibres || m.fibres.fibreCount !== fibreCount || m.fibres.segmentCount !== segmentCount) {
      if (m.fibres) { this.layers.fibres.remove(m.fibres.obj); m.fibres.obj.geometry.dispose(); }
      const g = new THREE.BufferGeometry();
      const pos = new THREE.BufferAttribute(new Float32Array(points.length), 3).setUsage(THREE.DynamicDrawUsage);
      const col = new THREE.BufferAttribute(new Float32Array(points.length), 3).setUsage(THREE.DynamicDrawUsage);
      const index = new Uint32Array(fibreCount * segmentCount * 2);
      let k = 0;
      for (let f = 0; f < fibreCount; f++) {
        for (let s = 0; s < segmentCount; s++) { index[k++] = f * perFibre + s; index[k++] = f * perFibre + s + 1; }
      }
      g.setAttribute('position', pos);
      g.setAttribute('color', col);
      g.setIndex(new THREE.BufferAttribute(index, 1));
      // Drawn after the translucent muscles (which write no depth), so a fibre inside its
      // muscle shows at full colour; bones, which do write depth, still hide it.
      const EXP = new Set((globalThis.location ? new URLSearchParams(globalThis.location.search).get('exp') || '' : '').split(','));
      this.fibreMaterial = this.fibreMaterial || new THREE.LineBasicMaterial({ vertexColors: true, transparent: !EXP.has('fibreopaque') });
      const obj = new THREE.LineSegments(g, this.fibreMaterial);
      obj.renderOrder = 2;
      obj.frustumCulled = false;
      obj.name = `${name} fibres`;
      this.layers.fibres.add(obj);
      m.fibres = { obj, fibreCount, segmentCount };
    }
    const g = m.fibres.obj.geometry;
    g.attributes.position.array.set(points);
    const col = g.attributes.color.array;
    for (let f = 0; f < fibreCount; f++) {
      const base = f * perFibre * 3;
      fibreChangeColour(lengths[f] / restLengths[f] - 1, col, base);
      for (let p = 1; p < perFibre; p++) col.copyWithin(base + p * 3, base, base + 3);
    }
    g.attributes.position.needsUpdate = true;
    g.attributes.color.needsUpdate = true;
    this.fibresShown = 0;
    for (const mm of this.muscles.values()) if (mm.fibres) this.fibresShown += mm.fibres.fibreCount;
  }

  applyLines(name, lines) {
    const m = this.muscles.get(name);
    if (!m) return;
    const seen = new Set();
    for (const { name: lineName, points } of lines) {
      if (points.length % 3 !== 0) throw new Error(`line ${lineName}: ${points.length} values is not x y z points`);
      seen.add(lineName);
      let line = m.lines.get(lineName);
      const capacity = line ? line.geometry.attributes.position.array.length : 0;
      if (!line || capacity < points.length) {
        if (line) { this.layers.lines.remove(line); line.geometry.dispose(); }
        const g = new THREE.BufferGeometry();
        // Room to grow: a wrapping line gains points when it wraps around more of an obstacle.
        g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(Math.max(points.length * 2, 48)), 3)
          .setUsage(THREE.DynamicDrawUsage));
        const colour = new THREE.Color(m.colour).lerp(new THREE.Color('#ffffff'), 0.45);
        line = new THREE.Line(g, new THREE.LineBasicMaterial({ color: colour, transparent: true }));
        line.renderOrder = 2; // over the muscles, as the fibres
        line.frustumCulled = false;
        line.name = lineName;
        m.lines.set(lineName, line);
        this.layers.lines.add(line);
      }
      line.geometry.attributes.position.array.set(points);
      line.geometry.attributes.position.needsUpdate = true;
      line.geometry.setDrawRange(0, points.length / 3);
    }
    // A line the muscle no longer reports is hidden rather than left at its last place.
    for (const [lineName, line] of m.lines) line.visible = seen.has(lineName);
  }

  applyMarkers(positions, valid) {
    // The marker names are "empty until known" (PROTOCOL.md): until then the markers are
    // drawn as they come, unnamed; once named, their count must match the names.
    const named = this.markerNames.length > 0;
    const n = named ? this.markerNames.length : valid.length;
    if (positions.length !== n * 3 || valid.length !== n) {
      throw new Error(named ? `markers: ${positions.length / 3} positions, ${valid.length} flags for ${n} names`
        : `markers: ${positions.length / 3} positions, ${valid.length} flags`);
    }
    if (n > this.markerCapacity) this.buildMarkers(n);
    const mat = new THREE.Matrix4();
    let shown = 0;
    for (let i = 0; i < n; i++) {
      const x = positions[i * 3], y = positions[i * 3 + 1], z = positions[i * 3 + 2];
      // Occluded markers go to the end of the instance list, past `count`, so they are not drawn.
      if (!valid[i] || !Number.isFinite(x + y + z)) continue;
      mat.makeTranslation(x, y, z);
      this.markers.setMatrixAt(shown++, mat);
    }
    this.markers.count = shown;
    this.markers.instanceMatrix.needsUpdate = true;
    this.markersShown = shown;
  }

  setLayerVisible(layer, visible) {
    if (this.layers[layer]) this.layers[layer].visible = visible;
  }

  setColourMode(mode) {
    this.colourMode = mode;
    this.updateColours();
  }

  setSelected(name) {
    this.selected = name;
    this.updateColours();
  }

  updateColours() {
    for (const m of this.muscles.values()) {
      if (!m.mesh) continue;
      const css = this.colourMode === 'volume' ? volumeErrorCss(m.volumeError) : m.colour;
      const mat = m.mesh.material;
      const selected = m.name === this.selected;
      mat.color.set(css);
      mat.emissive.set(css);
      mat.emissiveIntensity = selected ? 0.35 : 0;
      mat.opacity = selected ? SELECTED_OPACITY : MUSCLE_OPACITY;
    }
  }

  musclesShown() {
    let n = 0;
    for (const m of this.muscles.values()) if (m.mesh) n++;
    return n;
  }

  dispose() {
    this.markers.dispose();
    this.root.traverse((o) => {
      if (o.geometry) o.geometry.dispose();
      if (o.material) o.material.dispose();
    });
    this.root.removeFromParent();
  }
}
