// widget.mjs: scm.Widget's front end (anywidget), drawn by draw.mjs, which
// scm/widget.py puts before this file in the one module anywidget loads.
// The scene lives in Python: a drag sends {type: "tug", point, x, y} and
// Python tugs through the C library, then syncs the new picture back
// (revision counts the updates). While one tug is on its way, newer mouse
// positions replace each other, so a slow kernel gets the latest only.

function render({ model, el }) {
  const root = document.createElement('div');
  root.style.cssText = 'display:flex;gap:8px;flex-wrap:wrap;font:12px sans-serif';
  const picture = document.createElement('canvas');
  const diagram = document.createElement('canvas');
  const status = document.createElement('div');
  status.style.cssText = 'font-family:monospace;white-space:pre-wrap;word-break:break-all;width:100%';
  for (const c of [picture, diagram]) c.style.cssText = 'border:1px solid #ccc;background:#fff;touch-action:none';
  root.append(picture, diagram, status);
  el.append(root);

  let drag = null, inFlight = false, pending = null;

  function size() {
    picture.width = model.get('width');
    picture.height = model.get('height');
    diagram.width = Math.round(model.get('width') / 2);
    diagram.height = model.get('height');
  }

  function draw() {
    const [s, tx, ty] = model.get('view');
    const ctx = picture.getContext('2d');
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, picture.width, picture.height);
    ctx.setTransform(s, 0, 0, s, tx, ty);
    drawDisplayList(ctx, model.get('items'));
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    for (const p of model.get('points')) {
      ctx.beginPath();
      ctx.arc(s * p.x + tx, s * p.y + ty, 6, 0, 2 * Math.PI);
      ctx.fillStyle = drag && drag.point === p.name ? 'rgba(220,30,30,0.9)' : 'rgba(220,30,30,0.55)';
      ctx.fill();
    }
    const dctx = diagram.getContext('2d');
    dctx.clearRect(0, 0, diagram.width, diagram.height);
    drawDiagrams(dctx, model.get('factors'), model.get('states'), [0, 0, diagram.width, diagram.height]);
    const error = model.get('error');
    status.style.color = error ? '#b00' : '#222';
    status.textContent = error || model.get('spec');
  }

  function toScene(event) {
    const r = picture.getBoundingClientRect(), [s, tx, ty] = model.get('view');
    const px = ((event.clientX - r.left) * picture.width) / r.width;
    const py = ((event.clientY - r.top) * picture.height) / r.height;
    return [(px - tx) / s, (py - ty) / s, px, py];
  }

  function send() {
    if (inFlight || pending === null) return;
    model.send({ type: 'tug', point: pending[0], x: pending[1], y: pending[2] });
    pending = null;
    inFlight = true;
  }

  picture.addEventListener('pointerdown', (event) => {
    const [, , px, py] = toScene(event), [s, tx, ty] = model.get('view');
    const scale = picture.width / picture.getBoundingClientRect().width;
    let best = null;
    for (const p of model.get('points')) {
      const d = Math.hypot(s * p.x + tx - px, s * p.y + ty - py) / scale;
      if (d <= 16 && (best === null || d < best.d)) best = { d, name: p.name };
    }
    if (best === null) return;
    drag = { point: best.name, pointerId: event.pointerId };
    picture.setPointerCapture(event.pointerId);
    event.preventDefault();
    draw();
  });
  picture.addEventListener('pointermove', (event) => {
    if (!drag || event.pointerId !== drag.pointerId) return;
    const [x, y] = toScene(event);
    pending = [drag.point, x, y];
    send();
  });
  const end = (event) => {
    if (!drag || event.pointerId !== drag.pointerId) return;
    drag = null;
    draw();
  };
  picture.addEventListener('pointerup', end);
  picture.addEventListener('pointercancel', end);

  const redraw = () => draw();
  const resize = () => { size(); draw(); };
  const updated = () => { inFlight = false; draw(); send(); };
  model.on('change:revision', updated);
  model.on('change:view', redraw);
  model.on('change:width', resize);
  model.on('change:height', resize);
  size();
  draw();
  return () => {
    model.off('change:revision', updated);
    model.off('change:view', redraw);
    model.off('change:width', resize);
    model.off('change:height', resize);
  };
}

export default { render };
