// Type-checked by scripts/test (tsc --strict --noEmit): the declarations in
// scm.d.ts describe how the binding is used.
import { describeStop, loadLibrary, ScmError, Scene, SceneState, TUG_STOPS, TugReport } from '../scm';

export async function drag(wasm: URL, text: string): Promise<SceneState> {
  const scm = await loadLibrary(wasm);
  const scene: Scene = scm.loadScene(text, 'fern.json');
  const [x, y] = scene.tugPointPositions()[0];
  const report: TugReport = scene.tug(scene.info().tugPoints[0].name, x + 10, y - 10, {
    locked: [],
  });
  for (const item of scene.render().items) {
    if (item.kind === 'path' && item.fill_gradient !== null) {
      console.log(item.fill_gradient.stops.length, item.fill_rule, describeStop(report.stop),
                  TUG_STOPS[report.stop].name);
    }
  }
  try {
    scene.step(0.1);
  } catch (e) {
    if (e instanceof ScmError) console.log(e.status, e.message);
  }
  const state = scene.state();
  scene.destroy();
  return state;
}
