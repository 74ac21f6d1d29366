// app.mjs: the web player. Loads libscm.wasm, lets the user pick a sample,
// draws its display list and state-space diagrams, drags tug points with
// pointer events (mouse, pen or touch) and runs behaviours and clips with
// requestAnimationFrame. scripts/web copies scm.mjs, draw.mjs, libscm.wasm
// and the samples beside it.
import { loadLibrary, ScmError } from './scm.mjs';
import { drawDisplayList, drawDiagrams, bounds, fitView } from './draw.mjs';

const picture = document.getElementById('picture');
const diagram = document.getElementById('diagram');
const select = document.getElementById('sample');
const play = document.getElementById('play');
const status = document.getElementById('status');
const HANDLE = 6, GRAB = 16; // handle radius and grab distance, in CSS pixels

const page = { ready: false, scene: null, sample: null, view: [1, 0, 0], drag: null,
               lastReport: null, error: null, frames: 0, tugs: [] };
// For tests and the curious: the scene, the last report, every tug call
// made (point, x, y), and where a scene point is on the screen.
window.scmPage = page;
page.toClient = (x, y) => {
  const r = picture.getBoundingClientRect(), [s, tx, ty] = page.view;
  return [r.left + ((s * x + tx) * r.width) / picture.width,
          r.top + ((s * y + ty) * r.height) / picture.height];
};

function say(text, isError = false) {
  status.textContent = text;
  status.className = isError ? 'error' : '';
}

// One view for the whole sample: the pictures at every vertex of every
// factor (the others as loaded), so dragging never rescales.
function fitSample(scene) {
  const start = scene.state().spec;
  let box = bounds(scene.render().items);
  for (const factor of scene.info().factors) {
    for (const symbol of factor.symbols) {
      scene.setSpec(`${factor.name}:${symbol}=1`);
      const b = bounds(scene.render().items);
      if (b && box) box = [Math.min(box[0], b[0]), Math.min(box[1], b[1]),
                           Math.max(box[2], b[2]), Math.max(box[3], b[3])];
      else box = box || b;
    }
    scene.setSpec(start);
  }
  return fitView(box, picture.width, picture.height);
}

function toScene(event) {
  const r = picture.getBoundingClientRect();
  const px = ((event.clientX - r.left) * picture.width) / r.width;
  const py = ((event.clientY - r.top) * picture.height) / r.height;
  const [s, tx, ty] = page.view;
  return [(px - tx) / s, (py - ty) / s, px, py];
}

function draw() {
  const scene = page.scene;
  if (!scene) return;
  const ctx = picture.getContext('2d');
  const [s, tx, ty] = page.view;
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.clearRect(0, 0, picture.width, picture.height);
  ctx.setTransform(s, 0, 0, s, tx, ty);
  drawDisplayList(ctx, scene.render().items);
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  const names = scene.info().tugPoints;
  scene.tugPointPositions().forEach(([x, y], i) => {
    const active = page.drag && page.drag.point === names[i].name;
    ctx.beginPath();
    ctx.arc(s * x + tx, s * y + ty, HANDLE, 0, 2 * Math.PI);
    ctx.fillStyle = active ? 'rgba(220, 30, 30, 0.9)' : 'rgba(220, 30, 30, 0.55)';
    ctx.fill();
  });
  const state = scene.state();
  const dctx = diagram.getContext('2d');
  dctx.clearRect(0, 0, diagram.width, diagram.height);
  drawDiagrams(dctx, scene.info().factors, state.factors, [0, 0, diagram.width, diagram.height]);
  const r = page.lastReport;
  say(`${page.sample}  t = ${state.time.toFixed(2)} s\n${state.spec}` +
      (r ? `\nlast tug: ${r.stop === 0 ? 'reached' : 'stopped short (' + r.stop + ')'}, ` +
           `residual ${r.residualAfter.toPrecision(3)}` : ''));
}

async function loadSample(name) {
  const text = await (await fetch(`./samples/${name}.json`)).text();
  if (page.scene) page.scene.destroy();
  page.scene = page.library.loadScene(text, `${name}.json`);
  page.sample = name;
  page.lastReport = null;
  page.tugs = [];
  page.view = fitSample(page.scene);
  for (const clip of page.scene.info().clips) page.scene.playClip(clip); // as scm-view does
  draw();
}

picture.addEventListener('pointerdown', (event) => {
  if (!page.scene) return;
  const [, , px, py] = toScene(event);
  const [s, tx, ty] = page.view;
  const scale = picture.width / picture.getBoundingClientRect().width;
  let best = null;
  page.scene.tugPointPositions().forEach(([x, y], i) => {
    const d = Math.hypot(s * x + tx - px, s * y + ty - py) / scale;
    if (d <= GRAB && (best === null || d < best.d)) best = { d, i };
  });
  if (best === null) return;
  page.drag = { point: page.scene.info().tugPoints[best.i].name, pointerId: event.pointerId };
  picture.setPointerCapture(event.pointerId);
  picture.classList.add('dragging');
  event.preventDefault();
  draw();
});

picture.addEventListener('pointermove', (event) => {
  if (!page.drag || event.pointerId !== page.drag.pointerId) return;
  const [x, y] = toScene(event);
  try {
    if (play.checked && running()) {
      page.scene.requestTug(page.drag.point, x, y); // the next frame's step tugs
    } else {
      page.lastReport = page.scene.tug(page.drag.point, x, y);
      page.tugs.push([page.drag.point, x, y]);
      draw();
    }
  } catch (e) {
    say(e instanceof ScmError ? `${e.status}: ${e.message}` : String(e), true);
  }
});

function endDrag(event) {
  if (!page.drag || event.pointerId !== page.drag.pointerId) return;
  page.drag = null;
  picture.classList.remove('dragging');
  draw();
}
picture.addEventListener('pointerup', endDrag);
picture.addEventListener('pointercancel', endDrag);

// Does stepping change anything? Behaviours or clips in the file.
function running() {
  const info = page.scene.info();
  return info.behaviors.length > 0 || info.clips.length > 0;
}

let last = null;
function frame(now) {
  if (page.scene && play.checked && running() && last !== null) {
    const dt = Math.min(0.05, Math.max(1e-3, (now - last) / 1000));
    try {
      page.scene.step(dt);
      page.frames++;
      draw();
    } catch (e) {
      say(e instanceof ScmError ? `${e.status}: ${e.message}` : String(e), true);
    }
  }
  last = now;
  requestAnimationFrame(frame);
}

async function main() {
  try {
    page.library = await loadLibrary(new URL('./libscm.wasm', import.meta.url));
    const samples = await (await fetch('./samples/index.json')).json();
    for (const name of samples) select.add(new Option(name, name));
    const wanted = new URLSearchParams(location.search).get('sample');
    select.value = samples.includes(wanted) ? wanted : samples[0];
    select.addEventListener('change', () => loadSample(select.value));
    await loadSample(select.value);
    page.ready = true;
    requestAnimationFrame(frame);
  } catch (e) {
    page.error = String(e);
    say(e instanceof ScmError ? `${e.status}: ${e.message}` : String(e), true);
  }
}
main();
