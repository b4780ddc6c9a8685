// The motion viewer (src/view/viewer_page.h; docs/viewer.md): reads the page's JSON data block
// and draws its clips with three.js (the global THREE, inlined before this script). ASCII only:
// it is embedded into the program at build time.
(function () {
  'use strict';

  const BACKGROUND = '#1e2127';
  const JOINT_RADIUS = 0.022;  // metres
  const BONE_RADIUS = 0.009;
  const CURVE_HEIGHT = 170;    // px of the error curve
  const CURVE_MARGIN = { left: 52, right: 12, top: 20, bottom: 24 };

  const data = JSON.parse(document.getElementById('mdvae-viewer-data').textContent);
  const root = document.getElementById('mdvae-viewer');

  // Base64 of little-endian typed-array bytes (view/internal/base64.h) -> a typed array.
  function decode(text, Type) {
    if (text === null || text === undefined) return null;
    const bin = atob(text);
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    return new Type(bytes.buffer);
  }

  function element(tag, className, parent) {
    const e = document.createElement(tag);
    if (className) e.className = className;
    if (parent) parent.appendChild(e);
    return e;
  }

  const SVG_NS = 'http://www.w3.org/2000/svg';
  function svgElement(tag, attributes, parent) {
    const e = document.createElementNS(SVG_NS, tag);
    for (const key in attributes) e.setAttribute(key, attributes[key]);
    if (parent) parent.appendChild(e);
    return e;
  }

  // ---- the page's controls ------------------------------------------------------------------
  const toolbar = element('div', 'mdvae-toolbar', root);
  let clipSelect = null;
  if (data.clips.length > 1) {
    clipSelect = element('select', 'mdvae-clip-select', toolbar);
    data.clips.forEach(function (clip, i) {
      const option = element('option', '', clipSelect);
      option.value = String(i);
      option.textContent = clip.name || ('clip ' + (i + 1));
    });
  }
  const playButton = element('button', 'mdvae-play', toolbar);
  playButton.type = 'button';
  const scrubber = element('input', 'mdvae-scrubber', toolbar);
  scrubber.type = 'range';
  scrubber.min = '0';
  scrubber.step = '1';
  const frameLabel = element('span', 'mdvae-frame-label', toolbar);
  const meshToggleLabel = element('label', 'mdvae-mesh-toggle', toolbar);
  const meshToggle = element('input', '', meshToggleLabel);
  meshToggle.type = 'checkbox';
  meshToggle.checked = true;
  meshToggleLabel.appendChild(document.createTextNode(' mesh'));

  const stage = element('div', 'mdvae-stage', root);
  const legend = element('div', 'mdvae-legend', stage);
  const tooltip = element('div', 'mdvae-tooltip', stage);
  const curveBox = element('div', 'mdvae-error-curve', root);

  // ---- three.js scene -----------------------------------------------------------------------
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  stage.insertBefore(renderer.domElement, legend);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(BACKGROUND);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x444444, 2.0));
  const sun = new THREE.DirectionalLight(0xffffff, 1.5);
  sun.position.set(2, -3, 5);
  scene.add(sun);
  const camera = new THREE.PerspectiveCamera(40, 1, 0.05, 200);
  camera.up.set(0, 0, 1);  // the data's world: z up (AMASS)
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.addEventListener('change', render);
  const raycaster = new THREE.Raycaster();

  const jointGeometry = new THREE.SphereGeometry(JOINT_RADIUS, 14, 10);
  const boneGeometry = new THREE.CylinderGeometry(BONE_RADIUS, BONE_RADIUS, 1, 8);  // along y
  const tmpMatrix = new THREE.Matrix4();
  const tmpVector = new THREE.Vector3();
  const tmpQuaternion = new THREE.Quaternion();
  const tmpScale = new THREE.Vector3();
  const yAxis = new THREE.Vector3(0, 1, 0);
  const hiddenMatrix = new THREE.Matrix4().makeScale(0, 0, 0);

  // State of the clip on show.
  let clip = null;          // data.clips[k], its arrays decoded
  let clipIndex = 0;
  let clipGroup = null;     // everything the clip adds to the scene
  let sequenceViews = [];   // per sequence: {joints, bones, visible, legendItem}
  let meshViews = [];       // per mesh: {mesh, bones, rotations, translations, restRoot}
  let frame = 0;
  let playing = false;
  let playStart = 0;        // performance.now() at frame 0 of the current play
  let hoverPointer = null;  // last pointer position over the canvas, for the tooltip
  let curve = null;         // {svg, cursor, series}

  function decodeClip(raw) {
    if (raw.decoded) return raw.decoded;
    const out = {
      name: raw.name, fps: raw.fps, frames: raw.frames, reference: raw.reference,
      jointNames: raw.joint_names, parents: raw.parents,
      sequences: raw.sequences.map(function (s) {
        return {
          label: s.label, color: s.color, frames: s.frames,
          joints: decode(s.joints, Float32Array),
          noiseVariance: decode(s.noise_variance, Float32Array),
          errorMm: decode(s.error_mm, Float32Array)
        };
      }),
      meshes: raw.meshes.map(function (m) {
        return {
          sequence: m.sequence,
          vertices: decode(m.vertices, Float32Array),
          faces: decode(m.faces, m.face_index_bytes === 2 ? Uint16Array : Uint32Array),
          skinJoints: decode(m.skin_joints, Uint8Array),
          skinWeights: decode(m.skin_weights, Float32Array),
          restJoints: decode(m.rest_joints, Float32Array),
          parents: m.parents,
          rotations: decode(m.rotations, Float32Array),
          translations: decode(m.translations, Float32Array)
        };
      })
    };
    raw.decoded = out;
    return out;
  }

  function finite3(a, i) {
    return isFinite(a[i]) && isFinite(a[i + 1]) && isFinite(a[i + 2]);
  }

  // Centre, extent and lowest point of the clip's joints over all frames and sequences.
  function clipBounds(c) {
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    c.sequences.forEach(function (s) {
      for (let i = 0; i < s.joints.length; i += 3) {
        if (!finite3(s.joints, i)) continue;
        for (let d = 0; d < 3; ++d) {
          lo[d] = Math.min(lo[d], s.joints[i + d]);
          hi[d] = Math.max(hi[d], s.joints[i + d]);
        }
      }
    });
    return {
      centre: new THREE.Vector3((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2),
      extent: Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]),
      floor: Math.min(0, lo[2] - 0.05)  // AMASS floors at z = 0; lower if the motion goes below
    };
  }

  function buildMesh(m, color) {
    const vertexCount = m.vertices.length / 3;
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(m.vertices, 3));
    geometry.setIndex(new THREE.BufferAttribute(m.faces, 1));
    geometry.setAttribute('skinIndex', new THREE.Uint16BufferAttribute(Array.from(m.skinJoints), 4));
    geometry.setAttribute('skinWeight', new THREE.BufferAttribute(m.skinWeights, 4));
    geometry.computeVertexNormals();
    // Bones at the shaped rest joints; the bind pose has no rotation, so skinning a frame is
    // linear blend skinning of the rest mesh by that frame's joint transforms.
    const bones = m.parents.map(function () { return new THREE.Bone(); });
    m.parents.forEach(function (p, j) {
      const r = m.restJoints;
      if (p < 0) {
        bones[j].position.set(r[0], r[1], r[2]);
      } else {
        bones[j].position.set(r[3 * j] - r[3 * p], r[3 * j + 1] - r[3 * p + 1], r[3 * j + 2] - r[3 * p + 2]);
        bones[p].add(bones[j]);
      }
    });
    const material = new THREE.MeshLambertMaterial({
      color: new THREE.Color(color), transparent: true, opacity: 0.55, depthWrite: false, side: THREE.DoubleSide
    });
    const mesh = new THREE.SkinnedMesh(geometry, material);
    mesh.frustumCulled = false;
    mesh.add(bones[0]);
    mesh.updateMatrixWorld(true);
    mesh.bind(new THREE.Skeleton(bones));
    return { mesh: mesh, bones: bones, data: m, vertexCount: vertexCount };
  }

  function disposeClip() {
    if (!clipGroup) return;
    scene.remove(clipGroup);
    clipGroup.traverse(function (o) {
      if (o.material) o.material.dispose();
      if (o.geometry && o.geometry !== jointGeometry && o.geometry !== boneGeometry) o.geometry.dispose();
    });
    clipGroup = null;
  }

  function showClip(k) {
    disposeClip();
    clipIndex = k;
    clip = decodeClip(data.clips[k]);
    clipGroup = new THREE.Group();
    const bounds = clipBounds(clip);
    const gridSize = Math.max(4, Math.ceil(bounds.extent + 2));
    const grid = new THREE.GridHelper(gridSize, gridSize * 2, 0x666c75, 0x3a3f47);
    grid.rotation.x = Math.PI / 2;  // GridHelper lies in x-z; the floor here is x-y
    grid.position.set(Math.round(bounds.centre.x), Math.round(bounds.centre.y), bounds.floor);
    clipGroup.add(grid);

    const boneCount = clip.parents.filter(function (p) { return p >= 0; }).length;
    legend.textContent = '';
    sequenceViews = clip.sequences.map(function (s, i) {
      const material = new THREE.MeshBasicMaterial({ color: new THREE.Color(s.color) });
      const joints = new THREE.InstancedMesh(jointGeometry, material, clip.jointNames.length);
      joints.userData.sequence = i;
      joints.frustumCulled = false;
      const bones = new THREE.InstancedMesh(boneGeometry, material, boneCount);
      bones.frustumCulled = false;
      clipGroup.add(joints);
      clipGroup.add(bones);
      const item = element('div', 'mdvae-legend-item', legend);
      const swatch = element('span', 'mdvae-swatch', item);
      swatch.style.background = s.color;
      item.appendChild(document.createTextNode(s.label + (i === clip.reference ? ' (reference)' : '')));
      const view = { joints: joints, bones: bones, visible: true, legendItem: item };
      item.addEventListener('click', function () {
        view.visible = !view.visible;
        item.classList.toggle('mdvae-hidden', !view.visible);
        joints.visible = bones.visible = view.visible;
        render();
      });
      return view;
    });
    meshViews = clip.meshes.map(function (m) {
      const view = buildMesh(m, clip.sequences[m.sequence].color);
      view.mesh.visible = meshToggle.checked;
      clipGroup.add(view.mesh);
      return view;
    });
    meshToggleLabel.style.display = meshViews.length ? '' : 'none';
    scene.add(clipGroup);

    const distance = Math.max(3.0, bounds.extent * 1.4);
    controls.target.copy(bounds.centre);
    camera.position.set(bounds.centre.x + 0.6 * distance, bounds.centre.y - 0.8 * distance,
                        bounds.centre.z + 0.35 * distance);
    controls.update();
    scrubber.max = String(clip.frames - 1);
    buildCurve();
    setFrame(0);
  }

  // ---- one frame ------------------------------------------------------------------------------
  function updateSequence(s, view, f) {
    const fi = Math.min(f, s.frames - 1);  // a shorter sequence holds its last frame
    const base = fi * clip.jointNames.length * 3;
    const j = s.joints;
    for (let k = 0; k < clip.jointNames.length; ++k) {
      const i = base + 3 * k;
      if (finite3(j, i)) {
        tmpMatrix.makeTranslation(j[i], j[i + 1], j[i + 2]);
        view.joints.setMatrixAt(k, tmpMatrix);
      } else {
        view.joints.setMatrixAt(k, hiddenMatrix);
      }
    }
    let b = 0;
    clip.parents.forEach(function (p, k) {
      if (p < 0) return;
      const ia = base + 3 * k, ib = base + 3 * p;
      if (finite3(j, ia) && finite3(j, ib)) {
        const a = new THREE.Vector3(j[ia], j[ia + 1], j[ia + 2]);
        tmpVector.set(j[ib], j[ib + 1], j[ib + 2]).sub(a);
        const length = tmpVector.length();
        tmpQuaternion.setFromUnitVectors(yAxis, tmpVector.clone().normalize());
        tmpScale.set(1, Math.max(length, 1e-6), 1);
        tmpMatrix.compose(a.addScaledVector(tmpVector, 0.5), tmpQuaternion, tmpScale);
        view.bones.setMatrixAt(b, tmpMatrix);
      } else {
        view.bones.setMatrixAt(b, hiddenMatrix);
      }
      ++b;
    });
    view.joints.instanceMatrix.needsUpdate = true;
    view.bones.instanceMatrix.needsUpdate = true;
    view.joints.computeBoundingSphere();  // the raycaster culls by it
  }

  function updateMesh(view, f) {
    const m = view.data;
    const fi = Math.min(f, m.translations.length / 3 - 1);
    const q = m.rotations, t = m.translations, r = m.restJoints;
    const jointCount = m.parents.length;
    for (let j = 0; j < jointCount; ++j) {
      const i = (fi * jointCount + j) * 4;
      view.bones[j].quaternion.set(q[i], q[i + 1], q[i + 2], q[i + 3]);
    }
    view.bones[0].position.set(r[0] + t[3 * fi], r[1] + t[3 * fi + 1], r[2] + t[3 * fi + 2]);
  }

  function setFrame(f) {
    if (!clip) return;
    frame = Math.max(0, Math.min(clip.frames - 1, Math.round(f)));
    clip.sequences.forEach(function (s, i) { updateSequence(s, sequenceViews[i], frame); });
    meshViews.forEach(function (v) { updateMesh(v, frame); });
    scrubber.value = String(frame);
    frameLabel.textContent = 'frame ' + (frame + 1) + ' / ' + clip.frames + '  ' + (frame / clip.fps).toFixed(2) + ' s';
    if (curve) updateCurveCursor();
    updateTooltip();
    render();
  }

  function render() {
    renderer.render(scene, camera);
  }

  function resize() {
    const width = Math.max(200, stage.clientWidth);
    const height = data.canvas_height_px || 520;
    renderer.setSize(width, height, false);
    renderer.domElement.style.height = height + 'px';
    camera.aspect = width / height;
    camera.updateProjectionMatrix();
    if (clip) buildCurve();
    render();
  }

  // ---- playback -------------------------------------------------------------------------------
  function play() {
    if (!clip) return;
    if (frame >= clip.frames - 1) frame = 0;
    playing = true;
    playStart = performance.now() - (frame / clip.fps) * 1000;
    playButton.textContent = 'Pause';
  }
  function pause() {
    playing = false;
    playButton.textContent = 'Play';
  }
  function tick(now) {
    if (playing && clip) {
      const f = Math.floor(((now - playStart) / 1000) * clip.fps) % clip.frames;
      if (f !== frame) setFrame(f);
    }
    requestAnimationFrame(tick);
  }
  playButton.addEventListener('click', function () { if (playing) pause(); else play(); });
  scrubber.addEventListener('input', function () {
    setFrame(Number(scrubber.value));
    if (playing) playStart = performance.now() - (frame / clip.fps) * 1000;
  });
  meshToggle.addEventListener('change', function () {
    meshViews.forEach(function (v) { v.mesh.visible = meshToggle.checked; });
    render();
  });
  window.addEventListener('keydown', function (e) {
    // A focused control handles its own keys (space on the Play button clicks it once).
    if (e.target && ['INPUT', 'SELECT', 'BUTTON'].indexOf(e.target.tagName) >= 0) return;
    if (e.key === ' ') { e.preventDefault(); if (playing) pause(); else play(); }
    if (e.key === 'ArrowRight') setFrame(frame + 1);
    if (e.key === 'ArrowLeft') setFrame(frame - 1);
  });
  if (clipSelect) clipSelect.addEventListener('change', function () { pause(); showClip(Number(clipSelect.value)); });

  // ---- hover: a joint's name, its error and predicted noise variance at this frame -----------
  function updateTooltip() {
    if (!hoverPointer || !clip) { tooltip.style.display = 'none'; return; }
    const rect = renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((hoverPointer.x - rect.left) / rect.width) * 2 - 1,
                                  -((hoverPointer.y - rect.top) / rect.height) * 2 + 1);
    raycaster.setFromCamera(ndc, camera);
    const targets = sequenceViews.filter(function (v) { return v.visible; }).map(function (v) { return v.joints; });
    const hit = raycaster.intersectObjects(targets, false)[0];
    if (!hit) { tooltip.style.display = 'none'; return; }
    const i = hit.object.userData.sequence, k = hit.instanceId;
    const s = clip.sequences[i];
    const fi = Math.min(frame, s.frames - 1);
    const lines = [s.label + ': ' + clip.jointNames[k] + ' (joint ' + k + ')'];
    if (clip.reference >= 0 && i !== clip.reference) {
      const r = clip.sequences[clip.reference].joints, a = s.joints, o = (fi * clip.jointNames.length + k) * 3;
      if (finite3(r, o) && finite3(a, o)) {
        const d = Math.hypot(a[o] - r[o], a[o + 1] - r[o + 1], a[o + 2] - r[o + 2]) * 1000;
        lines.push('error ' + d.toFixed(1) + ' mm vs ' + clip.sequences[clip.reference].label);
      }
    }
    if (s.noiseVariance) {
      const v = s.noiseVariance[fi * clip.jointNames.length + k];
      lines.push('noise variance ' + (v * 1e4).toFixed(1) + ' cm\u00b2 (\u03c3 ' + (Math.sqrt(v) * 100).toFixed(1) + ' cm)');
    }
    tooltip.textContent = lines.join('\n');
    tooltip.style.display = 'block';
    const stageRect = stage.getBoundingClientRect();
    tooltip.style.left = (hoverPointer.x - stageRect.left + 14) + 'px';
    tooltip.style.top = (hoverPointer.y - stageRect.top + 14) + 'px';
  }
  renderer.domElement.addEventListener('pointermove', function (e) {
    hoverPointer = { x: e.clientX, y: e.clientY };
    updateTooltip();
  });
  renderer.domElement.addEventListener('pointerleave', function () { hoverPointer = null; updateTooltip(); });

  // ---- the per-frame error curve --------------------------------------------------------------
  function niceCeiling(v) {
    if (!(v > 0)) return 1;
    const p = Math.pow(10, Math.floor(Math.log10(v)));
    for (const m of [1, 2, 2.5, 5, 10]) if (m * p >= v) return m * p;
    return 10 * p;
  }

  function buildCurve() {
    curveBox.textContent = '';
    curve = null;
    const series = clip.sequences.map(function (s, i) { return { s: s, i: i }; })
      .filter(function (e) { return e.s.errorMm; });
    if (!series.length) {
      element('div', 'mdvae-error-note', curveBox).textContent =
        'No per-frame error: the clip has no reference sequence.';
      return;
    }
    const width = Math.max(300, curveBox.clientWidth || stage.clientWidth);
    const m = CURVE_MARGIN, plotW = width - m.left - m.right, plotH = CURVE_HEIGHT - m.top - m.bottom;
    let maxError = 0;
    series.forEach(function (e) { e.s.errorMm.forEach(function (v) { if (isFinite(v)) maxError = Math.max(maxError, v); }); });
    const top = niceCeiling(maxError);
    const x = function (f) { return m.left + (clip.frames > 1 ? (f / (clip.frames - 1)) * plotW : 0); };
    const y = function (v) { return m.top + plotH - (v / top) * plotH; };
    const svg = svgElement('svg', { width: width, height: CURVE_HEIGHT, class: 'mdvae-error-svg' }, curveBox);
    [0, top / 2, top].forEach(function (v) {
      svgElement('line', { x1: m.left, x2: m.left + plotW, y1: y(v), y2: y(v), stroke: '#e9ecef' }, svg);
      const t = svgElement('text', { x: m.left - 6, y: y(v) + 4, 'text-anchor': 'end' }, svg);
      t.textContent = String(+v.toFixed(1));
    });
    const unit = svgElement('text', { x: m.left - 6, y: 12, 'text-anchor': 'end' }, svg);
    unit.textContent = 'mm';
    const xLabel = svgElement('text', { x: m.left + plotW, y: CURVE_HEIGHT - 6, 'text-anchor': 'end' }, svg);
    xLabel.textContent = 'frame (error per frame vs ' + clip.sequences[clip.reference].label + ')';
    series.forEach(function (e) {
      const g = svgElement('g', { class: 'mdvae-error-series', 'data-label': e.s.label }, svg);
      // One polyline per run of finite values: a frame without a common joint leaves a gap.
      let points = [];
      const flush = function () {
        if (points.length) {
          svgElement('polyline', { points: points.join(' '), fill: 'none', stroke: e.s.color, 'stroke-width': 1.5 }, g);
        }
        points = [];
      };
      e.s.errorMm.forEach(function (v, f) {
        if (isFinite(v)) points.push(x(f).toFixed(1) + ',' + y(v).toFixed(1));
        else flush();
      });
      flush();
      const title = svgElement('title', {}, g);
      title.textContent = e.s.label;
    });
    const cursor = svgElement('line', { class: 'mdvae-error-cursor', y1: m.top, y2: m.top + plotH,
                                        stroke: '#212529', 'stroke-width': 1 }, svg);
    svg.addEventListener('click', function (ev) {
      const rect = svg.getBoundingClientRect();
      const f = ((ev.clientX - rect.left - m.left) / plotW) * (clip.frames - 1);
      setFrame(Math.max(0, Math.min(clip.frames - 1, Math.round(f))));
      if (playing) playStart = performance.now() - (frame / clip.fps) * 1000;
    });
    curve = { svg: svg, cursor: cursor, x: x };
    updateCurveCursor();
  }

  function updateCurveCursor() {
    curve.cursor.setAttribute('x1', curve.x(frame));
    curve.cursor.setAttribute('x2', curve.x(frame));
  }

  // ---- what scripts (and the browser test) can ask ----------------------------------------------
  // Screen positions (CSS pixels, viewport coordinates) of the joints drawn at this frame.
  function projectedJoints() {
    const rect = renderer.domElement.getBoundingClientRect();
    const out = [];
    clip.sequences.forEach(function (s, i) {
      if (!sequenceViews[i].visible) return;
      const fi = Math.min(frame, s.frames - 1);
      for (let k = 0; k < clip.jointNames.length; ++k) {
        const o = (fi * clip.jointNames.length + k) * 3;
        if (!finite3(s.joints, o)) continue;
        tmpVector.set(s.joints[o], s.joints[o + 1], s.joints[o + 2]).project(camera);
        if (Math.abs(tmpVector.x) > 1 || Math.abs(tmpVector.y) > 1 || tmpVector.z > 1) continue;
        out.push({
          sequence: i, label: s.label, color: s.color, joint: k, name: clip.jointNames[k],
          x: rect.left + ((tmpVector.x + 1) / 2) * rect.width,
          y: rect.top + ((1 - tmpVector.y) / 2) * rect.height
        });
      }
    });
    return out;
  }

  window.mdvaeViewer = {
    numClips: function () { return data.clips.length; },
    clipIndex: function () { return clipIndex; },
    setClip: function (k) { pause(); if (clipSelect) clipSelect.value = String(k); showClip(k); },
    numFrames: function () { return clip.frames; },
    fps: function () { return clip.fps; },
    frame: function () { return frame; },
    setFrame: setFrame,
    play: play,
    pause: pause,
    isPlaying: function () { return playing; },
    projectedJoints: projectedJoints,
    backgroundColor: function () { return BACKGROUND; },
    errorSeriesCount: function () { return curveBox.querySelectorAll('.mdvae-error-series').length; },
    meshCount: function () { return meshViews.length; },
    render: render
  };

  window.addEventListener('resize', resize);
  pause();
  resize();
  showClip(0);
  if (data.autoplay) play();
  requestAnimationFrame(tick);
})();
