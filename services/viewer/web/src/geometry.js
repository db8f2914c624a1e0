// three.js geometries of the model's meshes: checked against their arrays, and drawn as sent
// or simplified (simplify.js) within a budget of triangles.

import * as THREE from 'three';
import { computeNormals, clusterSurface, clusterMeans, simplifyForDisplay } from './simplify.js';

export function checkedVertices(arrays, ref, what) {
  const v = arrays(ref, 'f32');
  if (v.length % 3 !== 0) throw new Error(`${what}: ${v.length} vertex values is not a multiple of 3`);
  return v;
}

export function checkedTriangles(arrays, ref, vertexCount, what) {
  const t = arrays(ref, 'u32');
  if (t.length % 3 !== 0) throw new Error(`${what}: ${t.length} triangle indices is not a multiple of 3`);
  for (let i = 0; i < t.length; i++) {
    if (t[i] >= vertexCount) throw new Error(`${what}: triangle index ${t[i]} ≥ vertex count ${vertexCount}`);
  }
  return t;
}

// The geometry a rigid (non-muscle) mesh is drawn with: as sent, or simplified when it has
// more than `maxTriangles` triangles (0: never). Returns {geometry, sentTriangles, drawnTriangles}.
export function rigidGeometry(vertices, triangles, maxTriangles) {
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

// The geometry a muscle surface is drawn with, its buffers written every frame: as sent, or
// simplified when it has more than `maxTriangles` triangles (0: never), its vertices then
// the means of clusters made once from the rest shape (simplify.js). Returns {geometry,
// clusters (null: drawn as sent)}.
export function muscleGeometry(vertices, triangles, maxTriangles) {
  const full = surfaceGeometry(vertices, triangles, true);
  const clusters = maxTriangles > 0
    ? clusterSurface(full.attributes.position.array, full.index.array, full.attributes.normal.array, maxTriangles)
    : null;
  if (!clusters) return { geometry: full, clusters: null };
  full.dispose();
  const g = new THREE.BufferGeometry();
  const pos = new THREE.BufferAttribute(clusterMeans(clusters, vertices, new Float32Array(clusters.count * 3)), 3);
  const nrm = new THREE.BufferAttribute(new Float32Array(clusters.count * 3), 3);
  pos.setUsage(THREE.DynamicDrawUsage);
  nrm.setUsage(THREE.DynamicDrawUsage);
  g.setAttribute('position', pos);
  g.setAttribute('normal', nrm);
  g.setIndex(new THREE.BufferAttribute(clusters.triangles, 1));
  computeNormals(pos.array, clusters.triangles, nrm.array);
  return { geometry: g, clusters };
}
