// The three.js objects of one model revision: bone meshes moved by region poses, muscle
// surfaces, fibres, lines of action and markers. Frame items are written into the existing
// buffer attributes (a new BufferGeometry only when a size changes), because frames come at
// tens of hertz with thousands of vertices each.

import * as THREE from 'three';
import { muscleColour, fibreChangeColour, volumeErrorCss } from './colours.js';
import { computeNormals, clusterMeans, surfaceArea, shareBudget } from './simplify.js';
import { checkedVertices, checkedTriangles, rigidGeometry, muscleGeometry } from './geometry.js';

export const LAYERS = ['bones', 'muscles', 'fibres', 'lines', 'markers'];

const MARKER_RADIUS = 0.007; // metres: a real marker ball is about 14 mm across
const MUSCLE_OPACITY = 0.6; // translucent, so the fibres inside them show
const SELECTED_OPACITY = 0.9;

const NON_MUSCLE_MATERIAL = {
  bone: () => new THREE.MeshLambertMaterial({ color: '#e6dfcc' }),
  obstacle: () => new THREE.MeshLambertMaterial({ color: '#8a919c', transparent: true, opacity: 0.5, depthWrite: false }),
  skin: () => new THREE.MeshLambertMaterial({ color: '#d8c0a8', transparent: true, opacity: 0.12, depthWrite: false }),
};

export class ModelScene {
  // options: {boneTriangles, muscleTriangles: about the most triangles the rigid meshes, the
  // muscle surfaces are drawn with, in all (0: as sent; see simplify.js)}
  constructor(model, arrays, { boneTriangles = 0, muscleTriangles = 0 } = {}) {
    this.model = model;
    this.budget = { bones: boneTriangles, muscles: muscleTriangles };
    // Triangles of the rigid meshes and of the muscles: in the model, and drawn (fewer where
    // simplified).
    this.rigidTriangles = { sent: 0, drawn: 0 };
    this.muscleTriangles = { sent: 0, drawn: 0 };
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
      // clusters: how its vertices are averaged into the drawn ones, when it is simplified.
      const entry = { name: m.name, colour: muscleColour(i), mesh: null, vertexValues: 0, clusters: null, fibres: null,
        lines: new Map(), volumeError: NaN };
      this.muscles.set(m.name, entry);
      if (m.mesh) muscleOfMesh.set(m.mesh, entry);
    });
    // Checked first, then built: the budgets are shared among the meshes by their area (which
    // is only needed, and only computed, where there is a budget).
    const checked = [...meshes.values()].map((info) => {
      const vertices = checkedVertices(arrays, info.vertices, `mesh ${info.name}`);
      const triangles = checkedTriangles(arrays, info.triangles, vertices.length / 3, `mesh ${info.name}`);
      const isMuscle = muscleOfMesh.has(info.name) || info.kind === 'muscle';
      const budgeted = (isMuscle ? this.budget.muscles : this.budget.bones) > 0;
      return { info, vertices, triangles, isMuscle, area: budgeted ? surfaceArea(vertices, triangles) : 0 };
    });
    for (const isMuscle of [true, false]) {
      const group = checked.filter((c) => c.isMuscle === isMuscle);
      const shares = shareBudget(isMuscle ? this.budget.muscles : this.budget.bones, group.map((c) => c.area));
      group.forEach((c, i) => { c.budget = shares[i]; });
    }
    const v = new THREE.Vector3();
    for (const { info, vertices, triangles, isMuscle, budget } of checked) {
      for (let i = 0; i < vertices.length; i += 3) this.bounds.expandByPoint(v.fromArray(vertices, i));
      const muscle = muscleOfMesh.get(info.name);
      if (isMuscle) {
        // A muscle mesh no muscle names is still drawn, at rest, in grey.
        const colour = muscle ? muscle.colour : '#9a9a9a';
        const material = new THREE.MeshLambertMaterial({ color: colour, transparent: true, opacity: MUSCLE_OPACITY,
          depthWrite: false, emissive: colour, emissiveIntensity: 0 });
        const { geometry, clusters } = muscleGeometry(vertices, triangles, budget);
        this.muscleTriangles.sent += triangles.length / 3;
        this.muscleTriangles.drawn += geometry.index.count / 3;
        const mesh = new THREE.Mesh(geometry, material);
        mesh.name = info.name;
        mesh.frustumCulled = false; // deformed vertices may leave the rest bounding sphere
        this.layers.muscles.add(mesh);
        if (muscle) Object.assign(muscle, { mesh, vertexValues: vertices.length, clusters });
      } else {
        const make = NON_MUSCLE_MATERIAL[info.kind] || NON_MUSCLE_MATERIAL.bone;
        const { geometry, sentTriangles, drawnTriangles } = rigidGeometry(vertices, triangles, budget);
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
      if (m.clusters) clusterMeans(m.clusters, vertices, g.attributes.position.array);
      else g.attributes.position.array.set(vertices);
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
      this.fibreMaterial = this.fibreMaterial || new THREE.LineBasicMaterial({ vertexColors: true, transparent: true });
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
