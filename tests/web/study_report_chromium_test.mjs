// A study's report.html in a real browser (ctest study.chromium, via run_study_report_test.sh):
// Debian's chromium, headless, software WebGL (SwiftShader), driven by playwright-core, as
// view_chromium_test.mjs drives the viewer page. Checks what a reader sees: no script error and
// no request beyond the file itself, a means table per protocol with a row per method and
// numbers in it, the tuning table, the four plots drawn with their points, a clip selector over
// the chosen clips, and on each clip every sequence's joints drawn on the canvas (not the
// background) in its colour. Writes a screenshot of the page.
//
//   node study_report_chromium_test.mjs NODE_MODULES_DIR REPORT.html SCREENSHOT.png
import fs from 'node:fs';

import {
  Checks, checkBrokenViewerIsCaught, close, hexToRgb, jointPixels, openViewerPage as open, withChromium,
} from './chromium_harness.mjs';

const [modulesDir, reportPage, screenshotPath] = process.argv.slice(2);
const checks = new Checks();
const check = checks.check.bind(checks);

await withChromium(modulesDir, { width: 1280, height: 900 }, async (context) => {
  const { page, problems } = await open(context, reportPage);

  // The means tables: one per protocol, a row per method, MPJPE a number on every row.
  const tables = await page.evaluate(() => [...document.querySelectorAll('table.mdvae-study-table[data-protocol]')]
    .map((t) => ({ protocol: t.dataset.protocol,
                   rows: [...t.querySelectorAll('tr')].slice(1).map((r) => [...r.cells].map((c) => c.textContent)) })));
  check(tables.length === 2, 'a means table per protocol', tables.map((t) => t.protocol).join(', '));
  for (const t of tables) {
    const methods = t.rows.map((r) => r[0]);
    check(JSON.stringify(methods) === JSON.stringify(['noisy', 'regression', 'gaussian']),
          t.protocol + ': a row per method', JSON.stringify(methods));
    check(t.rows.every((r) => Number.isFinite(Number(r[3])) && Number(r[3]) > 0), t.protocol + ': MPJPE on every row',
          JSON.stringify(t.rows.map((r) => r[3])));
    check(t.rows.some((r) => r[13] === 'yes'), t.protocol + ': the Pareto column marks a method');
  }
  const tuningRows = await page.locator('table.mdvae-tuning-table tr').count();
  check(tuningRows > 2, 'the tuning table lists the grid', tuningRows - 1 + ' settings');

  // The plots: drawn at a real size, each with its points.
  const plots = await page.evaluate(() => [...document.querySelectorAll('.mdvae-study-plots svg')].map((s) => {
    const r = s.getBoundingClientRect();
    return { w: r.width, h: r.height, circles: s.querySelectorAll('circle').length };
  }));
  check(plots.length === 4, 'four plots inline', plots.length);
  check(plots.every((p) => p.w > 200 && p.h > 100 && p.circles >= 2), 'every plot is drawn with its points',
        JSON.stringify(plots));

  // The viewer: a clip per protocol; on each, every sequence's joints drawn in its colour.
  const options = await page.locator('.mdvae-clip-select option').count();
  check(options === 2, 'the clip selector lists the chosen clips', options);
  const background = hexToRgb(await page.evaluate(() => window.mdvaeViewer.backgroundColor()));
  for (let clip = 0; clip < Math.max(options, 1); clip += 1) {
    if (options > 1) await page.selectOption('.mdvae-clip-select', String(clip));
    const frames = await page.evaluate(() => window.mdvaeViewer.numFrames());
    check(frames === 45, 'clip ' + (clip + 1) + ' has the take\'s 45 frames', frames);
    await page.evaluate(() => window.mdvaeViewer.setFrame(20));
    const pixels = await jointPixels(page);
    const labels = [...new Set(pixels.map((p) => p.label))].sort();
    check(JSON.stringify(labels) === JSON.stringify(['gaussian', 'ground truth', 'noisy input', 'regression']),
          'clip ' + (clip + 1) + ': the four sequences project into the view', JSON.stringify(labels));
    const onBackground = pixels.filter((p) => close(p.rgb, background, 3));
    check(pixels.length >= 4 * 22 - 12 && onBackground.length === 0,
          'clip ' + (clip + 1) + ': every projected joint shows a drawn pixel',
          pixels.length + ' joints, ' + onBackground.length + ' on the background');
    for (const label of labels) {
      const color = hexToRgb(pixels.find((p) => p.label === label).color);
      const own = pixels.filter((p) => p.label === label && close(p.rgb, color, 8)).length;
      check(own > 0, 'clip ' + (clip + 1) + ': "' + label + '" is drawn in its colour', own + ' joint pixels');
    }
    const series = await page.evaluate(() => window.mdvaeViewer.errorSeriesCount());
    check(series === 3, 'clip ' + (clip + 1) + ': an error curve per sequence against the ground truth', series);
  }
  if (options > 1) await page.selectOption('.mdvae-clip-select', '0');
  await page.evaluate(() => window.mdvaeViewer.setFrame(20));
  await page.screenshot({ path: screenshotPath, fullPage: true });
  check(fs.statSync(screenshotPath).size > 10000, 'screenshot written', screenshotPath);
  check(problems.length === 0, 'no page error, console error or network request', problems.join(' | ') || undefined);

  // The harness itself: a copy whose viewer throws must be caught.
  await checkBrokenViewerIsCaught(checks, context, reportPage, 'broken-report.html', 'a report whose viewer throws');
});
checks.finish();
