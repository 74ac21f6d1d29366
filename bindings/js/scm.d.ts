// TypeScript declarations for scm.mjs (libscm through WebAssembly).

/** A refusal from libscm; status is its name, e.g. "SCM_ERR_UNKNOWN_NAME". */
/** scm_tug_stop's values in order: each stop's name and meaning. */
export const TUG_STOPS: readonly { readonly name: string; readonly meaning: string }[];
/** A tug report's stop in words, e.g. "stalled: a local optimum short of the goal (...)". */
export function describeStop(stop: number): string;

export class ScmError extends Error {
  readonly status: string;
  constructor(status: string, message: string);
}

/** Loads libscm.wasm from its bytes, a URL, a fetch Response or a compiled module. */
export function loadLibrary(
  source: ArrayBuffer | ArrayBufferView | URL | string | Response | WebAssembly.Module,
): Promise<Library>;

export class Library {
  /** The module's memory size in bytes. */
  readonly memoryBytes: number;
  /** A scene from a scene file's text (docs/format.md); name appears in messages. */
  loadScene(text: string, name?: string): Scene;
}

export interface FactorInfo {
  name: string;
  symbols: string[];
  /** Each simplex as symbol indices. */
  simplices: number[][];
  /** Where each symbol sits in the state-space diagram (in units of an edge; label boxes apart, scm_complex_layout). */
  layout: [number, number][];
}

export interface SceneInfo {
  factors: FactorInfo[];
  models: string[];
  tugPoints: { name: string; model: string }[];
  behaviors: string[];
  clips: string[];
}

export interface FactorState {
  /** The owning simplex's index. */
  simplex: number;
  /** One weight per symbol of the factor (zero outside the simplex). */
  weights: number[];
}

export interface SceneState {
  spec: string;
  time: number;
  factors: FactorState[];
}

export interface TugReport {
  /** 0: reached the goal; else why it stopped (scm_tug_stop; describeStop says it in words). */
  stop: number;
  residualBefore: number;
  residualAfter: number;
  steps: number;
  zonesEntered: number;
  restarts: number;
  onBoundary: boolean;
}

export type DisplayItem =
  | { kind: 'begin'; opacity: number }
  | { kind: 'end' }
  | {
      kind: 'path';
      /** The scene model, or -1. */
      model: number;
      /** 0 move, 1 line, 2 curve (3 points), 3 close. */
      ops: number[];
      /** Absolute x, y pairs. */
      points: number[];
      fill: [number, number, number, number] | null;
      fill_gradient: DisplayGradient | null;
      stroke: [number, number, number, number] | null;
      stroke_gradient: DisplayGradient | null;
      width: number;
      join: 'miter' | 'round' | 'bevel';
      cap: 'butt' | 'round' | 'square';
      miter_limit: number;
      fill_rule: 'nonzero' | 'evenodd';
      dashes: number[];
      dash_offset: number;
      opacity: number;
    };

export interface DisplayGradient {
  kind: 'linear' | 'radial';
  extend: 'pad' | 'repeat' | 'reflect';
  /** x1, y1, x2, y2; or cx, cy, r, fx, fy, fr. */
  points: number[];
  /** offset, r, g, b, a */
  stops: [number, number, number, number, number][];
}

export class Scene {
  destroy(): void;
  info(): SceneInfo;
  state(): SceneState;
  setSpec(spec: string): void;
  step(dt: number): void;
  playClip(name: string, options?: { loop?: boolean }): number;
  tugPointPositions(): [number, number][];
  tug(point: string, x: number, y: number, options?: { locked?: string[] }): TugReport;
  requestTug(point: string, x: number, y: number): void;
  render(): { items: DisplayItem[] };
  save(): string;
}
