// Entry point of the page `arbiter view` writes: reads the embedded document, lays out the
// panels and keeps them on one selected tick. window.arbiterView is the handle the browser
// tests (and a curious user's console) use.
import uplotCss from 'uplot/dist/uPlot.min.css';
import viewCss from './view.css';
import { flattenGraph, activePath, selectedLeaf, breaches, nextBehaviorChange, nextFallback, nextBreach, recordText, truthText, costText } from './model.js';
import { GraphView } from './graph_view.js';
import { MapView } from './map_view.js';
import { Charts } from './charts.js';
import { Timeline } from './timeline.js';

function h(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'text') e.textContent = v;
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
}

function start() {
  const started = performance.now();
  const style = document.createElement('style');
  style.textContent = `${uplotCss}\n${viewCss}`;
  document.head.appendChild(style);
  const data = JSON.parse(document.getElementById('arbiter-view-data').textContent);
  const ticks = data.ticks;
  const nodes = flattenGraph(data.graph);
  const app = document.getElementById('app');

  const header = h('header', {}, h('h1', { text: `arbiter view: ${data.title || ''}` }),
    h('span', { class: 'source', text: `${data.source || ''} \u00b7 ${ticks.length} ticks \u00b7 ${nodes.length} nodes` }));
  const controls = h('div', { class: 'controls' });
  const scrub = h('div', { class: 'scrub' });
  const main = h('div', { class: 'panels' });
  const graphPanel = h('section', { class: 'panel graph-panel', id: 'graph-panel' });
  const sidePanel = h('section', { class: 'panel side-panel' });
  const mapPanel = h('div', { class: 'map-panel', id: 'map-panel' });
  const chartPanel = h('div', { class: 'chart-panel', id: 'chart-panel' });
  const details = h('div', { class: 'details', id: 'details' });
  sidePanel.append(mapPanel, chartPanel);
  main.append(graphPanel, sidePanel);
  app.append(header, controls, scrub, main);

  let index = 0;
  let timer = null;
  const tickLabel = h('span', { class: 'tick-label', id: 'tick-label' });
  const summary = h('div', { class: 'summary', id: 'decision-summary' });
  const jumpNote = h('span', { class: 'jump-note', id: 'jump-note' });
  const button = (label, id, fn) => {
    const b = h('button', { id, type: 'button', text: label });
    b.addEventListener('click', fn);
    return b;
  };
  const play = button('\u25b6 play', 'play', () => togglePlay());
  const speed = h('select', { id: 'speed' });
  for (const s of ['0.5', '1', '2', '5', '10']) speed.append(h('option', { value: s, text: `${s}\u00d7` }));
  speed.value = '1';
  const jump = (finder, what) => () => {
    const next = finder(index);
    if (next < 0) jumpNote.textContent = `no later ${what}`;
    else {
      jumpNote.textContent = '';
      select(next);
    }
  };
  const searchBox = h('input', { id: 'search', type: 'search', placeholder: 'search node names' });
  const searchCount = h('span', { id: 'search-count' });
  const follow = h('input', { id: 'follow', type: 'checkbox' });
  follow.checked = true;
  controls.append(
    button('|\u25c0', 'first', () => select(0)),
    button('\u25c0', 'prev', () => select(index - 1)),
    play,
    button('\u25b6|', 'next', () => select(index + 1)),
    speed,
    tickLabel,
    button('next behavior change', 'jump-change', jump((i) => nextBehaviorChange(ticks, i), 'behavior change')),
    button('next fallback to SafeStop', 'jump-fallback', jump((i) => nextFallback(ticks, i, nodes), 'fallback')),
    button('next contract breach', 'jump-breach', jump((i) => nextBreach(ticks, i), 'contract breach')),
    jumpNote,
  );

  const graphTools = h('div', { class: 'graph-tools' }, searchBox, searchCount,
    button('expand all', 'expand-all', () => graph.expandAll()),
    button('collapse', 'collapse-all', () => graph.collapseAll()));
  graphPanel.append(graphTools, summary);
  const graph = new GraphView(graphPanel, nodes, (i) => showDetails(i));
  graphPanel.append(details);
  let timeline = new Timeline(scrub, ticks, nodes, (i) => select(i));
  const map = data.map || ticks.some((t) => t.ego) ? new MapView(mapPanel, data, nodes) : null;
  if (map) sidePanel.prepend(h('div', { class: 'graph-tools' }, h('label', {}, follow, ' map follows the ego (wheel zooms)')));
  else {
    sidePanel.remove();
    main.classList.add('graph-only');
  }
  let charts = ticks.some((t) => t.ego) ? new Charts(chartPanel, ticks, (i) => select(i)) : null;
  follow.addEventListener('change', () => map && map.setFollow(follow.checked));
  searchBox.addEventListener('input', () => {
    const n = graph.setSearch(searchBox.value);
    searchCount.textContent = searchBox.value.trim() ? `${n} match${n === 1 ? '' : 'es'}` : '';
  });

  let detailNode = -1;
  function showDetails(i) {
    detailNode = i;
    const n = nodes[i];
    const r = ticks[index].decision.nodes[i];
    details.textContent = '';
    details.append(h('h3', { text: `${n.name} [${n.kind}]` }));
    const rows = [
      ['invocation', truthText(r.invocation)],
      ['commitment', truthText(r.commitment)],
      ['verdict', r.outcome === 'notEvaluated' ? 'not tried' : r.outcome],
      ['reason', r.reason || '-'],
      ['cost / effective', r.cost === undefined ? '-' : `${costText(r.cost)} / ${costText(r.effectiveCost)}`],
      ['in control', `${r.activeBefore ? 'yes' : 'no'} \u2192 ${r.activeAfter ? 'yes' : 'no'}`],
      ['selection', r.selection ? `${r.selection} (option ${r.selectedOption})` : '-'],
      ['exception', r.exception || '-'],
      ['contract breach', r.violations ? r.violations.join(', ') : '-'],
      ['flags / contracts', [...n.flags, ...n.contracts].join(', ') || '-'],
    ];
    const table = h('table', { id: 'details-table' });
    for (const [k, v] of rows) table.append(h('tr', {}, h('th', { text: k }), h('td', { text: v })));
    details.append(table);
  }

  function select(i) {
    index = Math.max(0, Math.min(ticks.length - 1, i));
    const t = ticks[index];
    const leaf = selectedLeaf(t);
    tickLabel.textContent = `tick ${t.tick} \u00b7 t=${Number(t.time).toFixed(2)} s \u00b7 ${leaf >= 0 ? nodes[leaf].name : 'no decision'}`;
    const b = breaches(t);
    summary.textContent = `${t.decision.summary || ''}${b.length ? ` \u00b7 contract breach: ${b.map((x) => nodes[x.node].name).join(', ')}` : ''}`;
    summary.className = b.length ? 'summary breach' : 'summary';
    document.body.dataset.tick = String(index);
    document.body.dataset.activePath = activePath(t.decision).join(',');
    timeline.show(index);
    graph.show(t.decision);
    if (map) map.show(index);
    if (charts) charts.show(t.time);
    if (detailNode >= 0) showDetails(detailNode);
  }

  function togglePlay() {
    if (timer) {
      clearInterval(timer);
      timer = null;
      play.textContent = '\u25b6 play';
      return;
    }
    if (index >= ticks.length - 1) select(0);
    const dt = ticks.length > 1 ? Math.max(0.02, (ticks[ticks.length - 1].time - ticks[0].time) / (ticks.length - 1)) : 0.1;
    play.textContent = '\u23f8 pause';
    timer = setInterval(() => {
      if (index >= ticks.length - 1) togglePlay();
      else select(index + 1);
    }, (1000 * dt) / Number(speed.value));
  }

  document.addEventListener('keydown', (event) => {
    if (event.target === searchBox) return;
    if (event.key === 'ArrowRight') select(index + 1);
    else if (event.key === 'ArrowLeft') select(index - 1);
    else if (event.key === ' ') {
      event.preventDefault();
      togglePlay();
    }
  });

  // A live page (`arbiter drive --live`): new ticks arrive as Server-Sent Events; the timeline
  // and the charts are redrawn over all ticks (at most every 200 ms) and the newest is selected.
  let liveUpdates = 0;
  function redraw() {
    scrub.textContent = '';
    timeline = new Timeline(scrub, ticks, nodes, (i) => select(i));
    if (charts) {
      chartPanel.textContent = '';
      charts = new Charts(chartPanel, ticks, (i) => select(i));
    }
    select(ticks.length - 1);
  }
  if (data.live) {
    document.body.dataset.live = 'streaming';
    const source = new EventSource(`events?from=${ticks.length}`);
    let pending = false;
    source.onmessage = (event) => {
      ticks.push(JSON.parse(event.data));
      liveUpdates += 1;
      if (!pending) {
        pending = true;
        setTimeout(() => {
          pending = false;
          redraw();
        }, 200);
      }
    };
    source.addEventListener('end', () => {
      source.close();
      redraw();
      document.body.dataset.live = 'ended';
    });
  }

  select(data.live ? ticks.length - 1 : 0);
  window.arbiterView = {
    select,
    get index() { return index; },
    nodes,
    ticks,
    recordText,
    charts: () => (charts ? charts.drawn() : {}),
    get liveUpdates() { return liveUpdates; },
    renderMs: performance.now() - started,
  };
  document.body.dataset.ready = '1';
}

if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start);
else start();
