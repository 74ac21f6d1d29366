// draw.mjs: paints libscm's display list and state-space diagrams on a
// Canvas2D context, by the rules scm_cairo_draw follows (scm_graphic.h,
// "How a host paints the list"). Shared by the web player (examples/web)
// and the Jupyter widget (scm.Widget); it needs nothing but a canvas.

const OP_MOVE = 0, OP_LINE = 1, OP_CURVE = 2, OP_CLOSE = 3;

function rgba(c, alpha = 1) {
  const [r, g, b, a] = c;
  const byte = (v) => Math.round(Math.min(1, Math.max(0, v)) * 255);
  return `rgba(${byte(r)}, ${byte(g)}, ${byte(b)}, ${Math.min(1, Math.max(0, a * alpha))})`;
}

function tracePath(item) {
  const p = new Path2D();
  const pts = item.points;
  let k = 0;
  for (const op of item.ops) {
    if (op === OP_MOVE) {
      p.moveTo(pts[k], pts[k + 1]);
      k += 2;
    } else if (op === OP_LINE) {
      p.lineTo(pts[k], pts[k + 1]);
      k += 2;
    } else if (op === OP_CURVE) {
      p.bezierCurveTo(pts[k], pts[k + 1], pts[k + 2], pts[k + 3], pts[k + 4], pts[k + 5]);
      k += 6;
    } else if (op === OP_CLOSE) {
      p.closePath();
    }
  }
  return p;
}

// Canvas gradients only pad. Repeat and reflect are drawn by stretching the
// gradient over PERIODS copies of its stops (the pattern then pads beyond
// them, far outside any sane picture).
const PERIODS = 9;

function canvasGradient(ctx, g, alpha) {
  const extend = g.extend;
  const copies = extend === 'pad' ? 1 : PERIODS;
  let grad;
  if (g.kind === 'linear') {
    const [x1, y1, x2, y2] = g.points;
    const dx = x2 - x1, dy = y2 - y1, before = Math.floor(copies / 2);
    grad = ctx.createLinearGradient(x1 - before * dx, y1 - before * dy,
                                    x1 + (copies - before) * dx, y1 + (copies - before) * dy);
    addStops(grad, g.stops, copies, before, extend, alpha);
  } else {
    const [cx, cy, r, fx, fy, fr] = g.points;
    // From the focal circle outward: copies only extend past the outer one.
    grad = ctx.createRadialGradient(fx, fy, fr, cx, cy, fr + copies * (r - fr));
    addStops(grad, g.stops, copies, 0, extend, alpha);
  }
  return grad;
}

function addStops(grad, stops, copies, before, extend, alpha) {
  for (let c = 0; c < copies; c++) {
    const reflect = extend === 'reflect' && (c - before) % 2 !== 0;
    const ordered = reflect ? [...stops].reverse() : stops;
    for (const [offset, r, g, b, a] of ordered) {
      const o = reflect ? 1 - offset : offset;
      grad.addColorStop(Math.min(1, Math.max(0, (c + o) / copies)), rgba([r, g, b, a], alpha));
    }
  }
}

function paint(ctx, item, which, alpha) {
  const gradient = item[which + '_gradient'];
  return gradient ? canvasGradient(ctx, gradient, alpha) : rgba(item[which], alpha);
}

// Fill, then stroke, with alpha multiplying both paints.
function fillAndStroke(ctx, item, path, alpha) {
  if (item.fill) {
    ctx.fillStyle = paint(ctx, item, 'fill', alpha);
    ctx.fill(path, item.fill_rule === 'evenodd' ? 'evenodd' : 'nonzero');
  }
  if (item.stroke && item.width > 0) {
    ctx.strokeStyle = paint(ctx, item, 'stroke', alpha);
    ctx.lineWidth = item.width;
    ctx.lineJoin = item.join;
    ctx.lineCap = item.cap;
    ctx.miterLimit = item.miter_limit;
    ctx.setLineDash(item.dashes.length ? item.dashes : []);
    ctx.lineDashOffset = item.dash_offset;
    ctx.stroke(path);
  }
}

// An offscreen layer the size of ctx's canvas, with ctx's transform.
function layerLike(ctx) {
  const w = ctx.canvas.width, h = ctx.canvas.height;
  const canvas = typeof OffscreenCanvas !== 'undefined'
    ? new OffscreenCanvas(w, h)
    : Object.assign(document.createElement('canvas'), { width: w, height: h });
  const layer = canvas.getContext('2d');
  layer.setTransform(ctx.getTransform());
  return layer;
}

function composite(ctx, layer, opacity) {
  ctx.save();
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.globalAlpha = opacity;
  ctx.drawImage(layer.canvas, 0, 0);
  ctx.restore();
}

/**
 * Paints items (Scene.render().items, or the widget's copy) on ctx, whose
 * transform maps scene coordinates to the canvas. A path with both fill and
 * stroke and an opacity below 1 is drawn opaque offscreen and composited
 * (the stroke's inner half does not darken the fill); groups are drawn on a
 * transparent layer composited with the group's opacity.
 */
export function drawDisplayList(ctx, items) {
  const stack = [{ ctx, opacity: 1 }];
  for (const item of items) {
    const top = stack[stack.length - 1].ctx;
    if (item.kind === 'begin') {
      stack.push({ ctx: layerLike(top), opacity: item.opacity });
    } else if (item.kind === 'end') {
      if (stack.length > 1) {
        const done = stack.pop();
        composite(stack[stack.length - 1].ctx, done.ctx, done.opacity);
      }
    } else {
      const path = tracePath(item);
      const both = item.fill && item.stroke && item.width > 0;
      if (both && item.opacity < 1) {
        const layer = layerLike(top);
        fillAndStroke(layer, item, path, 1);
        composite(top, layer, item.opacity);
      } else {
        fillAndStroke(top, item, path, item.opacity);
      }
    }
  }
  while (stack.length > 1) { // an unbalanced list: finish what was begun
    const done = stack.pop();
    composite(stack[stack.length - 1].ctx, done.ctx, done.opacity);
  }
}

/** The box [x0, y0, x1, y1] of every point of items (control points
 * included), grown by half of each stroke's width; null when empty. */
export function bounds(items) {
  let box = null;
  for (const item of items) {
    if (item.kind !== 'path') continue;
    const grow = item.stroke ? item.width / 2 : 0;
    for (let k = 0; k + 1 < item.points.length; k += 2) {
      const x = item.points[k], y = item.points[k + 1];
      if (box === null) box = [x - grow, y - grow, x + grow, y + grow];
      box[0] = Math.min(box[0], x - grow);
      box[1] = Math.min(box[1], y - grow);
      box[2] = Math.max(box[2], x + grow);
      box[3] = Math.max(box[3], y + grow);
    }
  }
  return box;
}

/** The transform [scale, tx, ty] that fits box into a w x h canvas with a
 * margin (a fraction of the smaller side). */
export function fitView(box, w, h, margin = 0.06) {
  if (box === null) return [1, w / 2, h / 2];
  const pad = margin * Math.min(w, h);
  const bw = Math.max(box[2] - box[0], 1e-9), bh = Math.max(box[3] - box[1], 1e-9);
  const s = Math.min((w - 2 * pad) / bw, (h - 2 * pad) / bh);
  return [s, w / 2 - s * (box[0] + box[2]) / 2, h / 2 - s * (box[1] + box[3]) / 2];
}

// ---- state-space diagrams ------------------------------------------------

function hullOrder(pos, symbols) {
  const cx = symbols.reduce((a, s) => a + pos[s][0], 0) / symbols.length;
  const cy = symbols.reduce((a, s) => a + pos[s][1], 0) / symbols.length;
  return [...symbols].sort((a, b) =>
    Math.atan2(pos[a][1] - cy, pos[a][0] - cx) - Math.atan2(pos[b][1] - cy, pos[b][0] - cx));
}

// The label box scm_complex_layout keeps clear for each symbol (its dot
// above its name): SCM_LAYOUT_LABEL_HEIGHT and SCM_LAYOUT_LABEL_CHAR of
// scm_complex.h, in the layout's units.
export const LABEL_HEIGHT = 0.35, LABEL_CHAR = 0.22;
const MAX_FONT = 11, TITLE = 16, PAD = 6; // pixels

function labelBox([x, y], name) {
  const w = Math.max(2, [...name].length) * LABEL_CHAR; // code points, as the library counts
  return [x - w / 2, y - LABEL_HEIGHT / 4, x + w / 2, y + 1.25 * LABEL_HEIGHT];
}

/** A factor's diagram fitted into a cell [x, y, w, h] below its title:
 * { scale (pixels per layout unit), positions (each symbol's, pixels),
 * boxes (each symbol's label box, [x0, y0, x1, y1] pixels) }. The boxes,
 * not only the dots, are fitted, so no name leaves the cell. */
export function diagramFit(factor, cell) {
  const [x, y, w, h] = cell;
  const boxes = factor.layout.map((p, i) => labelBox(p, factor.symbols[i]));
  const lo = [Math.min(...boxes.map((b) => b[0])), Math.min(...boxes.map((b) => b[1]))];
  const hi = [Math.max(...boxes.map((b) => b[2])), Math.max(...boxes.map((b) => b[3]))];
  const aw = Math.max(0, w - 2 * PAD), ah = Math.max(0, h - TITLE - 2 * PAD);
  const scale = Math.min(aw / Math.max(hi[0] - lo[0], 1e-9), ah / Math.max(hi[1] - lo[1], 1e-9));
  const ox = x + PAD + (aw - scale * (hi[0] - lo[0])) / 2 - scale * lo[0];
  const oy = y + TITLE + PAD + (ah - scale * (hi[1] - lo[1])) / 2 - scale * lo[1];
  const at = ([px, py]) => [ox + scale * px, oy + scale * py];
  return { scale, positions: factor.layout.map(at),
           boxes: boxes.map((b) => [...at([b[0], b[1]]), ...at([b[2], b[3]])]) };
}

/** Where each symbol of a factor sits in a cell [x, y, w, h], in pixels. */
export function diagramPositions(factor, cell) {
  return diagramFit(factor, cell).positions;
}

/** Where each symbol's name is written in a cell: { text, size (font
 * pixels), x, baseline, box: [x0, y0, x1, y1] the text's }, measure(text,
 * size) giving a text's width in pixels. The font is the largest that
 * fits a label box (at most 11 px); a name wider than its box is written
 * smaller, so each label stays in its box and no two overlap. */
export function diagramLabels(factor, cell, measure) {
  const fit = diagramFit(factor, cell);
  const font = Math.min(MAX_FONT, fit.scale * LABEL_HEIGHT);
  return factor.symbols.map((text, i) => {
    const [x0, , x1] = fit.boxes[i], room = x1 - x0;
    let size = font, wide = measure(text, size);
    for (let k = 0; k < 4 && wide > room; k++) { // widths are nearly linear in the size
      size *= (room / wide) * 0.999;
      wide = measure(text, size);
    }
    const [px, py] = fit.positions[i], top = py + (fit.scale * LABEL_HEIGHT) / 4;
    return { text, size, x: px - wide / 2, baseline: top + 0.76 * size,
             box: [px - wide / 2, top, px + wide / 2, top + size] };
  });
}

/** The cells of a panel [x, y, w, h] for n factors (two columns past six). */
export function diagramCells(n, panel) {
  const [x, y, w, h] = panel, cols = n > 6 ? 2 : 1, rows = Math.max(1, Math.ceil(n / cols));
  return Array.from({ length: n }, (_, i) =>
    [x + (w * (i % cols)) / cols, y + (h * Math.floor(i / cols)) / rows, w / cols, h / rows]);
}

// A factor's labels for a cell, measured once: a host that draws every
// frame passes the same factor objects (its info()), whose names and layout
// do not change.
const labelCache = new WeakMap();
function cachedLabels(factor, cell, measure) {
  const key = cell.join(' '), hit = labelCache.get(factor);
  if (hit && hit.key === key) return hit.labels;
  const labels = diagramLabels(factor, cell, measure);
  labelCache.set(factor, { key, labels });
  return labels;
}

/**
 * Draws every factor's complex in its cell: simplices as light polygons,
 * edges, symbols with their names below them (diagramLabels: never two
 * overlapping; left out past 24 symbols), the owning simplex darker, and the
 * state as a red dot at the weighted sum of the symbols' places (as scm-view).
 */
export function drawDiagrams(ctx, factors, states, panel) {
  const cells = diagramCells(factors.length, panel);
  const FONT = `${MAX_FONT}px sans-serif`;
  const measure = (text, size) => {
    ctx.font = `${size}px sans-serif`;
    return ctx.measureText(text).width;
  };
  ctx.save();
  ctx.font = FONT;
  ctx.textAlign = 'left';
  ctx.textBaseline = 'alphabetic';
  factors.forEach((factor, f) => {
    const pos = diagramPositions(factor, cells[f]);
    const state = states[f];
    ctx.fillStyle = '#333';
    ctx.fillText(factor.name, cells[f][0] + 6, cells[f][1] + 12);
    factor.simplices.forEach((simplex, s) => {
      const owner = state && state.simplex === s;
      if (simplex.length >= 3) {
        const order = hullOrder(pos, simplex);
        ctx.beginPath();
        order.forEach((sym, i) => (i ? ctx.lineTo : ctx.moveTo).call(ctx, ...pos[sym]));
        ctx.closePath();
        ctx.fillStyle = owner ? 'rgba(70, 120, 200, 0.35)' : 'rgba(70, 120, 200, 0.12)';
        ctx.fill();
      }
      ctx.strokeStyle = owner ? '#2a5599' : '#8aa';
      ctx.lineWidth = owner ? 2 : 1;
      for (let a = 0; a < simplex.length; a++) {
        for (let b = a + 1; b < simplex.length; b++) {
          ctx.beginPath();
          ctx.moveTo(...pos[simplex[a]]);
          ctx.lineTo(...pos[simplex[b]]);
          ctx.stroke();
        }
      }
    });
    factor.symbols.forEach((name, i) => {
      ctx.fillStyle = '#2a5599';
      ctx.beginPath();
      ctx.arc(pos[i][0], pos[i][1], 2.5, 0, 2 * Math.PI);
      ctx.fill();
    });
    if (factor.symbols.length <= 24) {
      ctx.fillStyle = '#444';
      ctx.strokeStyle = 'rgba(255, 255, 255, 0.85)'; // a halo: the name reads over the edges
      ctx.lineWidth = 2.5;
      ctx.lineJoin = 'round';
      for (const label of cachedLabels(factor, cells[f], measure)) {
        ctx.font = `${label.size}px sans-serif`;
        ctx.strokeText(label.text, label.x, label.baseline);
        ctx.fillText(label.text, label.x, label.baseline);
      }
      ctx.font = FONT;
    }
    if (state) {
      let dx = 0, dy = 0;
      state.weights.forEach((w, i) => { dx += w * pos[i][0]; dy += w * pos[i][1]; });
      ctx.fillStyle = '#d22';
      ctx.beginPath();
      ctx.arc(dx, dy, 5, 0, 2 * Math.PI);
      ctx.fill();
    }
  });
  ctx.restore();
}
