// Unit tests (node --test) of the page's scene objects that need no WebGL: the simplified
// drawing of big rigid meshes and deforming muscles, unnamed markers, and the point the
// camera follows.

import test from 'node:test';
import assert from 'node:assert/strict';
import { parseMessage } from '../src/protocol.js';
import { ModelScene } from '../src/model.js';
import { simplifyForDisplay, clusterSurface, clusterMeans, surfaceArea, shareBudget } from '../src/simplify.js';
import { FrameState } from '../src/state.js';
import { MockScene } from './mock_scene.mjs';

const toArrayBuffer = (buf) => buf.buffer.slice(buf.byteOffset, buf.byteOffset + buf.byteLength);

// A UV sphere of radius r at c, counter-clockwise outward, with its vertex normals.
function sphere(rings, segments, r = 0.1, c = [0, 0, 0]) {
  const v = [], n = [], t = [];
  for (let i = 0; i <= rings; i++) {
    const th = (Math.PI * i) / rings;
    for (let j = 0; j <= segments; j++) {
      const ph = (2 * Math.PI * j) / segments;
      const d = [Math.sin(th) * Math.cos(ph), Math.cos(th), Math.sin(th) * Math.sin(ph)];
      n.push(...d);
      v.push(c[0] + r * d[0], c[1] + r * d[1], c[2] + r * d[2]);
    }
  }
  const at = (i, j) => i * (segments + 1) + j;
  for (let i = 0; i < rings; i++) {
    for (let j = 0; j < segments; j++) {
      if (i > 0) t.push(at(i, j), at(i, j + 1), at(i + 1, j));
      if (i < rings - 1) t.push(at(i, j + 1), at(i + 1, j + 1), at(i + 1, j));
    }
  }
  return { pos: new Float32Array(v), normals: new Float32Array(n), index: new Uint32Array(t) };
}

// A plate of `cells` × `cells` squares on each of its two faces, `thickness` apart (no rim).
function plate(cells, size, thickness) {
  const v = [], n = [], t = [];
  for (const [z, nz] of [[thickness / 2, 1], [-thickness / 2, -1]]) {
    const base = v.length / 3;
    for (let i = 0; i <= cells; i++) {
      for (let j = 0; j <= cells; j++) { v.push((size * i) / cells, (size * j) / cells, z); n.push(0, 0, nz); }
    }
    const at = (i, j) => base + i * (cells + 1) + j;
    for (let i = 0; i < cells; i++) {
      for (let j = 0; j < cells; j++) {
        if (nz > 0) t.push(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1));
        else t.push(at(i, j), at(i + 1, j + 1), at(i + 1, j), at(i, j), at(i, j + 1), at(i + 1, j + 1));
      }
    }
  }
  return { pos: new Float32Array(v), normals: new Float32Array(n), index: new Uint32Array(t) };
}

test('a rigid mesh under the display budget is drawn as sent', () => {
  const s = sphere(20, 40);
  assert.equal(simplifyForDisplay(s.pos, s.index, s.normals, 30000), null);
});

test('a big rigid mesh is simplified to the budget, keeping its shape and its outward faces', () => {
  const r = 0.1, c = [0.3, 1.0, -0.2];
  const s = sphere(200, 400, r, c); // 159 600 triangles
  const out = simplifyForDisplay(s.pos, s.index, s.normals, 20000);
  assert.ok(out);
  const triangles = out.triangles.length / 3;
  assert.ok(triangles <= 20000 && triangles > 5000, `${triangles} triangles`);
  const vertexCount = out.vertices.length / 3;
  for (let i = 0; i < out.triangles.length; i++) assert.ok(out.triangles[i] < vertexCount);
  let outward = 0;
  for (let k = 0; k < vertexCount; k++) {
    const p = [0, 1, 2].map((a) => out.vertices[k * 3 + a] - c[a]);
    const dist = Math.hypot(...p);
    // A cluster's mean lies inside the sphere, by no more than the sagitta of its cell.
    assert.ok(dist <= r * 1.0001 && dist > r - out.cell, `vertex ${k} at ${dist} from the centre`);
    const dot = p.reduce((acc, x, a) => acc + x * out.normals[k * 3 + a], 0) / dist;
    assert.ok(dot > 0.9, `normal of vertex ${k} points ${dot} outward`);
  }
  for (let f = 0; f < out.triangles.length; f += 3) {
    const [a, b, d] = [0, 1, 2].map((k) => out.triangles[f + k] * 3);
    const P = (i) => [out.vertices[i], out.vertices[i + 1], out.vertices[i + 2]];
    const [pa, pb, pd] = [P(a), P(b), P(d)];
    const e1 = pb.map((x, i) => x - pa[i]), e2 = pd.map((x, i) => x - pa[i]);
    const nrm = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
    const centroid = [0, 1, 2].map((i) => (pa[i] + pb[i] + pd[i]) / 3 - c[i]);
    if (nrm.reduce((acc, x, i) => acc + x * centroid[i], 0) > 0) outward++;
  }
  assert.ok(outward / triangles > 0.99, `${outward} of ${triangles} triangles face outward`);
});

test('the two faces of a plate thinner than a cell are not merged into one', () => {
  const p = plate(150, 0.1, 0.001); // 90 000 triangles, 1 mm thick
  const out = simplifyForDisplay(p.pos, p.index, p.normals, 8000);
  assert.ok(out && out.cell > 0.001, 'cells bigger than the thickness');
  let up = 0, down = 0;
  for (let k = 2; k < out.normals.length; k += 3) {
    if (out.normals[k] > 0.99) up++;
    else if (out.normals[k] < -0.99) down++;
    else assert.fail(`a vertex normal of ${out.normals[k]} along z`);
  }
  assert.ok(up > 100 && down > 100 && Math.abs(up - down) < 0.1 * up, `${up} up, ${down} down`);
});

test('a deforming surface: clusters made at rest follow its vertices, as means', () => {
  const r = 0.05, c = [0.1, 0.9, 0];
  const s = sphere(60, 120, r, c); // 14 160 triangles
  const clusters = clusterSurface(s.pos, s.index, s.normals, 3000);
  assert.ok(clusters && clusters.triangles.length / 3 <= 3000 && clusters.triangles.length / 3 > 1000);
  assert.equal(clusters.clusterOf.length, s.pos.length / 3);
  assert.equal(clusters.members.reduce((a, b) => a + b, 0), s.pos.length / 3);
  const rest = clusterMeans(clusters, s.pos, new Float32Array(clusters.count * 3));
  // Stretched 1.5× along y and moved: a mean is carried the same way (the map is affine).
  const moved = s.pos.map((v, i) => (i % 3 === 1 ? 1.5 * v + 0.2 : v - 0.3));
  const out = clusterMeans(clusters, moved, new Float32Array(clusters.count * 3));
  for (let i = 0; i < out.length; i++) {
    const expected = i % 3 === 1 ? 1.5 * rest[i] + 0.2 : rest[i] - 0.3;
    assert.ok(Math.abs(out[i] - expected) < 1e-5, `value ${i}: ${out[i]} vs ${expected}`);
  }
});

function mockModelScene(options) {
  const { header, arrays } = parseMessage(toArrayBuffer(new MockScene({ muscles: 2 }).modelMessage()));
  return new ModelScene(header, arrays, options);
}

test('a model scene draws rigid meshes as sent unless given a budget', () => {
  const scene = mockModelScene();
  assert.equal(scene.rigidTriangles.sent, 36);
  assert.equal(scene.rigidTriangles.drawn, 36);
});

test('muscles simplified within a budget take the frames\' full vertex arrays', () => {
  const mock = new MockScene({ muscles: 2, rings: 48, segments: 64 });
  const { header, arrays } = parseMessage(toArrayBuffer(mock.modelMessage()));
  const full = new ModelScene(header, arrays);
  const scene = new ModelScene(header, arrays, { muscleTriangles: 1500 });
  assert.equal(scene.muscleTriangles.sent, full.muscleTriangles.sent);
  assert.equal(full.muscleTriangles.drawn, full.muscleTriangles.sent);
  assert.ok(scene.muscleTriangles.drawn <= 1500 && scene.muscleTriangles.drawn > 1000, `${scene.muscleTriangles.drawn}`);
  const state = new FrameState();
  const frame = parseMessage(toArrayBuffer(mock.frameMessage()));
  state.merge(frame.header, frame.arrays);
  assert.deepEqual(state.applyTo(scene), []);
  // Every drawn vertex is a mean of the frame's vertices: within the frame's bounds.
  for (const m of scene.muscles.values()) {
    const sent = state.meshes.get(m.name).vertices;
    const lo = [0, 1, 2].map((a) => Math.min(...sent.filter((_, i) => i % 3 === a)));
    const hi = [0, 1, 2].map((a) => Math.max(...sent.filter((_, i) => i % 3 === a)));
    const drawn = m.mesh.geometry.attributes.position.array;
    for (let i = 0; i < drawn.length; i++) assert.ok(drawn[i] >= lo[i % 3] - 1e-6 && drawn[i] <= hi[i % 3] + 1e-6);
  }
  assert.throws(() => scene.applyMuscleMesh([...scene.muscles.keys()][0], new Float32Array(30), 0), /vertices/);
});

test('markers before their names are known are drawn unnamed; named, their count is checked', () => {
  const { header, arrays } = parseMessage(toArrayBuffer(new MockScene().modelMessage()));
  const unnamed = new ModelScene({ ...header, markers: [] }, arrays);
  const n = 40, positions = new Float32Array(n * 3), valid = new Uint8Array(n).fill(1);
  valid[3] = 0;
  unnamed.applyMarkers(positions, valid);
  assert.equal(unnamed.markersShown, n - 1);
  assert.throws(() => unnamed.applyMarkers(new Float32Array(3 * n - 1), valid));
  const named = new ModelScene(header, arrays);
  assert.throws(() => named.applyMarkers(positions, valid), /for 8 names/);
});

test('the followed point is the rest centre carried by the root region', () => {
  const scene = mockModelScene();
  assert.equal(scene.anchorRegion, 'pelvis');
  assert.equal(scene.anchor, null);
  const c = scene.restCentre.clone();
  scene.applyPoses([{ name: 'femur_r', q: [1, 0, 0, 0], t: [5, 0, 0] },
    { name: 'pelvis', q: [Math.SQRT1_2, 0, 0, Math.SQRT1_2], t: [2, 0, 0.5] }]);
  // 90° about z: (x, y, z) → (−y, x, z).
  assert.ok(Math.abs(scene.anchor.x - (2 - c.y)) < 1e-9);
  assert.ok(Math.abs(scene.anchor.y - c.x) < 1e-9);
  assert.ok(Math.abs(scene.anchor.z - (c.z + 0.5)) < 1e-9);
});

test('a budget is shared among the meshes by their area', () => {
  assert.deepEqual(shareBudget(10000, [3, 1]), [7500, 2500]);
  assert.deepEqual(shareBudget(10000, [1000, 1]), [9990, 500], 'none below the floor');
  assert.deepEqual(shareBudget(0, [3, 1]), [0, 0]);
  const big = sphere(100, 200, 0.2), small = sphere(100, 200, 0.05); // 39 600 triangles each
  const [a, b] = [big, small].map((s) => surfaceArea(s.pos, s.index));
  assert.ok(Math.abs(a - 4 * Math.PI * 0.04) < 0.01 * a && Math.abs(a / b - 16) < 0.1);
  const shares = shareBudget(8000, [a, b]);
  const cells = [big, small].map((s, i) => clusterSurface(s.pos, s.index, s.normals, shares[i]).cell);
  assert.ok(Math.abs(cells[0] / cells[1] - 1) < 0.25, `cells ${cells} for shares ${shares}`);
});
