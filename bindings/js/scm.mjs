// scm.mjs: libscm in JavaScript, through its WebAssembly build (libscm.wasm,
// made by scripts/web from the same C sources). An ES module with no
// dependencies: it runs in browsers and in node as it is.
//
//   import { loadLibrary } from './scm.mjs';
//   const scm = await loadLibrary(new URL('./libscm.wasm', import.meta.url));
//   const scene = scm.loadScene(jsonText, 'fern.json');
//   scene.tug('tip', 40, -170);          // one tug call, as scm_scene_tug
//   scene.state().spec;                  // "fern:s12=0.25,..."
//   scene.render().items;                // the display list (draw.mjs draws it)
//
// Every call that the library refuses throws an ScmError carrying the
// library's status name and message. Numbers cross as doubles written with 17
// significant digits, so states are the native library's bit for bit.

/** A refusal from libscm: `status` is the status name ("SCM_ERR_..."). */
/** scm_tug_stop's values in order (scm_tug.h, "Stops"): each stop's name
 * and what it means, for a status line or a log. */
export const TUG_STOPS = Object.freeze([
  Object.freeze({ name: 'converged', meaning: 'the goal reached (the residual within the tolerance)' }),
  Object.freeze({ name: 'stalled',
                  meaning: 'a local optimum short of the goal (no feasible move lowers the residual)' }),
  Object.freeze({ name: 'iteration_limit',
                  meaning: 'the step budget ran out short of the goal (max_iterations or max_face_moves)' }),
]);

/** A tug report's stop in words: "stalled: a local optimum short of the
 * goal (...)"; a number this binding does not know is said to be one. */
export function describeStop(stop) {
  const known = TUG_STOPS[stop];
  return known ? `${known.name}: ${known.meaning}`
    : `stop ${stop}: a reason this binding does not know (scm_tug_stop)`;
}

export class ScmError extends Error {
  constructor(status, message) {
    super(message);
    this.name = 'ScmError';
    this.status = status;
  }
}

// The few WASI calls the C runtime makes. The module is a reactor with no
// files: stdout and stderr go to the console, everything else is refused
// as a sandbox would refuse it (EBADF, ENOTCAPABLE).
function wasiImports(getMemory) {
  const EBADF = 8, ENOTCAPABLE = 76, OK = 0;
  const decoder = new TextDecoder();
  const lines = { 1: '', 2: '' };
  return {
    fd_write(fd, iovs, iovsLen, nwritten) {
      const view = new DataView(getMemory().buffer);
      let written = 0;
      for (let i = 0; i < iovsLen; i++) {
        const ptr = view.getUint32(iovs + 8 * i, true);
        const len = view.getUint32(iovs + 8 * i + 4, true);
        if (fd === 1 || fd === 2) {
          lines[fd] += decoder.decode(new Uint8Array(getMemory().buffer, ptr, len));
          let nl;
          while ((nl = lines[fd].indexOf('\n')) >= 0) {
            (fd === 1 ? console.log : console.error)(lines[fd].slice(0, nl));
            lines[fd] = lines[fd].slice(nl + 1);
          }
        }
        written += len;
      }
      view.setUint32(nwritten, written, true);
      return fd === 1 || fd === 2 ? OK : EBADF;
    },
    clock_time_get(id, precision, out) {
      const ns = BigInt(Math.round((globalThis.performance?.now() ?? Date.now()) * 1e6));
      new DataView(getMemory().buffer).setBigUint64(out, ns, true);
      return OK;
    },
    fd_close: () => EBADF,
    fd_seek: () => EBADF,
    fd_read: () => EBADF,
    fd_fdstat_get: () => EBADF,
    fd_fdstat_set_flags: () => EBADF,
    fd_prestat_get: () => EBADF, // no preopened folders
    fd_prestat_dir_name: () => EBADF,
    path_filestat_get: () => ENOTCAPABLE,
    path_open: () => ENOTCAPABLE,
    path_remove_directory: () => ENOTCAPABLE,
    path_rename: () => ENOTCAPABLE,
    path_unlink_file: () => ENOTCAPABLE,
    proc_exit(code) {
      throw new Error(`libscm.wasm exited with code ${code}`);
    },
  };
}

async function toModule(source) {
  if (source instanceof WebAssembly.Module) return source;
  if (source instanceof ArrayBuffer || ArrayBuffer.isView(source)) {
    return WebAssembly.compile(source);
  }
  if (typeof source === 'string' || source instanceof URL) {
    const url = source instanceof URL ? source : new URL(source, globalThis.location?.href);
    if (url.protocol === 'file:') {
      const { readFile } = await import('node:fs/promises');
      return WebAssembly.compile(await readFile(url));
    }
    source = await fetch(url);
  }
  if (typeof Response !== 'undefined' && source instanceof Response) {
    if (!source.ok) throw new Error(`libscm.wasm: HTTP ${source.status} for ${source.url}`);
    return WebAssembly.compile(await source.arrayBuffer());
  }
  throw new TypeError('loadLibrary: give the bytes, a URL, a Response or a WebAssembly.Module');
}

/**
 * Loads libscm.wasm. source: its bytes, a URL (http(s):, or file: in node),
 * a fetch Response, or a compiled WebAssembly.Module.
 */
export async function loadLibrary(source) {
  const module = await toModule(source);
  let memory = null;
  const instance = await WebAssembly.instantiate(module, {
    wasi_snapshot_preview1: wasiImports(() => memory),
  });
  memory = instance.exports.memory;
  instance.exports._initialize();
  return new Library(instance.exports, memory);
}

const encoder = new TextEncoder();
const decoder = new TextDecoder();

/** The loaded library: makes scenes. */
export class Library {
  constructor(exports, memory) {
    this._x = exports;
    this._memory = memory;
  }

  /** Size of the module's memory in bytes (it grows as scenes need). */
  get memoryBytes() {
    return this._memory.buffer.byteLength;
  }

  // A NUL-terminated copy of text in the module's memory; free it after.
  _string(text) {
    const bytes = encoder.encode(String(text));
    const ptr = this._x.scm_js_alloc(bytes.length + 1);
    if (ptr === 0) throw new ScmError('SCM_ERR_NO_MEMORY', 'out of memory');
    const view = new Uint8Array(this._memory.buffer, ptr, bytes.length + 1);
    view.set(bytes);
    view[bytes.length] = 0;
    return [ptr, bytes.length];
  }

  // Calls fn with the strings copied in, reads and frees the JSON result,
  // throws the library's refusal.
  _call(fn, args, strings = []) {
    const copies = strings.map((s) => this._string(s));
    try {
      const ptr = fn(...args(copies));
      if (ptr === 0) throw new ScmError('SCM_ERR_NO_MEMORY', 'out of memory');
      const bytes = new Uint8Array(this._memory.buffer, ptr);
      const end = bytes.indexOf(0);
      const text = decoder.decode(bytes.subarray(0, end));
      this._x.scm_js_free(ptr);
      const result = JSON.parse(text);
      if (!result.ok) throw new ScmError(result.status, result.message);
      return result;
    } finally {
      for (const [p] of copies) this._x.scm_js_free(p);
    }
  }

  /** A scene from a scene file's text (docs/format.md); name is for messages. */
  loadScene(text, name = 'scene') {
    const r = this._call(this._x.scm_js_load, ([[t, n], [nm]]) => [t, n, nm], [text, name]);
    return new Scene(this, r.handle);
  }
}

function checkNumber(what, v) {
  if (typeof v !== 'number' || !Number.isFinite(v)) {
    throw new ScmError('SCM_ERR_NOT_FINITE', `${what} is ${v}, not a finite number`);
  }
  return v;
}

/** A scene: factors, models, tug points, behaviours, clips (scm_scene.h). */
export class Scene {
  constructor(library, handle) {
    this._lib = library;
    this._h = handle;
    this._info = null;
  }

  _handle() {
    if (this._h === 0) throw new ScmError('SCM_ERR_INVALID_ARGUMENT', 'the scene was destroyed');
    return this._h;
  }

  _call(name, args = [], strings = []) {
    const h = this._handle();
    return this._lib._call(this._lib._x[name], (copies) => [h, ...args(copies)], strings);
  }

  /** Frees the scene's memory; the object is unusable afterwards. */
  destroy() {
    if (this._h !== 0) this._lib._x.scm_js_destroy(this._h);
    this._h = 0;
  }

  /** What the scene is made of: factors (symbols, simplices, a diagram
   * layout), models, tug points, behaviours, clips. */
  info() {
    if (this._info === null) {
      const { factors, models, tug_points, behaviors, clips } = this._call('scm_js_info', () => []);
      this._info = { factors, models, tugPoints: tug_points, behaviors, clips };
    }
    return this._info;
  }

  /** The state: its spec, the scene time, and per factor the owning simplex
   * and the weights of every symbol. */
  state() {
    const { spec, time, factors } = this._call('scm_js_state', () => []);
    return { spec, time, factors };
  }

  /** Sets factors from a spec ("factor:symbol=weight,...;factor2:..."). */
  setSpec(spec) {
    this._call('scm_js_set_spec', ([[s]]) => [s], [spec]);
  }

  /** Advances time by dt seconds (0 < dt <= 1): clips, behaviours, requested tugs. */
  step(dt) {
    this._call('scm_js_step', () => [checkNumber('dt', dt)]);
  }

  /** Plays the file's clip named name from now (looping unless loop is
   * false: then it holds its last key); returns the player's index. */
  playClip(name, { loop = true } = {}) {
    return this._call('scm_js_play_clip', ([[n]]) => [n, loop ? 1 : 0], [name]).player;
  }

  /** Where every tug point is now: [[x, y], ...] in tug point order. */
  tugPointPositions() {
    return this._call('scm_js_tug_positions', () => []).points;
  }

  /** Tugs a named point toward (x, y) now (scm_scene_tug); locked: factor
   * names that must not move. Returns the report (stop: 0 reached, else
   * the reason as scm_tug_stop; describeStop says it in words). */
  tug(point, x, y, { locked = [] } = {}) {
    checkNumber('x', x);
    checkNumber('y', y);
    if (!Array.isArray(locked)) throw new TypeError('tug: locked must be an array of factor names');
    const r = this._call('scm_js_tug', ([[p], [l]]) => [p, x, y, l], [point, locked.join('\n')]);
    const k = r.report;
    return {
      stop: k.stop,
      residualBefore: k.residual_before,
      residualAfter: k.residual_after,
      steps: k.steps,
      zonesEntered: k.zones_entered,
      restarts: k.restarts,
      onBoundary: k.on_boundary,
    };
  }

  /** Queues a tug for the next step (how a drag feeds a scene whose
   * behaviours run every frame). */
  requestTug(point, x, y) {
    checkNumber('x', x);
    checkNumber('y', y);
    this._call('scm_js_request_tug', ([[p]]) => [p, x, y], [point]);
  }

  /** The display list (scm_scene_render) as plain objects; draw.mjs paints it. */
  render() {
    return { items: this._call('scm_js_render', () => []).items };
  }

  /** The scene file's text with the current state (scm_file_write). */
  save() {
    return this._call('scm_js_save', () => []).text;
  }
}
