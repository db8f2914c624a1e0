// Benchmark of the viewer page in Debian's Chromium (software WebGL): render rate, frame
// messages received per second and the page's latency, sampled over a window once a model
// and frames are flowing. Prints the repo's bench JSON lines (bench/bus/check_json_lines.py).
//
//   node viewer_fps.mjs --url http://127.0.0.1:PORT/ --seconds 10 [--width 1280 --height 720]
//   node viewer_fps.mjs --mock [--rate 30 --muscles 4 --fibres 100 --rings 48 --segments 64]
//   --always: the page draws every animation frame (default: only when something changed)

import { options, launch, openPage, serveStatic, waitUntil, viewerState, sleep } from './lib.mjs';
import { routeMockBridge } from './mock_scene.mjs';

const median = (a) => {
  const s = a.filter(Number.isFinite).sort((x, y) => x - y);
  if (!s.length) return null;
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
};
const round = (v, d = 1) => (v == null ? null : Math.round(v * 10 ** d) / 10 ** d);

async function main() {
  const o = options({
    url: { type: 'string' }, seconds: { type: 'string', default: '10' }, timeout: { type: 'string', default: '60' },
    width: { type: 'string', default: '1280' }, height: { type: 'string', default: '720' },
    mock: { type: 'boolean', default: false }, www: { type: 'string' }, rate: { type: 'string', default: '30' },
    muscles: { type: 'string', default: '4' }, fibres: { type: 'string', default: '100' },
    rings: { type: 'string', default: '48' }, segments: { type: 'string', default: '64' },
    always: { type: 'boolean', default: false },
  });
  if (!o.url && !o.mock) throw new Error('give --url http://127.0.0.1:PORT/ (the bridge) or --mock');
  const seconds = Number(o.seconds), width = Number(o.width), height = Number(o.height);
  const server = o.url ? null : await serveStatic({ root: o.www || null });
  let url = o.url || server.url;
  // The page draws when something changed; --always makes it draw every animation frame, so
  // render_fps is what the machine can draw rather than what the data asks for.
  if (o.always) url += (url.includes('?') ? '&' : '?') + 'render=always';
  const browser = await launch({ width, height });
  let mock = null;
  try {
    const { page, errors } = await openPage(browser.context, url, {
      beforeGoto: o.mock ? async (p) => {
        // By default as big as the real data: 4 muscles of ~3000 vertices, 400 fibres in all.
        mock = await routeMockBridge(p, { rate: Number(o.rate), muscles: Number(o.muscles), fibres: Number(o.fibres),
          rings: Number(o.rings), segments: Number(o.segments) });
      } : null,
    });
    const deadline = Date.now() + Number(o.timeout) * 1000;
    await waitUntil(async () => {
      if (errors.length) throw new Error(`the page reported: ${errors.join(' | ')}`);
      const s = await viewerState(page);
      return s && s.modelsReceived >= 1 && s.framesReceived >= 2;
    }, 'a model and frames', deadline);
    await sleep(1200); // a full second in the page's fps and latency windows
    const first = await viewerState(page);
    const t0 = Date.now();
    const fps = [], latency = [];
    let last = first;
    while (Date.now() - t0 < seconds * 1000) {
      await sleep(250);
      last = await viewerState(page);
      fps.push(last.fps);
      latency.push(last.latencyMs);
    }
    const elapsed = (Date.now() - t0) / 1000;
    if (errors.length) throw new Error(`the page reported: ${errors.join(' | ')}`);
    const info = await page.evaluate(() => {
      const v = window.mskViewer;
      return { aa: v.antialias, sw: v.softwareGl, rigid: v.rigidTriangles, muscle: v.muscleTriangles, rate: v.rate,
        adaptive: v.rateAdaptive, scale: v.scale, renderInfo: v.renderInfo || null };
    });
    // Then, as it holds the page for a moment (after the window, and after reading the rate
    // the page ran with): the GL time of one frame drawn alone and waited for, without
    // compositing or frame data, which tells the drawing's share of the frame time.
    const drawMs = await page.evaluate(() => (window.mskViewer.measureDraw ? window.mskViewer.measureDraw(20) : null));
    // What the page ran with, so that runs are compared like with like: the message rate it
    // asked of the bridge at the end (adaptive: about what it drew; fixed: ?rate=N, 0
    // unlimited), and the canvas's pixels per display pixel (scale < 1: fewer pixels drawn
    // than shown, stretched; page option scale=).
    const common = { source: o.mock ? 'mock' : 'bridge', width, height, seconds: round(elapsed, 2),
      render: o.always ? 'always' : 'on_change', antialias: info.aa, software_gl: info.sw,
      rate_asked: info.rate ?? null, rate_mode: info.adaptive ? 'adaptive' : 'fixed', scale: info.scale ?? 1 };
    const line = (metric, value, unit, extra = {}) =>
      console.log(JSON.stringify({ bench: 'viewer', metric, value, unit, ...extra, ...common }));
    line('render_fps', round(median(fps)), 'fps', { stat: 'median', min: round(Math.min(...fps)) });
    line('frames_received_per_s', round((last.framesReceived - first.framesReceived) / elapsed), 'msg/s');
    line('page_latency_ms', round(median(latency), 2), 'ms', { stat: 'median' });
    if (drawMs != null) line('gl_frame_ms', round(drawMs, 1), 'ms', { stat: 'median' });
    line('muscles_shown', last.shown.muscles, 'count');
    line('fibres_shown', last.shown.fibres, 'count');
    // The meshes as drawn: fewer triangles than sent where the page simplifies them
    // (software WebGL; page options bones= and muscles=).
    line('rigid_triangles_drawn', info.rigid.drawn, 'count', { sent: info.rigid.sent });
    if (info.muscle) line('muscle_triangles_drawn', info.muscle.drawn, 'count', { sent: info.muscle.sent });
    // The last drawn frame, as three.js counts it (renderer.info.render).
    if (info.renderInfo) {
      line('draw_calls', info.renderInfo.calls, 'count', { triangles: info.renderInfo.triangles, lines: info.renderInfo.lines });
    }
  } finally {
    if (mock) mock.stop();
    await browser.close();
    if (server) await server.close();
  }
}

main().then(() => process.exit(0), (e) => { console.error(`FAIL: ${e.message}`); process.exit(1); });
