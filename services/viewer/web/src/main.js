// Entry point of the page: wires the socket, the scene, the plot and the panel together, and
// runs the one render loop. window.mskViewer is the hook the browser tests read.

import { parseMessage, nowEpochMs } from './protocol.js';
import { Connection, defaultSocketUrl } from './connection.js';
import { Viewport } from './scene.js';
import { ModelScene } from './model.js';
import { FrameState } from './state.js';
import { SeriesStore, TimePlot } from './plot.js';
import { Ui } from './ui.js';
import { AdaptiveRate } from './rate.js';
import { pageOptions, settle } from './options.js';

const PLOT_WINDOW_MS = 10000;
const UI_PERIOD_MS = 100; // the readout and plot need not be redrawn at the render rate
const RAD_TO_DEG = 180 / Math.PI;
const HIP_COLOURS = ['#ff6b6b', '#ffd166', '#06d6a0', '#4cc9f0', '#b388ff', '#ff9f1c'];
const FIBRE_COLOURS = { min: '#5aa9ff', mean: '#f2f2f2', max: '#ff6b6b' };

// Page options (query string): see options.js.
const options = pageOptions(window.location.search);
const rate = new AdaptiveRate(options.rate);
const { renderAlways } = options;
const viewport = new Viewport(document.getElementById('viewport'), { antialias: options.antialias });
viewport.setFollowing(options.follow);
const settled = settle(options, viewport.software);
viewport.setScale(settled.scale);
const plot = new TimePlot(document.getElementById('plot'), PLOT_WINDOW_MS);
const series = new SeriesStore(PLOT_WINDOW_MS + 2000);
const state = new FrameState();

let modelScene = null;
let model = null;
let selected = '';
let colourMode = 'muscle';
const layerVisible = {};
let paused = false;
let firstStampMs = null;
let skippedTotal = 0;
const hipJoints = new Map(); // hip joint name → coordinate count, as the frames carry them
const renderTimes = []; // performance.now() of each rendered frame, last second
const latencies = []; // [performance.now() at receipt, latency ms], last second
const problems = new Map(); // problem text → count; shown, and kept for the tests

const viewer = {
  framesReceived: 0,
  modelsReceived: 0,
  fps: 0,
  latencyMs: null,
  muscleColours: {},
  lastFrame: null,
  connected: false,
  paused: false,
  problems: 0,
  problemTexts: {},
  staleFrames: 0,
  shown: { muscles: 0, fibres: 0, markers: 0 },
  // Triangles of the bones (and other rigid meshes) and of the muscles: sent, drawn.
  rigidTriangles: { sent: 0, drawn: 0 },
  muscleTriangles: { sent: 0, drawn: 0 },
  budget: { bones: settled.boneTriangles, muscles: settled.muscleTriangles }, // per mesh; 0: as sent
  scale: settled.scale, // the canvas's pixels per display pixel (page option scale=)
  antialias: viewport.antialias,
  softwareGl: viewport.software,
  renderAlways,
  rate: rate.rate, // frame messages a second asked of the bridge (0: unlimited)
  rateAdaptive: rate.adaptive,
  rateChanges: 0,
  renderInfo: null, // the last drawn frame as three.js counts it: {calls, triangles, lines, points}
};
window.mskViewer = viewer;
// For the benchmark: the GL time of one frame, drawn n times back to back (scene.js).
viewer.measureDraw = (n) => viewport.measureDraw(n);

function problem(text) {
  problems.set(text, (problems.get(text) || 0) + 1);
  viewer.problems++;
  viewer.problemTexts[text] = problems.get(text);
  // Logged as a warning, once per kind: the tests fail on console errors, and a bad item in
  // every frame should not flood the console.
  if (problems.get(text) === 1) console.warn(`msk-viewer: ${text}`);
  ui.setProblem(`${text}${problems.size > 1 ? ` (+${problems.size - 1} other kinds)` : ''}`);
}

const ui = new Ui({
  onPause(p) {
    paused = p;
    viewer.paused = p;
    connection.send(p ? 'pause' : 'resume');
  },
  onSelect(name) {
    selected = name;
    if (modelScene) modelScene.setSelected(name);
    viewport.needsRender = true;
  },
  onColourMode(mode) {
    colourMode = mode;
    if (modelScene) modelScene.setColourMode(mode);
    viewport.needsRender = true;
  },
  onFollow(on) {
    viewport.setFollowing(on);
  },
  onLayer(layer, visible) {
    layerVisible[layer] = visible;
    if (modelScene) modelScene.setLayerVisible(layer, visible);
    viewport.needsRender = true;
  },
});

function onModel(header, arrays) {
  let next;
  try {
    next = new ModelScene(header, arrays,
      { boneTriangles: settled.boneTriangles, muscleTriangles: settled.muscleTriangles });
  } catch (e) {
    problem(`model rejected: ${e.message}`);
    return;
  }
  // The same model again (a reconnect, or new marker names) keeps the frame state; another
  // revision or subject starts afresh. The camera is framed again only when the model's
  // extent changed, so a new revision of the same subject leaves the user's view alone.
  const same = model && model.subject === header.subject && model.revision === header.revision;
  const reframe = !modelScene || model.subject !== header.subject || !similarBounds(modelScene.bounds, next.bounds);
  if (modelScene) modelScene.dispose();
  modelScene = next;
  model = header;
  viewer.modelsReceived++;
  viewer.rigidTriangles = { ...next.rigidTriangles };
  viewer.muscleTriangles = { ...next.muscleTriangles };
  viewer.muscleColours = Object.fromEntries([...next.muscles.values()].map((m) => [m.name, m.colour]));
  selected = ui.setModel(header, viewer.muscleColours, selected);
  next.setSelected(selected);
  next.setColourMode(colourMode);
  for (const [layer, visible] of Object.entries(layerVisible)) next.setLayerVisible(layer, visible);
  viewport.setContent(next.root);
  if (same) {
    state.markAllDirty();
  } else {
    state.reset();
    series.clear();
    hipJoints.clear();
    firstStampMs = null;
  }
  if (reframe) viewport.frame(next.bounds);
}

// Within 2 cm or 10 % of the size at every face of the box.
function similarBounds(a, b) {
  const tol = Math.max(0.02, 0.1 * a.min.distanceTo(a.max));
  return a.min.distanceTo(b.min) < tol && a.max.distanceTo(b.max) < tol;
}

function recordSeries(resolved) {
  for (const f of resolved.fibres) {
    if (!f.lengths.length) continue;
    let lo = Infinity, hi = -Infinity, sum = 0;
    for (const l of f.lengths) { if (l < lo) lo = l; if (l > hi) hi = l; sum += l; }
    series.push(`fibre:${f.muscle}:min`, f.stamp, lo * 1000);
    series.push(`fibre:${f.muscle}:mean`, f.stamp, (sum / f.lengths.length) * 1000);
    series.push(`fibre:${f.muscle}:max`, f.stamp, hi * 1000);
  }
  if (resolved.joints) {
    for (const j of resolved.joints.joints) {
      if (typeof j.name !== 'string' || !j.name.startsWith('hip') || !Array.isArray(j.coordinates)) continue;
      hipJoints.set(j.name, Math.max(hipJoints.get(j.name) || 0, j.coordinates.length));
      j.coordinates.forEach((v, i) => series.push(`joint:${j.name}:${i}`, resolved.joints.stamp, v * RAD_TO_DEG));
    }
  }
}

function onFrame(header, arrays, receivedMs) {
  // Frames already in flight when pause was sent, and frames of a model this page has not
  // got (yet), are dropped: the bridge re-sends every item on resume and after a model.
  if (paused) return;
  // Not a fault: frames of the old revision still in flight when a new model came.
  if (!model || header.revision !== model.revision) {
    viewer.staleFrames++;
    return;
  }
  let resolved;
  try {
    resolved = state.merge(header, arrays);
  } catch (e) {
    problem(`frame ${header.frame} rejected: ${e.message}`);
    return;
  }
  viewer.framesReceived++;
  viewer.lastFrame = header;
  skippedTotal += Number(header.skipped) || 0;
  if (Number.isFinite(header.source_stamp_ms)) {
    if (firstStampMs === null) firstStampMs = header.source_stamp_ms;
    latencies.push([performance.now(), receivedMs - header.source_stamp_ms]);
  }
  recordSeries(resolved);
}

const connection = new Connection(defaultSocketUrl(window.location), {
  onOpen() {
    viewer.connected = true;
    ui.setStatus('connected');
    connection.send(`rate ${rate.rate}`);
    // A new connection streams until told otherwise: a paused page says so again.
    if (paused) connection.send('pause');
  },
  onClose(retryMs) {
    viewer.connected = false;
    ui.setStatus('disconnected', `retrying in ${(retryMs / 1000).toFixed(1)} s`);
  },
  onMessage(data, receivedMs) {
    if (typeof data === 'string') {
      problem('text message from the bridge (the protocol has only binary ones)');
      return;
    }
    let msg;
    try {
      msg = parseMessage(data);
    } catch (e) {
      problem(`bad message: ${e.message}`);
      return;
    }
    if (msg.header.type === 'model') onModel(msg.header, msg.arrays);
    else if (msg.header.type === 'frame') onFrame(msg.header, msg.arrays, receivedMs);
    else problem(`unknown message type ${JSON.stringify(msg.header.type)}`);
  },
}, nowEpochMs);

function median(values) {
  if (!values.length) return null;
  const s = values.slice().sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
}

function plotPanels() {
  const fibre = ['min', 'mean', 'max'].map((k) => ({ label: k, colour: FIBRE_COLOURS[k],
    data: series.get(`fibre:${selected}:${k}`) }));
  // The hip joints the frames carry, named by the model's coordinate names where it has them.
  const hips = [];
  const modelJoints = new Map(((model && model.joints) || []).map((j) => [j.name, j.coordinates || []]));
  for (const [name, count] of hipJoints) {
    for (let i = 0; i < count; i++) {
      hips.push({ label: modelJoints.get(name)?.[i] || `${name}[${i}]`,
        colour: HIP_COLOURS[hips.length % HIP_COLOURS.length], data: series.get(`joint:${name}:${i}`) });
    }
  }
  return [
    { title: `fibre length${selected ? ` · ${selected}` : ''}`, unit: 'mm', lines: fibre },
    { title: 'hip angles', unit: '°', lines: hips },
  ];
}

let lastUi = -Infinity;
function updatePanel(now) {
  while (latencies.length && latencies[0][0] < now - 1000) latencies.shift();
  viewer.latencyMs = median(latencies.map((l) => l[1]));
  viewer.shown = modelScene
    ? { muscles: modelScene.musclesShown(), fibres: modelScene.fibresShown, markers: modelScene.markersShown }
    : { muscles: 0, fibres: 0, markers: 0 };
  const last = viewer.lastFrame;
  const mesh = state.meshes.get(selected);
  ui.setReadout({ frame: last ? last.frame : null, stampMs: last ? last.source_stamp_ms : null, firstStampMs,
    fps: viewer.fps, latencyMs: viewer.latencyMs, skipped: skippedTotal,
    volumeError: mesh ? mesh.volumeError : NaN, penetrating: mesh ? mesh.penetrating : NaN });
  plot.draw(plotPanels(), Number.isFinite(series.newestMs) ? series.newestMs : nowEpochMs());
}

function loop(now) {
  requestAnimationFrame(loop);
  if (modelScene && state.dirty.size) {
    for (const p of state.applyTo(modelScene)) problem(p);
    viewport.needsRender = true;
  }
  if (modelScene) viewport.follow(modelScene.anchor);
  if (viewport.render(renderAlways)) {
    renderTimes.push(now);
    const r = viewport.renderer.info.render;
    viewer.renderInfo = { calls: r.calls, triangles: r.triangles, lines: r.lines, points: r.points };
  }
  while (renderTimes.length && renderTimes[0] < now - 1000) renderTimes.shift();
  viewer.fps = renderTimes.length;
  // Once a second: ask the bridge for about as many messages as were drawn (rate.js).
  const next = rate.tick(now, renderTimes.length, viewer.framesReceived);
  if (next !== null) {
    viewer.rate = next;
    viewer.rateChanges = rate.changes;
    connection.send(`rate ${next}`);
  }
  if (now - lastUi >= UI_PERIOD_MS) {
    lastUi = now;
    updatePanel(now);
  }
}

ui.setFollowing(options.follow);
ui.setStatus('connecting');
connection.open();
requestAnimationFrame(loop);
