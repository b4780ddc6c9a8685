// The viewer page in a real browser (ctest view.chromium, via run_view_test.sh): Debian's
// chromium, headless, software WebGL (SwiftShader), driven by playwright-core. Loads pages that
// `mdvae view` wrote and checks what a user would see: no script error, no request beyond the
// file itself, a canvas on which every joint's screen position shows a drawn pixel (not the
// background) and each sequence's colour somewhere, scrubbing and playing change the frame, the
// error curve has one series per measured sequence and seeks on click, and hovering a joint names
// it with its noise variance; a page of several clips switches between them. Writes a screenshot
// of the viewer.
//
//   node view_chromium_test.mjs NODE_MODULES_DIR VIEW.html MESH.html CLIPS.html SCREENSHOT.png
import fs from 'node:fs';

import {
  Checks, checkBrokenViewerIsCaught, close, hexToRgb, jointPixels, openViewerPage as open, withChromium,
} from './chromium_harness.mjs';

const [modulesDir, viewPage, meshPage, clipsPage, screenshotPath] = process.argv.slice(2);
const checks = new Checks();
const check = checks.check.bind(checks);

await withChromium(modulesDir, { width: 1100, height: 900 }, async (context) => {
  // ---- the page of an observation (noisy + ground truth) and a denoise output ----
  const { page, problems } = await open(context, viewPage);
  const gl = await page.evaluate(() => {
    const c = document.createElement('canvas').getContext('webgl2');
    const info = c && c.getExtension('WEBGL_debug_renderer_info');
    return c ? (info ? c.getParameter(info.UNMASKED_RENDERER_WEBGL) : 'webgl2') : null;
  });
  console.log('WebGL renderer: ' + gl);
  const canvasSize = await page.evaluate(() => {
    const c = document.querySelector('.mdvae-stage canvas');
    return c ? [c.width, c.height] : null;
  });
  check(canvasSize !== null && canvasSize[0] > 0 && canvasSize[1] > 0, 'the viewer has a canvas', JSON.stringify(canvasSize));
  const background = hexToRgb(await page.evaluate(() => window.mdvaeViewer.backgroundColor()));
  const frames = await page.evaluate(() => window.mdvaeViewer.numFrames());
  check(frames === 185, 'the clip has the sample\'s 185 frames', frames);

  // Frame 30: the estimator's sample drops its first 9 frames, so every sequence shows here.
  await page.evaluate(() => window.mdvaeViewer.setFrame(30));
  const pixels = await jointPixels(page);
  const sequences = [...new Set(pixels.map((p) => p.label))];
  check(pixels.length >= 3 * 22 - 10, 'joints of 3 sequences project into the view', pixels.length + ' joints');
  const onBackground = pixels.filter((p) => close(p.rgb, background, 3));
  check(onBackground.length === 0, 'every projected joint shows a drawn pixel, not the background',
        onBackground.length ? onBackground.length + ' on the background, e.g. ' +
          onBackground.slice(0, 4).map((p) => p.label + '/' + p.name + ' ' + p.rgb).join('; ') : undefined);
  for (const label of sequences) {
    const color = hexToRgb(pixels.find((p) => p.label === label).color);
    const own = pixels.filter((p) => p.label === label && close(p.rgb, color, 8)).length;
    check(own > 0, 'sequence "' + label + '" is drawn in its colour', own + ' joint pixels');
  }

  // Scrubbing: the slider moves the frame and the skeleton.
  await page.evaluate(() => {
    const s = document.querySelector('.mdvae-scrubber');
    s.value = '120';
    s.dispatchEvent(new Event('input', { bubbles: true }));
  });
  const scrubbed = await page.evaluate(() => window.mdvaeViewer.frame());
  check(scrubbed === 120, 'the scrubber sets the frame', scrubbed);
  const moved = await jointPixels(page);
  const shift = Math.max(...moved.map((p, i) => (pixels[i] ? Math.hypot(p.x - pixels[i].x, p.y - pixels[i].y)
                                                             : 0)));
  check(shift > 2, 'the skeleton moved on screen between frames 30 and 120', shift.toFixed(1) + ' px');
  check((await page.textContent('.mdvae-frame-label')).startsWith('frame 121 / 185'), 'the frame label follows');

  // The error curve: one series per sequence measured against the reference (2 here).
  const series = await page.locator('.mdvae-error-curve .mdvae-error-series').count();
  check(series === 2, 'the error curve has a series per non-reference sequence', series);
  const box = await page.locator('.mdvae-error-svg').boundingBox();
  const margin = { left: 52, right: 12 };
  await page.mouse.click(box.x + margin.left + 0.25 * (box.width - margin.left - margin.right), box.y + box.height / 2);
  const clicked = await page.evaluate(() => window.mdvaeViewer.frame());
  check(Math.abs(clicked - 0.25 * (frames - 1)) <= 2, 'clicking the curve seeks to that frame', clicked);
  const cursorX = Number(await page.getAttribute('.mdvae-error-cursor', 'x1'));
  check(Math.abs(cursorX - (margin.left + 0.25 * (box.width - margin.left - margin.right))) < 3,
        'the curve marks the current frame', cursorX.toFixed(1));

  // Hover: a joint of the denoise output names itself and its predicted noise variance.
  let tip = '';
  for (const p of await jointPixels(page)) {
    if (p.label !== 'regression') continue;
    await page.mouse.move(p.x, p.y);
    tip = await page.evaluate(() => {
      const t = document.querySelector('.mdvae-tooltip');
      return t.style.display === 'block' ? t.textContent : '';
    });
    if (tip.startsWith('regression:')) break;
  }
  check(/^regression: [a-z_0-9]+ \(joint \d+\)/.test(tip) && tip.includes('noise variance') && tip.includes('cm'),
        'hovering a joint shows its name and noise variance', JSON.stringify(tip));

  // Playing advances the frame at the clip's rate.
  await page.evaluate(() => { window.mdvaeViewer.setFrame(0); window.mdvaeViewer.play(); });
  await page.waitForTimeout(700);
  const played = await page.evaluate(() => { window.mdvaeViewer.pause(); return window.mdvaeViewer.frame(); });
  check(played >= 5 && played <= 40, 'playing advances the frame (about 30 fps)', played + ' frames in 0.7 s');

  // The controls: the Play button toggles, space on it toggles once more, arrows step a frame.
  await page.click('.mdvae-play');
  const afterClick = await page.evaluate(() => window.mdvaeViewer.isPlaying());
  await page.keyboard.press(' ');
  const afterSpace = await page.evaluate(() => window.mdvaeViewer.isPlaying());
  check(afterClick === true && afterSpace === false, 'Play starts, space on the focused button pauses',
        JSON.stringify([afterClick, afterSpace]));
  await page.evaluate(() => { window.mdvaeViewer.setFrame(10); document.activeElement.blur(); });
  await page.keyboard.press('ArrowRight');
  const stepped = await page.evaluate(() => window.mdvaeViewer.frame());
  check(stepped === 11, 'the right arrow steps one frame', stepped);

  await page.evaluate(() => window.mdvaeViewer.setFrame(90));
  await page.mouse.move(0, 0);
  await page.locator('#mdvae-viewer').screenshot({ path: screenshotPath });
  check(fs.statSync(screenshotPath).size > 10000, 'screenshot written', screenshotPath);
  check(problems.length === 0, 'no page error, console error or network request', problems.join(' | ') || undefined);

  // ---- the page with the ground truth's body mesh ----
  const mesh = await open(context, meshPage);
  const meshCount = await mesh.page.evaluate(() => window.mdvaeViewer.meshCount());
  check(meshCount === 1, 'the mesh page has one skinned mesh', meshCount);
  await mesh.page.evaluate(() => window.mdvaeViewer.setFrame(30));
  const withMesh = await jointPixels(mesh.page);
  await mesh.page.click('.mdvae-mesh-toggle input');
  const withoutMesh = await jointPixels(mesh.page);
  const changed = withMesh.filter((p, i) => !close(p.rgb, withoutMesh[i].rgb, 2)).length;
  check(changed > withMesh.length / 2, 'the mesh is drawn over the skeleton (hiding it changes the joint pixels)',
        changed + ' of ' + withMesh.length);
  check(mesh.problems.length === 0, 'mesh page: no page error, console error or network request',
        mesh.problems.join(' | ') || undefined);

  // ---- the harness itself: a copy of the page whose viewer throws must be caught ----
  await checkBrokenViewerIsCaught(checks, context, viewPage, 'broken-view.html', 'a viewer that throws');

  // ---- two clips on one page: the selector switches clip, skeletons and curve ----
  const clips = await open(context, clipsPage);
  const options = await clips.page.locator('.mdvae-clip-select option').count();
  check(options === 2, 'the clip selector lists both clips', options);
  await clips.page.selectOption('.mdvae-clip-select', '1');
  const switched = await clips.page.evaluate(() => [window.mdvaeViewer.clipIndex(), window.mdvaeViewer.frame(),
                                                    window.mdvaeViewer.errorSeriesCount()]);
  check(switched[0] === 1 && switched[1] === 0 && switched[2] === 1,
        'selecting clip 2 shows it from frame 0 with its one measured sequence', JSON.stringify(switched));
  await clips.page.evaluate(() => window.mdvaeViewer.setFrame(30));
  const second = await jointPixels(clips.page);
  check(second.length >= 2 * 22 - 6 && second.every((p) => !close(p.rgb, background, 3)),
        'clip 2\'s joints are drawn', second.length + ' joints');
  check(clips.problems.length === 0, 'clips page: no page error, console error or network request',
        clips.problems.join(' | ') || undefined);
});
checks.finish();
