// Shared parts of the viewer's browser tests: command-line options, Debian's Chromium with
// software WebGL, a static file server over the page's files (for runs without the bridge),
// and opening the page with every page error and console error recorded.

import http from 'node:http';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import { chromium } from 'playwright-core';

export const WEB_DIR = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
export const CHROMIUM = process.env.MSK_CHROMIUM || '/usr/bin/chromium';

// No GPU here or in CI: WebGL runs on SwiftShader through ANGLE. --enable-unsafe-swiftshader
// is needed since Chromium stopped falling back to SwiftShader by itself.
export const CHROMIUM_ARGS = [
  '--headless', '--no-sandbox', '--no-first-run', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--disable-quic',
  '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist', '--disable-gpu-rasterization',
];

export function options(spec) {
  const { values } = parseArgs({ options: spec, strict: true, allowPositionals: false });
  return values;
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// Chromium is installed by apt while a session may already be running tests: wait a while
// for it rather than fail, and never fetch a browser of our own.
export async function waitForChromium(maxMs = 600000) {
  const t0 = Date.now();
  while (!fs.existsSync(CHROMIUM)) {
    if (Date.now() - t0 > maxMs) throw new Error(`${CHROMIUM} not found (apt-get install chromium)`);
    if (Date.now() - t0 < 1000) console.error(`waiting for ${CHROMIUM} to be installed…`);
    await sleep(2000);
  }
}

export async function launch({ width = 1280, height = 720 } = {}) {
  await waitForChromium();
  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'msk-viewer-chromium-'));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: CHROMIUM, headless: true, args: CHROMIUM_ARGS, viewport: { width, height },
  });
  const close = async () => {
    await context.close().catch(() => {});
    fs.rmSync(userDataDir, { recursive: true, force: true });
  };
  return { context, close };
}

const CONTENT_TYPES = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8', '.css': 'text/css; charset=utf-8',
  '.json': 'application/json', '.png': 'image/png', '.svg': 'image/svg+xml', '.map': 'application/json',
};

// Serves the page the way the bridge's web root lays it out: /three/… from
// node_modules/three (or, given a built www dir, everything from there). Loopback only.
export function serveStatic({ root = null, port = 0 } = {}) {
  const resolveFile = (urlPath) => {
    if (root) return path.join(root, urlPath);
    if (urlPath.startsWith('/three/')) return path.join(WEB_DIR, 'node_modules', urlPath);
    return path.join(WEB_DIR, urlPath);
  };
  const server = http.createServer((req, res) => {
    let urlPath = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    if (urlPath === '/') urlPath = '/index.html';
    const file = path.normalize(resolveFile(urlPath));
    const base = root ? path.resolve(root) : WEB_DIR;
    if (!file.startsWith(base) || urlPath.includes('..')) { res.writeHead(403).end(); return; }
    fs.readFile(file, (err, data) => {
      if (err) { res.writeHead(404, { 'Content-Type': 'text/plain' }).end('not found'); return; }
      res.writeHead(200, { 'Content-Type': CONTENT_TYPES[path.extname(file)] || 'application/octet-stream',
        'Cache-Control': 'no-cache' });
      res.end(data);
    });
  });
  return new Promise((resolve) => server.listen(port, '127.0.0.1', () => {
    resolve({ url: `http://127.0.0.1:${server.address().port}/`, close: () => new Promise((r) => server.close(r)) });
  }));
}

// Opens the page, recording what would make it fail: uncaught errors, console errors, and
// failed or refused requests (a missing script shows up here first).
export async function openPage(context, url, { beforeGoto } = {}) {
  const page = context.pages()[0] || (await context.newPage());
  const errors = [];
  page.on('pageerror', (e) => errors.push(`page error: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(`console error: ${m.text()}`); });
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()} (${r.failure()?.errorText})`));
  page.on('response', (r) => { if (r.status() >= 400) errors.push(`HTTP ${r.status()} for ${r.url()}`); });
  if (beforeGoto) await beforeGoto(page);
  const response = await page.goto(url, { waitUntil: 'load' });
  if (!response || !response.ok()) errors.push(`GET ${url}: HTTP ${response ? response.status() : 'no response'}`);
  return { page, errors };
}

// Polls fn (in Node) until it returns a truthy value; throws with `what` on timeout.
export async function waitUntil(fn, what, deadlineMs) {
  for (;;) {
    const v = await fn();
    if (v) return v;
    if (Date.now() > deadlineMs) throw new Error(`timed out waiting for ${what}`);
    await sleep(100);
  }
}

export const viewerState = (page) => page.evaluate(() => {
  const v = window.mskViewer;
  if (!v) return null;
  return { framesReceived: v.framesReceived, modelsReceived: v.modelsReceived, fps: v.fps, latencyMs: v.latencyMs,
    muscleColours: v.muscleColours, frame: v.lastFrame ? v.lastFrame.frame : null, shown: v.shown,
    problems: v.problems, problemTexts: v.problemTexts, staleFrames: v.staleFrames, connected: v.connected, lastFrame: v.lastFrame && { revision: v.lastFrame.revision } };
});
