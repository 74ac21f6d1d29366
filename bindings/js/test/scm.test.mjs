// The JavaScript binding against the WebAssembly build, with node's test
// runner: `node --test bindings/js/test/` (scripts/test runs it). The cases
// follow the C tests where they apply, and the native library is the
// reference: a drag gives the state `scm tug --json` gives, bit for bit, and
// tugs and steps of every sample give the states tests/record_outputs.c
// wrote (build/tests/outputs.txt).
//   SCM_WASM  the module (default build-wasm/bindings/js/libscm.wasm)
//   SCM_TOOL  the native scm tool (default build/src/cli/scm)
//   SCM_OUTPUTS  record_outputs' file (default build/tests/outputs.txt)
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { fileURLToPath, pathToFileURL } from 'node:url';
import path from 'node:path';

import { loadLibrary, ScmError, Scene, TUG_STOPS, describeStop } from '../scm.mjs';
import { bounds, fitView, diagramCells, diagramLabels } from '../draw.mjs';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../..');
const wasm = process.env.SCM_WASM ?? path.join(root, 'build-wasm/bindings/js/libscm.wasm');
const tool = process.env.SCM_TOOL ?? path.join(root, 'build/src/cli/scm');
const outputs = process.env.SCM_OUTPUTS ?? path.join(root, 'build/tests/outputs.txt');
const examples = path.join(root, 'examples');
const samples = readdirSync(examples).filter((f) => f.endsWith('.json')).sort();

const scm = await loadLibrary(pathToFileURL(wasm));
const sceneText = (name) => readFileSync(path.join(examples, name), 'utf8');
const load = (name) => scm.loadScene(sceneText(name), name);

function native(args) {
  // scm exits 1 when a tug stops short; its --json still says where it went.
  try {
    return JSON.parse(execFileSync(tool, args, { encoding: 'utf8' }));
  } catch (e) {
    if (e.stdout) return JSON.parse(e.stdout);
    throw e;
  }
}

function assertValidState(scene) {
  const { factors } = scene.state();
  const info = scene.info();
  factors.forEach((f, i) => {
    const sum = f.weights.reduce((a, b) => a + b, 0);
    assert.ok(Math.abs(sum - 1) < 1e-12, `${info.factors[i].name}: weights sum to ${sum}`);
    f.weights.forEach((w, s) => {
      assert.ok(w >= 0, `${info.factors[i].name}: weight ${w} < 0`);
      if (w > 0) {
        assert.ok(info.factors[i].simplices[f.simplex].includes(s),
                  `${info.factors[i].name}: symbol ${s} outside the owning simplex`);
      }
    });
  });
}

function assertRejects(fn, status, ...words) {
  assert.throws(fn, (e) => {
    assert.ok(e instanceof ScmError, `not an ScmError: ${e}`);
    assert.equal(e.status, status, e.message);
    for (const w of words) assert.ok(e.message.includes(w), `"${e.message}" lacks "${w}"`);
    return true;
  });
}

test('a tug\'s stop is said in words: the name and meaning scm_tug.h gives', () => {
  assert.deepEqual(TUG_STOPS.map((s) => s.name), ['converged', 'stalled', 'iteration_limit']);
  assert.match(describeStop(1), /^stalled: a local optimum short of the goal \(no feasible move/);
  assert.match(describeStop(2), /^iteration_limit: the step budget ran out/);
  assert.match(describeStop(7), /^stop 7: a reason this binding does not know/);
  // A stall as a drag makes one: the fern's tip far past its reach.
  const scene = load('fern.json');
  const r = scene.tug('tip', 4000, -4000);
  assert.equal(r.stop, 1);
  assert.match(describeStop(r.stop), /^stalled: /);
  scene.destroy();
});

// Text widths for a font of `size` pixels: the widths of node's missing
// canvas, from an average letter of `em` of the size (wide: every letter an
// m; narrow: DejaVu Sans's lowercase).
const measureAs = (em) => (text, size) => [...text].length * em * size;
const overlaps = (a, b) => a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];

test('no two names overlap in any factor\'s diagram of any sample', () => {
  // The web page's panel (360 x 480), the widget's (its default 300 x 400)
  // and a cramped one; fonts as wide as an m and as narrow as a lowercase
  // average.
  for (const name of samples) {
    const scene = load(name);
    const factors = scene.info().factors;
    for (const [w, h] of [[360, 480], [300, 400], [200, 240]]) {
      const cells = diagramCells(factors.length, [0, 0, w, h]);
      factors.forEach((factor, f) => {
        for (const em of [1.0, 0.6]) {
          const labels = diagramLabels(factor, cells[f], measureAs(em));
          const [cx, cy, cw, ch] = cells[f];
          labels.forEach((a, i) => {
            const where = `${name} ${factor.name} ${a.text} in ${w}x${h} at ${em} em`;
            assert.ok(a.box[0] >= cx && a.box[2] <= cx + cw && a.box[1] >= cy &&
                      a.box[3] <= cy + ch, `${where}: outside its cell`);
            assert.ok(a.size > 0 && a.size <= 11, `${where}: font ${a.size}`);
            if (w === 360 && em === 0.6) { // the page: readable, not shrunk to nothing
              assert.ok(a.size >= 7, `${where}: font ${a.size.toFixed(1)} px`);
            }
            labels.slice(0, i).forEach((b) => {
              assert.ok(!overlaps(a.box, b.box), `${where}: overlaps ${b.text} ` +
                        `(${a.box.map((v) => v.toFixed(1))} and ${b.box.map((v) => v.toFixed(1))})`);
            });
          });
        }
      });
    }
    scene.destroy();
  }
});

test('every sample loads, and says what it is made of as the native tool does', () => {
  for (const name of samples) {
    const scene = load(name);
    const info = scene.info();
    const ref = native(['info', path.join(examples, name), '--json']);
    assert.deepEqual(info.factors.map((f) => f.name), ref.factors.map((f) => f.name), name);
    assert.deepEqual(info.models, ref.models.map((m) => m.name), name);
    assert.deepEqual(info.tugPoints.map((p) => p.name), ref.tug_points.map((p) => p.name), name);
    for (const f of info.factors) {
      assert.equal(f.layout.length, f.symbols.length);
      for (const s of f.simplices) for (const v of s) assert.ok(v >= 0 && v < f.symbols.length);
    }
    assertValidState(scene);
    scene.destroy();
  }
});

test('a drag gives the native library\'s state bit for bit', () => {
  for (const name of samples) {
    const scene = load(name);
    const points = scene.info().tugPoints;
    if (points.length === 0) continue;
    const point = points[0].name;
    const [fx, fy] = scene.tugPointPositions()[0];
    const to = [fx + 30.5, fy - 20.25], moves = 12;
    for (let i = 1; i <= moves; i++) { // scm tug's equal moves, the same doubles
      scene.tug(point, fx + ((to[0] - fx) * i) / moves, fy + ((to[1] - fy) * i) / moves);
    }
    const ref = native(['tug', path.join(examples, name), '--point', point,
                        '--to', `${to[0]},${to[1]}`, '--steps', String(moves), '--json']);
    const info = scene.info();
    scene.state().factors.forEach((f, i) => {
      const refWeights = ref.state[info.factors[i].name].weights;
      info.factors[i].symbols.forEach((sym, s) => {
        assert.ok(Object.is(f.weights[s], refWeights[sym] ?? 0),
                  `${name} ${info.factors[i].name}:${sym} ${f.weights[s]} != ${refWeights[sym]}`);
      });
    });
    const p = scene.tugPointPositions()[0];
    assert.ok(Object.is(p[0], ref.point[0]) && Object.is(p[1], ref.point[1]), name);
    scene.destroy();
  }
});

test('tugs of every point and two seconds of steps equal record_outputs\' states', () => {
  // The state lines of tests/record_outputs.c's run, replayed here.
  const want = readFileSync(outputs, 'utf8').split('\n')
    .filter((l) => l.startsWith('== ') || l.startsWith('state ') || l.startsWith('t '));
  const got = [];
  for (const arg of ['arm', 'beach', 'bounce', 'cartoon', 'fern', 's1xs2', 'trapeze',
                     'walker', 'wheel']) {
    const name = `${arg}.json`;
    const scene = load(name);
    got.push(`== ${name}`, `state ${scene.state().spec}`);
    scene.info().tugPoints.forEach((p, i) => {
      const [x, y] = scene.tugPointPositions()[i];
      scene.tug(p.name, x + (3.0 / 7.0) * (1 + i), y - (1.0 / 3.0) * (1 + i));
      got.push(`state ${scene.state().spec}`);
    });
    for (const clip of scene.info().clips) scene.playClip(clip);
    const points = scene.info().tugPoints;
    const start = points.length ? scene.tugPointPositions()[0] : [0, 0];
    for (let frame = 1; frame <= 120; frame++) {
      if (points.length) {
        const a = frame / 20.0;
        scene.requestTug(points[0].name,
                         start[0] + 2.0 * (1.0 - (frame % 7) / 7.0) * (a - 3.0),
                         start[1] + (frame % 5) - 2.0);
      }
      scene.step(1.0 / 60.0);
      if (frame % 30 === 0) {
        const s = scene.state();
        got.push(`t ${fmt17(s.time)} state ${s.spec}`);
      }
    }
    scene.destroy();
  }
  assert.deepEqual(got, want);
});

// C's "%.17g", for the times record_outputs prints.
function fmt17(v) {
  let s = v.toPrecision(17);
  if (s.includes('e')) return s; // not reached by scene times
  if (s.includes('.')) s = s.replace(/0+$/, '').replace(/\.$/, '');
  return s;
}

test('locked factors do not move', () => {
  const scene = load('arm.json');
  const before = scene.state().factors;
  const info = scene.info();
  const shoulder = info.factors.findIndex((f) => f.name === 'shoulder');
  const [x, y] = scene.tugPointPositions()[0];
  scene.tug('hand', x - 40, y + 25, { locked: ['shoulder'] });
  const after = scene.state().factors;
  assert.deepEqual(after[shoulder], before[shoulder]);
  assert.notDeepEqual(after, before);
  assertValidState(scene);
});

test('the library\'s refusals are ScmErrors with its message, and change nothing', () => {
  const scene = load('arm.json');
  const before = scene.state();
  assertRejects(() => scene.tug('elbowx', 1, 2), 'SCM_ERR_UNKNOWN_NAME', "'elbowx'");
  assertRejects(() => scene.tug('hand', 1, 2, { locked: ['nope'] }), 'SCM_ERR_UNKNOWN_NAME', "'nope'");
  assertRejects(() => scene.tug('hand', NaN, 2), 'SCM_ERR_NOT_FINITE', 'x is NaN');
  assertRejects(() => scene.requestTug('hand', 1, Infinity), 'SCM_ERR_NOT_FINITE', 'y');
  assertRejects(() => scene.setSpec('elbow:e9=1'), 'SCM_ERR_UNKNOWN_NAME', "'e9'");
  assertRejects(() => scene.setSpec('elbow:e1=0.5'), 'SCM_ERR_NOT_IN_COMPLEX', 'sum to 0.5');
  assertRejects(() => scene.setSpec('elbow:e1=0.5,e3=0.5'), 'SCM_ERR_NOT_IN_COMPLEX', '{e1,e3}');
  assertRejects(() => scene.step(0), 'SCM_ERR_INVALID_ARGUMENT', 'dt 0 is not in (0, 1]');
  assertRejects(() => scene.step(2), 'SCM_ERR_INVALID_ARGUMENT', 'dt 2');
  assertRejects(() => scene.playClip('none'), 'SCM_ERR_UNKNOWN_NAME', "'none'");
  assert.deepEqual(scene.state(), before);
  assertRejects(() => scm.loadScene('{"factors": ', 'broken.json'), 'SCM_ERR_INVALID_ARGUMENT',
                'broken.json:1:');
  assertRejects(() => scm.loadScene('{"format": "libscm-scene"}', 'empty.json'),
                'SCM_ERR_INVALID_ARGUMENT', 'empty.json:1:1', "'version'");
  scene.destroy();
  assertRejects(() => scene.state(), 'SCM_ERR_INVALID_ARGUMENT', 'destroyed');
  assert.throws(() => scene.tug('hand', 1, 2, { locked: 'shoulder' }), TypeError);
});

test('the display list is whole: ops match points, groups balance, paints in range', () => {
  for (const name of samples) {
    const scene = load(name);
    const { items } = scene.render();
    assert.ok(items.length > 0, name);
    let depth = 0;
    for (const it of items) {
      if (it.kind === 'begin') depth++;
      else if (it.kind === 'end') depth--;
      else {
        const need = it.ops.reduce((n, op) => n + [2, 2, 6, 0][op], 0);
        assert.equal(it.points.length, need, `${name}: ops and points disagree`);
        for (const c of [it.fill, it.stroke]) if (c) for (const v of c) assert.ok(v >= 0 && v <= 1);
        assert.ok(['miter', 'round', 'bevel'].includes(it.join));
        assert.ok(['butt', 'round', 'square'].includes(it.cap));
        assert.ok(['nonzero', 'evenodd'].includes(it.fill_rule));
        assert.ok(it.opacity >= 0 && it.opacity <= 1);
      }
      assert.ok(depth >= 0, `${name}: a group ends that did not begin`);
    }
    assert.equal(depth, 0, `${name}: unbalanced groups`);
    const [s] = fitView(bounds(items), 640, 480);
    assert.ok(Number.isFinite(s) && s > 0);
    scene.destroy();
  }
});

test('saving and loading again gives the same state', () => {
  const scene = load('cartoon.json');
  const [x, y] = scene.tugPointPositions()[0];
  scene.tug(scene.info().tugPoints[0].name, x + 5, y - 3);
  const again = scm.loadScene(scene.save(), 'saved.json');
  assert.equal(again.state().spec, scene.state().spec);
  assert.ok(again instanceof Scene);
});

test('scenes are independent, and many can live at once', () => {
  const a = load('fern.json'), b = load('fern.json');
  const [x, y] = a.tugPointPositions()[0];
  a.tug('tip', x + 20, y - 60);
  assert.notEqual(a.state().spec, b.state().spec);
  const many = Array.from({ length: 50 }, () => load('trapeze.json'));
  for (const s of many) s.step(1 / 60);
  assert.equal(new Set(many.map((s) => s.state().spec)).size, 1);
  for (const s of [a, b, ...many]) s.destroy();
});
