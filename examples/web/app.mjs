// app.mjs: the web player. Loads libscm.wasm, lets the user pick a sample,
// draws its display list and state-space diagrams, drags tug points with
// pointer events (mouse, pen or touch) and runs behaviours and clips with
// requestAnimationFrame. scripts/web copies scm.mjs, draw.mjs, libscm.wasm
// and the samples beside it.
import { loadLibrary, ScmError, describeStop } from './scm.mjs';
import { drawDisplayList, drawDiagrams, bounds, fitView } from './draw.mjs';

const picture = document.getElementById('picture');
const diagram = document.getElementById('diagram');
const select = document.getElementById('sample');
const play = document.getElementById('play');
const status = document.getElementById('status');
// In CSS pixels: a handle's radius, how near a mouse or pen (a finger)
// grabs one, and how near the pointer names the nearest.
const HANDLE = 7, GRAB = 18, GRAB_TOUCH = 28, NAME_NEAR = 90;
// Samples with this many tug points or fewer name them all; more (the
// cartoon's 15 crowd its face) name only the one nearest the pointer.
const NAME_ALL = 6;

const page = { ready: false, scene: null, info: null, sample: null, view: [1, 0, 0], drag: null,
               hover: null, handleNames: [], lastReport: null, error: null, frames: 0,
               tugs: [] };
// For tests and the curious: the scene, the last report (with the point
// tugged), every tug call made (point, x, y), the handle under the pointer,
// the names drawn beside handles ({ name, box } in canvas pixels), and where
// a scene point is on the screen.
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

const union = (a, b) => (a && b ? [Math.min(a[0], b[0]), Math.min(a[1], b[1]),
                                    Math.max(a[2], b[2]), Math.max(a[3], b[3])] : a || b);
const FIT_SECONDS = 10, FIT_FPS = 30; // as scm-play's view holds its first seconds

// One view for the whole sample, so dragging never rescales: the pictures
// at every vertex of every factor (the others as loaded), and of a dry run
// of the first seconds (clips playing, behaviours stepping: the walker
// walks, the trapeze swings). Each on a copy of its own: visiting vertices
// moves hysteretic values (the walker strides), which the scene shown must
// not inherit.
function fitSample(text, file) {
  let box = null;
  const copy = page.library.loadScene(text, file);
  try {
    box = bounds(copy.render().items);
    const start = copy.state().spec;
    for (const factor of copy.info().factors) {
      for (const symbol of factor.symbols) {
        copy.setSpec(`${factor.name}:${symbol}=1`);
        box = union(box, bounds(copy.render().items));
      }
      copy.setSpec(start);
    }
  } finally {
    copy.destroy();
  }
  const dry = page.library.loadScene(text, file);
  try {
    for (const clip of dry.info().clips) dry.playClip(clip);
    for (let i = 0; i < FIT_SECONDS * FIT_FPS; i++) {
      dry.step(1 / FIT_FPS);
      box = union(box, bounds(dry.render().items));
    }
  } finally {
    dry.destroy();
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
  drawHandles(ctx);
  const state = scene.state();
  const dctx = diagram.getContext('2d');
  dctx.clearRect(0, 0, diagram.width, diagram.height);
  drawDiagrams(dctx, page.info.factors, state.factors, [0, 0, diagram.width, diagram.height]);
  say(`${page.sample}  t = ${state.time.toFixed(2)} s\n${state.spec}` + tugLine(page.lastReport));
}

// The last tug in words: where it stopped and why (scm_tug.h's stops).
function tugLine(r) {
  if (!r) return '';
  return `\nlast tug (${r.point}) -- ${describeStop(r.stop)}; ` +
         `residual ${r.residualAfter.toPrecision(3)}`;
}

// Canvas pixels per CSS pixel (the canvas may be shown scaled).
function pixelRatio() {
  return picture.width / picture.getBoundingClientRect().width;
}

// Every tug point's handle in canvas pixels.
function handlePlaces() {
  const [s, tx, ty] = page.view;
  return page.scene.tugPointPositions().map(([x, y]) => [s * x + tx, s * y + ty]);
}

// The handle nearest a canvas point within `within` CSS pixels, or null.
function nearestHandle(px, py, within) {
  const k = pixelRatio();
  let best = null;
  handlePlaces().forEach(([x, y], i) => {
    const d = Math.hypot(x - px, y - py) / k;
    if (d <= within && (best === null || d < best.d)) best = { d, i };
  });
  return best;
}

// The handles: a white ring edged in black inside and out, which reads over
// dark art and light, round a red dot; the ring is hollow, so the art under
// it shows (the cartoon's eyes and brows). Crowded handles are drawn
// smaller, so that none covers another; the one held or under the pointer
// is filled and larger. Then the names (placeNames).
function drawHandles(ctx) {
  const k = pixelRatio(), names = page.info.tugPoints.map((p) => p.name);
  const at = handlePlaces();
  const focus = page.drag ? names.indexOf(page.drag.point) : (page.hover ? page.hover.i : -1);
  at.forEach(([x, y], i) => {
    const room = Math.min(...at.map(([u, v], j) => (j === i ? Infinity : Math.hypot(u - x, v - y))));
    const r = i === focus ? (HANDLE + 2) * k : Math.max(4 * k, Math.min(HANDLE * k, room / 2 - 2 * k));
    if (i === focus) {
      ctx.beginPath();
      ctx.arc(x, y, r, 0, 2 * Math.PI);
      ctx.fillStyle = 'rgba(235, 35, 25, 0.45)';
      ctx.fill();
    }
    ctx.beginPath();
    ctx.arc(x, y, r, 0, 2 * Math.PI);
    ctx.lineWidth = 4 * k;
    ctx.strokeStyle = 'rgba(0, 0, 0, 0.8)';
    ctx.stroke();
    ctx.lineWidth = 2 * k;
    ctx.strokeStyle = '#fff';
    ctx.stroke();
    ctx.beginPath();
    ctx.arc(x, y, 2 * k, 0, 2 * Math.PI);
    ctx.fillStyle = 'rgb(235, 35, 25)';
    ctx.fill();
  });
  const named = names.length <= NAME_ALL ? names.map((_, i) => i) : [];
  if (focus >= 0) named.unshift(focus); // placed first: it always gets its place
  page.handleNames = placeNames(ctx, at, names, [...new Set(named)], focus, k);
}

const meets = (a, b) => a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];

// Each name in a white tag beside its handle: right, left, above or below,
// the first place clear of the other tags and handles and inside the
// canvas. A name with no clear place is left out (the pointer shows it),
// except the focused handle's, which is always drawn.
function placeNames(ctx, at, names, which, focus, k) {
  const font = 12 * k, pad = 3 * k, gap = (HANDLE + 5) * k;
  const taken = at.map(([x, y]) => [x - gap + 2 * k, y - gap + 2 * k, x + gap - 2 * k, y + gap - 2 * k]);
  const placed = [];
  ctx.save();
  ctx.font = `${font}px system-ui, sans-serif`;
  ctx.textBaseline = 'middle';
  for (const i of which) {
    const w = ctx.measureText(names[i]).width + 2 * pad, h = font + 2 * pad, [x, y] = at[i];
    const tries = [[x + gap, y - h / 2], [x - gap - w, y - h / 2], [x - w / 2, y - gap - h],
                   [x - w / 2, y + gap]].map(([bx, by]) => [bx, by, bx + w, by + h]);
    const clear = (b) => b[0] >= 0 && b[1] >= 0 && b[2] <= picture.width && b[3] <= picture.height &&
      !placed.some((p) => meets(p.box, b)) && !taken.some((t, j) => j !== i && meets(t, b));
    let box = tries.find(clear);
    if (!box && i === focus) box = tries[0];
    if (!box) continue;
    ctx.fillStyle = i === focus ? '#fff' : 'rgba(255, 255, 255, 0.9)';
    ctx.strokeStyle = 'rgba(0, 0, 0, 0.7)';
    ctx.lineWidth = k;
    ctx.beginPath();
    ctx.roundRect(box[0], box[1], w, h, 4 * k);
    ctx.fill();
    ctx.stroke();
    ctx.fillStyle = '#111';
    ctx.fillText(names[i], box[0] + pad, box[1] + h / 2);
    placed.push({ name: names[i], box });
  }
  ctx.restore();
  return placed;
}

async function loadSample(name) {
  const text = await (await fetch(`./samples/${name}.json`)).text();
  if (page.scene) page.scene.destroy();
  page.scene = page.library.loadScene(text, `${name}.json`);
  page.info = page.scene.info(); // what the scene is made of: fixed while it is loaded
  page.sample = name;
  page.lastReport = null;
  page.tugs = [];
  page.hover = null;
  page.view = fitSample(text, `${name}.json`);
  for (const clip of page.info.clips) page.scene.playClip(clip); // as scm-view does
  draw();
}

picture.addEventListener('pointerdown', (event) => {
  if (!page.scene) return;
  const [, , px, py] = toScene(event);
  const best = nearestHandle(px, py, event.pointerType === 'touch' ? GRAB_TOUCH : GRAB);
  if (best === null) return;
  page.drag = { point: page.info.tugPoints[best.i].name, pointerId: event.pointerId };
  page.hover = best;
  picture.setPointerCapture(event.pointerId);
  picture.classList.add('dragging');
  event.preventDefault();
  draw();
});

// Without a drag the pointer names the nearest handle and says, by the
// cursor, when one is near enough to grab.
function hoverAt(event) {
  const [, , px, py] = toScene(event);
  const best = nearestHandle(px, py, NAME_NEAR);
  picture.classList.toggle('grabbable', best !== null && best.d <= GRAB);
  const changed = (best ? best.i : -1) !== (page.hover ? page.hover.i : -1);
  page.hover = best;
  if (changed) draw();
}
picture.addEventListener('pointerleave', () => {
  if (page.drag || page.hover === null) return;
  page.hover = null;
  picture.classList.remove('grabbable');
  draw();
});

picture.addEventListener('pointermove', (event) => {
  if (page.scene && !page.drag) hoverAt(event);
  if (!page.drag || event.pointerId !== page.drag.pointerId) return;
  const [x, y] = toScene(event);
  try {
    if (play.checked && running()) {
      page.scene.requestTug(page.drag.point, x, y); // the next frame's step tugs
    } else {
      page.lastReport = { ...page.scene.tug(page.drag.point, x, y), point: page.drag.point };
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
  const info = page.info;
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
