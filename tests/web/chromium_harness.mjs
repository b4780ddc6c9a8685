// What the browser tests share (view_chromium_test.mjs, study_report_chromium_test.mjs): Debian's
// chromium through playwright-core, headless with software WebGL (SwiftShader: there is no GPU),
// the networking flags that keep a closed network quiet, pages opened with every page error,
// console error and request beyond the file itself recorded, and the probe that reads the canvas
// at each joint's projected screen position.
import { createRequire } from 'node:module';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

// Counts failed checks; each check prints one "ok" or "FAIL" line.
export class Checks {
  constructor() {
    this.failures = 0;
    this.started = Date.now();
  }
  check(ok, what, detail) {
    console.log((ok ? 'ok   ' : 'FAIL ') + what + (detail === undefined ? '' : ': ' + detail));
    if (!ok) this.failures += 1;
  }
  // Prints the verdict and exits 1 when any check failed.
  finish() {
    console.log((this.failures ? this.failures + ' check(s) failed' : 'all checks passed') + ' in ' +
                ((Date.now() - this.started) / 1000).toFixed(1) + ' s');
    process.exit(this.failures ? 1 : 0);
  }
}

export const hexToRgb = (hex) => [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16));
export const close = (a, b, tolerance) => a.every((v, i) => Math.abs(v - b[i]) <= tolerance);

// A fresh profile and a persistent context of the given viewport; `body(context)` runs in it and
// the browser and profile are gone afterwards, whatever happened.
export async function withChromium(modulesDir, viewport, body) {
  const { chromium } = createRequire(path.join(path.resolve(modulesDir), 'node_modules') + '/')('playwright-core');
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'mdvae-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.MDVAE_CHROMIUM || '/usr/bin/chromium',
    headless: true,
    viewport,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
           '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update',
           '--disable-sync'],
  });
  try {
    await body(context);
  } finally {
    await context.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
}

// Opens `file` in a fresh page and waits for the viewer; returns {page, problems}: page errors,
// console errors and any request that is not the file itself. Throws when the viewer does not
// start (a script error on the way is named).
export async function openViewerPage(context, file, startTimeoutMs = 15000) {
  const page = await context.newPage();
  const problems = [];
  page.on('pageerror', (e) => problems.push('page error: ' + e.message));
  page.on('console', (m) => { if (m.type() === 'error') problems.push('console error: ' + m.text()); });
  const url = 'file://' + path.resolve(file);
  await page.route('**/*', (route) => {
    if (route.request().url() === url) return route.continue();
    problems.push('request: ' + route.request().url());
    return route.abort();
  });
  await page.goto(url);
  try {
    await page.waitForFunction(() => window.mdvaeViewer !== undefined, null, { timeout: startTimeoutMs });
  } catch (e) {
    throw new Error(file + ': the viewer did not start (' + (problems.join(' | ') || e.message) + ')');
  }
  return { page, problems };
}

// The canvas's RGB at each joint's projected screen position (device pixels of the drawing
// buffer; the renderer keeps it, preserveDrawingBuffer).
export async function jointPixels(page) {
  return page.evaluate(() => {
    const viewer = window.mdvaeViewer;
    viewer.render();
    const canvas = document.querySelector('.mdvae-stage canvas');
    const rect = canvas.getBoundingClientRect();
    const copy = document.createElement('canvas');
    copy.width = canvas.width;
    copy.height = canvas.height;
    const ctx = copy.getContext('2d');
    ctx.drawImage(canvas, 0, 0);
    return viewer.projectedJoints().map((j) => {
      const px = Math.floor(((j.x - rect.left) / rect.width) * canvas.width);
      const py = Math.floor(((j.y - rect.top) / rect.height) * canvas.height);
      return { ...j, rgb: Array.from(ctx.getImageData(px, py, 1, 1).data.slice(0, 3)) };
    });
  });
}

// The harness's own check: a copy of `file` whose viewer throws before it starts (written beside
// it as `brokenName`) must make openViewerPage fail with a page error; `what` names the page.
export async function checkBrokenViewerIsCaught(checks, context, file, brokenName, what) {
  const broken = path.join(path.dirname(path.resolve(file)), brokenName);
  const html = fs.readFileSync(file, 'utf8');
  checks.check(html.includes('  window.mdvaeViewer = {'), 'the page defines window.mdvaeViewer where the harness expects');
  fs.writeFileSync(broken, html.replace('  window.mdvaeViewer = {', '  null.x; window.mdvaeViewer = {'));
  const caught = await openViewerPage(context, broken, 3000).then(() => '', (e) => e.message);
  checks.check(caught.includes('page error'), what + ' fails this test', caught);
}
