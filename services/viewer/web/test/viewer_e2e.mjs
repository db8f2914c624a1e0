// End-to-end browser test of the viewer page: Debian's Chromium (software WebGL) opens the
// page from the bridge and checks that it loads cleanly, gets a model and frames, shows a
// latency, and draws the muscles in their colours. Exit 0 on success, 1 with a reason.
//
//   node viewer_e2e.mjs --url http://127.0.0.1:PORT/ [--screenshot out.png] [--timeout 60]
//   node viewer_e2e.mjs --mock [--www DIR] [...]   no bridge: the page's files are served here
//                                                 and /ws is played by mock_scene.mjs
//                                                 (--zup: a Z-up model; --muscles N: 1…8;
//                                                 --walk M: metres walked per 2 s loop, 0: none)

import fs from 'node:fs';
import { PNG } from 'pngjs';
import { options, launch, openPage, serveStatic, waitUntil, viewerState, sleep } from './lib.mjs';
import { routeMockBridge } from './mock_scene.mjs';

const MIN_MUSCLE_PIXELS = 200;
const HUE_TOLERANCE = 12; // degrees
const MIN_SATURATION = 0.35;
const MIN_VALUE = 0.15;

function hsv(r, g, b) {
  const max = Math.max(r, g, b), min = Math.min(r, g, b), d = max - min;
  let h = 0;
  if (d > 0) {
    if (max === r) h = ((g - b) / d) % 6;
    else if (max === g) h = (b - r) / d + 2;
    else h = (r - g) / d + 4;
    h *= 60;
    if (h < 0) h += 360;
  }
  return [h, max ? d / max : 0, max / 255];
}

// Pixels whose hue is within the tolerance of a muscle's colour (the nearest one), and that
// are saturated and bright enough not to be shading, background, bone or grid.
function countMusclePixels(pngBuffer, colours) {
  const png = PNG.sync.read(pngBuffer);
  const targets = Object.entries(colours).map(([name, hex]) => {
    const n = parseInt(hex.slice(1), 16);
    return [name, hsv((n >> 16) & 255, (n >> 8) & 255, n & 255)[0]];
  });
  const counts = Object.fromEntries(targets.map(([name]) => [name, 0]));
  const d = png.data;
  for (let i = 0; i < d.length; i += 4) {
    const [h, s, v] = hsv(d[i], d[i + 1], d[i + 2]);
    if (s < MIN_SATURATION || v < MIN_VALUE) continue;
    let best = null, bestDist = HUE_TOLERANCE;
    for (const [name, th] of targets) {
      const dist = Math.min(Math.abs(h - th), 360 - Math.abs(h - th));
      if (dist <= bestDist) { best = name; bestDist = dist; }
    }
    if (best) counts[best]++;
  }
  return { counts, width: png.width, height: png.height };
}

// With the mock playing the bridge the test can also drive it: pause and resume (the
// commands reach the bridge, frames stop and start again), a bridge restart with a new model
// revision (the page says disconnected, reconnects and replaces its scene), and the controls.
async function mockOnlyChecks(page, mock, step, summary) {
  const frames = async () => (await viewerState(page)).framesReceived;
  await page.click('#pause');
  await step('the pause command to reach the bridge', () => mock.stats.commands.includes('pause'));
  await sleep(300); // frames already in flight
  const pausedAt = await frames();
  await sleep(700);
  if ((await frames()) !== pausedAt) throw new Error('frames still applied while paused');
  await page.click('#pause');
  await step('the resume command and frames again', async () =>
    mock.stats.commands.includes('resume') && (await frames()) > pausedAt);

  const models = (await viewerState(page)).modelsReceived;
  mock.set({ revision: 2, muscles: 3 });
  await mock.disconnect();
  await step('#status to say disconnected', async () => (await page.textContent('#status')).startsWith('disconnected'));
  await step('a reconnect with the model of revision 2', async () => {
    const s = await viewerState(page);
    return s.connected && s.modelsReceived > models && Object.keys(s.muscleColours).length === 3;
  });
  await step('#status to say connected', async () => (await page.textContent('#status')).startsWith('connected'));
  const options = await page.$$eval('#muscle option', (os) => os.map((o) => o.value));
  if (options.length !== 3) throw new Error(`the muscle list has ${options.length} entries after the new model, not 3`);
  await page.selectOption('#muscle', options[2]);
  await page.selectOption('#colour-mode', 'volume');
  for (const layer of ['fibres', 'markers']) await page.click(`#layer-${layer}`);
  await sleep(500);
  await page.selectOption('#colour-mode', 'muscle');
  for (const layer of ['fibres', 'markers']) await page.click(`#layer-${layer}`);
  const s = await viewerState(page);
  summary.after_restart = { models: s.modelsReceived, revision: s.lastFrame?.revision ?? null, muscles: s.shown.muscles };
  if (s.shown.muscles !== 3) throw new Error(`${s.shown.muscles} muscles shown after the new model, not 3`);
}

async function main() {
  const o = options({
    url: { type: 'string' }, screenshot: { type: 'string' }, timeout: { type: 'string', default: '60' },
    mock: { type: 'boolean', default: false }, www: { type: 'string' }, rate: { type: 'string', default: '30' },
    width: { type: 'string', default: '1280' }, height: { type: 'string', default: '720' },
    zup: { type: 'boolean', default: false }, muscles: { type: 'string', default: '2' },
    walk: { type: 'string', default: '2.4' },
  });
  if (!o.url && !o.mock) throw new Error('give --url http://127.0.0.1:PORT/ (the bridge) or --mock');
  const deadline = Date.now() + Number(o.timeout) * 1000;
  const summary = { ok: false, url: o.url || null, mock: o.mock };
  const server = o.url ? null : await serveStatic({ root: o.www || null });
  const url = o.url || server.url;
  summary.url = url;
  const browser = await launch({ width: Number(o.width), height: Number(o.height) });
  let mock = null;
  const finish = async (code, reason) => {
    if (mock) { mock.stop(); summary.mock_stats = { ...mock.stats, commands: mock.stats.commands.length }; }
    await browser.close();
    if (server) await server.close();
    if (reason) summary.reason = reason;
    summary.ok = code === 0;
    console.log(JSON.stringify(summary));
    if (reason) console.error(`FAIL: ${reason}`);
    else console.error('PASS: the viewer page loaded, got a model and frames, and drew the muscles');
    process.exit(code);
  };
  try {
    const { page, errors } = await openPage(browser.context, url, {
      beforeGoto: o.mock ? async (p) => { mock = await routeMockBridge(p, { rate: Number(o.rate), zUp: o.zup, muscles: Number(o.muscles),
        walk: Number(o.walk) }); } : null,
    });
    const noErrors = () => { if (errors.length) throw new Error(`the page reported: ${errors.join(' | ')}`); };
    const step = async (what, fn) => waitUntil(async () => { noErrors(); return fn(); }, what, deadline);

    await step('window.mskViewer', () => viewerState(page));
    await step('a model message (window.mskViewer.modelsReceived ≥ 1)',
      async () => (await viewerState(page)).modelsReceived >= 1);
    await step('frame messages (window.mskViewer.framesReceived ≥ 2)',
      async () => (await viewerState(page)).framesReceived >= 2);
    const seen = new Set();
    await step('#frame to show two different frame indices', async () => {
      const text = (await page.textContent('#frame')).trim();
      if (/^-?\d+$/.test(text)) seen.add(Number(text));
      return seen.size >= 2;
    });
    summary.frame_values = [...seen].slice(0, 2);
    const latencyText = await step('#latency to show a number', async () => {
      const text = (await page.textContent('#latency')).trim();
      return text !== '' && Number.isFinite(Number(text)) ? text : null;
    });
    summary.latency_ms = Number(latencyText);
    if (!(summary.latency_ms >= 0)) throw new Error(`#latency is ${latencyText}, not a number ≥ 0`);

    // Let the fps window fill and the camera's damping settle before looking at the picture.
    await sleep(1500);
    noErrors();
    const state = await viewerState(page);
    // What the page refused (a malformed message, an item that does not fit the model) is only
    // a console warning there, so that a live page keeps going; here it fails the test.
    if (state.problems) throw new Error(`the page refused input: ${JSON.stringify(state.problemTexts)}`);
    Object.assign(summary, { frames: state.framesReceived, models: state.modelsReceived, fps: state.fps,
      latency_median_ms: state.latencyMs, shown: state.shown, page_problems: state.problems });
    const colours = state.muscleColours || {};
    if (!Object.keys(colours).length) throw new Error('the model has no muscles (window.mskViewer.muscleColours is empty)');
    const shot = await page.locator('#view').screenshot();
    const { counts, width, height } = countMusclePixels(shot, colours);
    summary.canvas = `${width}x${height}`;
    summary.pixels = counts;
    if (o.screenshot) {
      await page.screenshot({ path: o.screenshot });
      fs.writeFileSync(o.screenshot.replace(/\.png$/, '') + '.canvas.png', shot);
    }
    const best = Math.max(...Object.values(counts));
    if (best < MIN_MUSCLE_PIXELS) {
      throw new Error(`no muscle colour covers ${MIN_MUSCLE_PIXELS} pixels of the canvas (${JSON.stringify(counts)})`);
    }
    if (mock) await mockOnlyChecks(page, mock, step, summary);
    noErrors();
    const after = await viewerState(page);
    if (after.problems) throw new Error(`the page refused input: ${JSON.stringify(after.problemTexts)}`);
    await finish(0);
  } catch (e) {
    await finish(1, e.message.split('\n')[0]);
  }
}

main().catch((e) => { console.error(`FAIL: ${e.stack || e.message}`); process.exit(1); });
