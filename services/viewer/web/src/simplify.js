// Lighter copies of surfaces for drawing on software WebGL, by vertex clustering, and vertex
// normals on typed arrays. No three.js here: plain typed arrays in and out, so the Node tests
// can import it too.
//
// SwiftShader's time goes per triangle (about 0.3–0.4 µs each on two cores, whatever its
// size), and the LHDL meshes have far more triangles than pixels: the pelvis has 270 000 on
// some 40 000 pixels of the view. Rigid meshes are simplified once (simplifyForDisplay);
// muscle surfaces deform every frame, so their clusters are made once from the rest shape
// (clusterSurface) and each frame's vertices are averaged into them (clusterMeans).

// Budgets on software WebGL, in triangles for all the rigid meshes and for all the muscles,
// shared among the meshes by their surface area, so the cells are about the same size in
// all (shareBudget; main.js decides; page options bones=, muscles=). On the LHDL hip (395 000
// triangles) the scene is then ~30 000: bones drawn from cells of ~8 mm, muscles of ~6 mm,
// hardly told apart from the full meshes at the usual zoom, where a cell is a few pixels.
export const BONE_TRIANGLES = 20000;
export const MUSCLE_TRIANGLES = 10000;
const MIN_SHARE = 500; // no mesh is cut below this, however small

// Area-weighted vertex normals straight on the typed arrays: three's computeVertexNormals
// goes through Vector3 objects and costs several times more per frame.
export function computeNormals(pos, index, normals) {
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

// Direction class of a normal: its largest component and that component's sign (0 … 5).
function normalClass(nx, ny, nz) {
  const ax = Math.abs(nx), ay = Math.abs(ny), az = Math.abs(nz);
  if (ax >= ay && ax >= az) return nx >= 0 ? 0 : 1;
  if (ay >= az) return ny >= 0 ? 2 : 3;
  return nz >= 0 ? 4 : 5;
}

// One vertex-clustering pass: vertices in the same cube of side `cell` whose normals fall in
// the same direction class merge into one; triangles that lose a corner that way are
// dropped, and so are repeats of a triangle. The direction classes keep the two faces of a
// thin plate (an iliac wing, a cortex a few mm thick, a flat muscle) apart, so they are not
// merged into one sheet with cancelling normals.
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

export function surfaceArea(pos, index) {
  let area = 0;
  for (let i = 0; i < index.length; i += 3) {
    const a = index[i] * 3, b = index[i + 1] * 3, c = index[i + 2] * 3;
    const e1x = pos[b] - pos[a], e1y = pos[b + 1] - pos[a + 1], e1z = pos[b + 2] - pos[a + 2];
    const e2x = pos[c] - pos[a], e2y = pos[c + 1] - pos[a + 1], e2z = pos[c + 2] - pos[a + 2];
    area += 0.5 * Math.hypot(e1y * e2z - e1z * e2y, e1z * e2x - e1x * e2z, e1x * e2y - e1y * e2x);
  }
  return area;
}

// `total` triangles shared among surfaces of the given areas, in proportion (each at least
// MIN_SHARE); 0 (no budget) gives 0 to each.
export function shareBudget(total, areas) {
  const sum = areas.reduce((a, b) => a + (b > 0 ? b : 0), 0);
  return areas.map((a) => (total > 0 ? Math.max(MIN_SHARE, Math.round((total * (a > 0 ? a : 0)) / (sum || 1))) : 0));
}

// The clusters of a surface drawn with at most about `maxTriangles` triangles, or null if it
// has no more than that already: {clusterOf (vertex → cluster), count, members (vertices per
// cluster), triangles (over the clusters), cell (metres)}. The cell size starts from the
// surface's area (a triangulated surface has about two triangles per vertex) and grows until
// the result fits.
export function clusterSurface(pos, index, normals, maxTriangles) {
  if (index.length / 3 <= maxTriangles || pos.length < 9) return null;
  const area = surfaceArea(pos, index);
  if (!(area > 0)) return null;
  const min = [Infinity, Infinity, Infinity];
  for (let i = 0; i < pos.length; i += 3) {
    for (let a = 0; a < 3; a++) if (pos[i + a] < min[a]) min[a] = pos[i + a];
  }
  let cell = Math.sqrt((2 * area) / maxTriangles);
  let result = null;
  for (let attempt = 0; attempt < 6; attempt++) {
    result = clusterOnce(pos, index, normals, min, cell);
    const triangles = result.index.length / 3;
    if (triangles <= maxTriangles) break;
    cell *= Math.sqrt(triangles / maxTriangles) * 1.05;
  }
  const members = new Uint32Array(result.count);
  for (let v = 0; v < result.clusterOf.length; v++) members[result.clusterOf[v]]++;
  return { clusterOf: result.clusterOf, count: result.count, members, triangles: result.index.slice(), cell };
}

// out[c] = the mean of the vertices of cluster c in `pos` (x y z each), for every cluster.
export function clusterMeans(clusters, pos, out) {
  const { clusterOf, members } = clusters;
  out.fill(0);
  for (let v = 0, i = 0; v < clusterOf.length; v++, i += 3) {
    const c = clusterOf[v] * 3;
    out[c] += pos[i]; out[c + 1] += pos[i + 1]; out[c + 2] += pos[i + 2];
  }
  for (let c = 0, i = 0; c < members.length; c++, i += 3) {
    const w = 1 / members[c];
    out[i] *= w; out[i + 1] *= w; out[i + 2] *= w;
  }
  return out;
}

// A lighter copy of a rigid surface for drawing, of at most about `maxTriangles` triangles,
// or null if it has no more than that already: {vertices, normals (the mean of each
// cluster's), triangles, cell}.
export function simplifyForDisplay(pos, index, normals, maxTriangles = BONE_TRIANGLES) {
  const clusters = clusterSurface(pos, index, normals, maxTriangles);
  if (!clusters) return null;
  const sum = new Float64Array(clusters.count * 3), nsum = new Float64Array(clusters.count * 3);
  clusterMeans(clusters, pos, sum);
  clusterMeans(clusters, normals, nsum);
  const outNormals = new Float32Array(clusters.count * 3);
  for (let i = 0; i < nsum.length; i += 3) {
    const l = Math.hypot(nsum[i], nsum[i + 1], nsum[i + 2]) || 1;
    outNormals[i] = nsum[i] / l; outNormals[i + 1] = nsum[i + 1] / l; outNormals[i + 2] = nsum[i + 2] / l;
  }
  return { vertices: new Float32Array(sum), normals: outNormals, triangles: clusters.triangles, cell: clusters.cell };
}
