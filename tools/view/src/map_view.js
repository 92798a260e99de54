// The map at the selected tick, as SVG in the map frame (metres, y up): lanelets, the route, the
// path driven so far coloured by the behavior in control, the ego with its corridor and
// trajectory, the other objects with their predictions.
import { corridorAt, trajectoryAt, predictionOf, selectedLeaf, behaviorColor } from './model.js';

const SVG = 'http://www.w3.org/2000/svg';

function el(name, attrs = {}, parent = null) {
  const e = document.createElementNS(SVG, name);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, String(v));
  if (parent) parent.appendChild(e);
  return e;
}

/** "x,y x,y ..." of a flat [x, y, x, y, ...] array. */
function flatPoints(flat) {
  const out = [];
  for (let i = 0; i + 1 < flat.length; i += 2) out.push(`${flat[i]},${flat[i + 1]}`);
  return out.join(' ');
}

function pairPoints(pairs) {
  return pairs.map((p) => `${p[0]},${p[1]}`).join(' ');
}

function box(x, y, yaw, length, width) {
  const c = Math.cos(yaw);
  const s = Math.sin(yaw);
  const corners = [[length / 2, width / 2], [length / 2, -width / 2], [-length / 2, -width / 2], [-length / 2, width / 2]];
  return corners.map(([u, v]) => `${x + u * c - v * s},${y + u * s + v * c}`).join(' ');
}

export class MapView {
  constructor(container, data, nodes) {
    this.data = data;
    this.nodes = nodes;
    this.ticks = data.ticks;
    this.span = 160; // metres across when following the ego
    this.follow = true;
    this.svg = el('svg', { class: 'map', id: 'map-svg', preserveAspectRatio: 'xMidYMid meet' });
    container.appendChild(this.svg);
    this.world = el('g', { transform: 'scale(1,-1)' }, this.svg);
    this.drawStatic();
    this.dynamic = el('g', { class: 'dynamic' }, this.world);
    this.svg.addEventListener('wheel', (event) => {
      event.preventDefault();
      this.span = Math.min(5000, Math.max(20, this.span * (event.deltaY > 0 ? 1.2 : 1 / 1.2)));
      this.updateView();
    }, { passive: false });
  }

  drawStatic() {
    const map = this.data.map;
    const layer = el('g', { class: 'lanelets' }, this.world);
    this.bounds = null;
    const grow = (x, y) => {
      if (!this.bounds) this.bounds = { minX: x, maxX: x, minY: y, maxY: y };
      this.bounds.minX = Math.min(this.bounds.minX, x);
      this.bounds.maxX = Math.max(this.bounds.maxX, x);
      this.bounds.minY = Math.min(this.bounds.minY, y);
      this.bounds.maxY = Math.max(this.bounds.maxY, y);
    };
    if (map) {
      const route = new Set(map.route || []);
      for (const area of map.areas || []) {
        for (const ring of area.outer || []) el('polygon', { class: `area ${area.subtype}`, points: flatPoints(ring) }, layer);
      }
      for (const l of map.lanelets || []) {
        const right = [];
        for (let i = l.right.length - 2; i >= 0; i -= 2) right.push(l.right[i], l.right[i + 1]);
        const outline = l.left.concat(right);
        for (let i = 0; i + 1 < outline.length; i += 2) grow(outline[i], outline[i + 1]);
        const cls = ['lanelet', l.subtype || 'road'];
        if (route.has(l.id)) cls.push('route');
        el('polygon', { class: cls.join(' '), points: flatPoints(outline), 'data-id': l.id }, layer);
      }
    }
    for (const t of this.ticks) if (t.ego) grow(t.ego.x, t.ego.y);
    this.driven = el('g', { class: 'driven' }, this.world);
  }

  /** The path driven up to tick i, one polyline per run of the same behavior. */
  drawDriven(i) {
    this.driven.textContent = '';
    let run = [];
    let leaf = null;
    const flush = () => {
      if (run.length > 1) {
        el('polyline', { class: 'driven-run', points: pairPoints(run), stroke: behaviorColor(this.nodes, leaf) }, this.driven);
      }
    };
    for (let k = 0; k <= i; k += 1) {
      const t = this.ticks[k];
      if (!t.ego) continue;
      const l = selectedLeaf(t);
      if (leaf !== null && l !== leaf) {
        run.push([t.ego.x, t.ego.y]);
        flush();
        run = [];
      }
      leaf = l;
      run.push([t.ego.x, t.ego.y]);
    }
    flush();
  }

  show(i) {
    this.index = i;
    const t = this.ticks[i];
    this.dynamic.textContent = '';
    this.drawDriven(i);
    const corridor = corridorAt(this.ticks, i);
    if (corridor && corridor.left && corridor.right) {
      const outline = corridor.left.concat([...corridor.right].reverse());
      el('polygon', { class: 'corridor', points: pairPoints(outline) }, this.dynamic);
    }
    if (corridor && corridor.reference && corridor.reference.length > 1) {
      el('polyline', { class: 'reference', points: pairPoints(corridor.reference) }, this.dynamic);
    }
    const trajectory = trajectoryAt(this.ticks, i);
    if (trajectory && trajectory.length > 1) {
      el('polyline', { class: 'trajectory', points: pairPoints(trajectory.map((p) => [p[1], p[2]])) }, this.dynamic);
    }
    for (const o of t.objects || []) {
      const future = predictionOf(o);
      if (future && future.length > 1) {
        el('polyline', { class: 'prediction', points: pairPoints(future.map((p) => [p[1], p[2]])), 'data-id': o.id }, this.dynamic);
      }
      const b = el('polygon', { class: `object ${o.type || ''}`, points: box(o.x, o.y, o.yaw, o.length || 4.5, o.width || 1.8), 'data-id': o.id }, this.dynamic);
      el('title', {}, b).textContent = `${o.type || 'object'} ${o.id}: ${(o.speed || 0).toFixed(1)} m/s`;
    }
    if (t.ego) {
      const color = behaviorColor(this.nodes, selectedLeaf(t));
      el('polygon', { class: 'ego', id: 'ego', points: box(t.ego.x, t.ego.y, t.ego.yaw, 4.8, 1.9), fill: color }, this.dynamic);
    }
    this.updateView();
  }

  updateView() {
    const t = this.ticks[this.index || 0];
    let view;
    if (this.follow && t && t.ego) {
      const h = this.span * 0.6;
      view = [t.ego.x - this.span / 2, -(t.ego.y + h / 2), this.span, h];
    } else if (this.bounds) {
      const b = this.bounds;
      view = [b.minX - 20, -(b.maxY + 20), b.maxX - b.minX + 40, b.maxY - b.minY + 40];
    } else {
      view = [-50, -50, 100, 100];
    }
    this.svg.setAttribute('viewBox', view.join(' '));
  }

  setFollow(follow) {
    this.follow = follow;
    this.updateView();
  }
}
