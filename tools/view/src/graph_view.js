// The graph at the selected tick: a tidy tree (d3-hierarchy) drawn as SVG, root on the left.
// Each node shows its conditions, verdict and costs; the active path is highlighted; arbitrators
// collapse and expand; the search box opens the way to every match.
import { hierarchy, tree } from 'd3-hierarchy';
import { truthText, costText, recordText, initiallyExpanded, search } from './model.js';

const SVG = 'http://www.w3.org/2000/svg';
const NODE_W = 236;
const NODE_H = 34;
const GAP_X = 36;
const GAP_Y = 8;

function el(name, attrs = {}, parent = null) {
  const e = document.createElementNS(SVG, name);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, String(v));
  if (parent) parent.appendChild(e);
  return e;
}

function short(record) {
  const inv = truthText(record.invocation);
  const com = truthText(record.commitment);
  const sym = (t) => (t === 'true' ? 'T' : t === 'false' ? 'F' : '-');
  let text = `inv=${sym(inv)} com=${sym(com)}`;
  if (record.outcome && record.outcome !== 'notEvaluated') text += ` ${record.outcome}`;
  if (record.cost !== undefined) text += ` ${costText(record.cost)}/${costText(record.effectiveCost)}`;
  return text;
}

export class GraphView {
  constructor(container, nodes, onSelectNode) {
    this.nodes = nodes;
    this.onSelectNode = onSelectNode;
    this.expanded = null;
    this.matches = new Set();
    this.decision = null;
    this.focus = -1;
    this.container = container;
    this.scroller = document.createElement('div');
    this.scroller.className = 'graph-scroll';
    container.appendChild(this.scroller);
    this.svg = el('svg', { class: 'graph', id: 'graph-svg' });
    this.scroller.appendChild(this.svg);
  }

  /** Expands the ancestors of `index` so that it is drawn. */
  reveal(index) {
    for (let p = this.nodes[index].parent; p >= 0; p = this.nodes[p].parent) this.expanded.add(p);
  }

  setSearch(query) {
    this.matches = new Set(search(this.nodes, query));
    for (const i of this.matches) this.reveal(i);
    this.render();
    const first = [...this.matches][0];
    if (first !== undefined) this.scrollTo(first);
    return this.matches.size;
  }

  expandAll() {
    this.expanded = new Set(this.nodes.map((n) => n.index));
    this.render();
  }

  collapseAll() {
    this.expanded = new Set([0]);
    if (this.decision) this.decision.nodes.forEach((r, i) => r.activeAfter && this.reveal(i));
    this.render();
  }

  toggle(index) {
    if (this.expanded.has(index)) this.expanded.delete(index);
    else this.expanded.add(index);
    this.render();
  }

  /** Scrolls `index` into view unless it is visible already. */
  keepVisible(index) {
    const g = this.svg.querySelector(`g.node[data-index="${index}"]`);
    if (!g) return;
    const x = Number(g.dataset.x);
    const y = Number(g.dataset.y);
    const s = this.scroller;
    if (x < s.scrollLeft || x + NODE_W > s.scrollLeft + s.clientWidth || y < s.scrollTop || y > s.scrollTop + s.clientHeight) {
      this.scrollTo(index);
    }
  }

  scrollTo(index) {
    const g = this.svg.querySelector(`g.node[data-index="${index}"]`);
    if (!g) return;
    const x = Number(g.dataset.x);
    const y = Number(g.dataset.y);
    // As much of the path to it as fits: its right edge in view, the root side first.
    const s = this.scroller;
    s.scrollTo({ left: Math.max(0, x + NODE_W + 20 - s.clientWidth), top: Math.max(0, y - s.clientHeight / 2) });
  }

  /** Shows the decision of one tick; on the first call it also decides what starts expanded. */
  show(decision) {
    this.decision = decision;
    if (!this.expanded) {
      const path = [];
      decision.nodes.forEach((r, i) => r.activeAfter && path.push(i));
      this.expanded = initiallyExpanded(this.nodes, path);
      for (const i of path) this.reveal(i);
    }
    // The path in control after this tick is always drawn.
    decision.nodes.forEach((r, i) => r.activeAfter && this.reveal(i));
    this.render();
    if (decision.selectedLeaf >= 0) this.keepVisible(decision.selectedLeaf);
  }

  render() {
    const nodes = this.nodes;
    const visibleChildren = (n) => (this.expanded.has(n.index) ? n.children.map((c) => nodes[c]) : null);
    const root = hierarchy(nodes[0], visibleChildren);
    tree().nodeSize([NODE_H + GAP_Y, NODE_W + GAP_X])(root);
    let minX = Infinity;
    let maxX = -Infinity;
    let maxY = 0;
    root.each((d) => {
      minX = Math.min(minX, d.x);
      maxX = Math.max(maxX, d.x);
      maxY = Math.max(maxY, d.y);
    });
    const offsetY = -minX + NODE_H / 2 + 10;
    const width = maxY + NODE_W + 20;
    const height = maxX - minX + NODE_H + 20;
    const svg = this.svg;
    svg.textContent = '';
    svg.setAttribute('width', width);
    svg.setAttribute('height', height);
    svg.setAttribute('viewBox', `0 0 ${width} ${height}`);
    const records = this.decision ? this.decision.nodes : [];
    const edges = el('g', { class: 'edges' }, svg);
    const layer = el('g', { class: 'nodes' }, svg);
    const pos = (d) => ({ x: d.y + 10, y: d.x + offsetY });
    root.each((d) => {
      const { x, y } = pos(d);
      if (d.parent) {
        const p = pos(d.parent);
        const active = records[d.data.index] && records[d.data.index].activeAfter;
        el('path', {
          class: active ? 'edge active' : 'edge',
          d: `M${p.x + NODE_W},${p.y} C${p.x + NODE_W + GAP_X / 2},${p.y} ${x - GAP_X / 2},${y} ${x},${y}`,
        }, edges);
      }
      const n = d.data;
      const r = records[n.index] || {};
      const classes = ['node', n.kind];
      if (r.activeAfter) classes.push('active');
      if (r.gainedControl) classes.push('gained');
      if (r.lostControl) classes.push('lost');
      if (r.outcome && r.outcome !== 'notEvaluated' && r.outcome !== 'accepted') classes.push('failed');
      if (r.invocation === 'notEvaluated' && r.commitment === 'notEvaluated' && (r.outcome || 'notEvaluated') === 'notEvaluated') classes.push('not-asked');
      if (r.violations) classes.push('breach');
      if (r.exception) classes.push('exception');
      if (this.matches.has(n.index)) classes.push('match');
      if (this.focus === n.index) classes.push('focus');
      const g = el('g', {
        class: classes.join(' '),
        transform: `translate(${x},${y - NODE_H / 2})`,
        'data-index': n.index,
        'data-name': n.name,
        'data-x': x,
        'data-y': y,
        'data-inv': r.invocation || 'notEvaluated',
        'data-com': r.commitment || 'notEvaluated',
        'data-outcome': r.outcome || 'notEvaluated',
      }, layer);
      el('rect', { width: NODE_W, height: NODE_H, rx: 5 }, g);
      const title = el('text', { x: 8, y: 14, class: 'name' }, g);
      const kind = n.kind === 'behavior' ? '' : ` [${n.kind}]`;
      title.textContent = `${n.name}${kind}`;
      const line = el('text', { x: 8, y: 28, class: 'status' }, g);
      line.textContent = short(r);
      const tip = el('title', {}, g);
      tip.textContent = `${n.name}: ${recordText(r)}`;
      if (n.children.length > 0) {
        const open = this.expanded.has(n.index);
        const t = el('g', { class: 'toggle', transform: `translate(${NODE_W - 18},${NODE_H / 2})` }, g);
        el('circle', { r: 8 }, t);
        const s = el('text', { x: 0, y: 4, 'text-anchor': 'middle' }, t);
        s.textContent = open ? '\u2212' : `${n.children.length}`;
        t.addEventListener('click', (event) => {
          event.stopPropagation();
          this.toggle(n.index);
        });
      }
      g.addEventListener('click', () => {
        this.focus = n.index;
        this.onSelectNode(n.index);
        this.render();
      });
    });
    this.container.dataset.visibleNodes = String(root.descendants().length);
  }
}
