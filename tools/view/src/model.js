// The viewer's model: pure functions over the embedded "arbiter-view" document (docs/viewer.md).
// No DOM here, so the unit tests (test/unit) run them under node.

/** The graph file's tree as a flat pre-order array: the node order of every decision trace. */
export function flattenGraph(graph) {
  const nodes = [];
  const visit = (spec, parent, depth) => {
    const index = nodes.length;
    const node = {
      index,
      name: spec.name,
      kind: spec.kind,
      flags: spec.flags || [],
      contracts: spec.contracts || [],
      parent,
      depth,
      children: [],
    };
    nodes.push(node);
    if (parent >= 0) nodes[parent].children.push(index);
    for (const option of spec.options || []) visit(option, index, depth + 1);
  };
  visit(graph.root, -1, 0);
  return nodes;
}

/** The nodes in control after the tick, root first (the active path). */
export function activePath(decision) {
  const path = [];
  decision.nodes.forEach((record, index) => {
    if (record.activeAfter) path.push(index);
  });
  return path;
}

/** The leaf whose command was handed out, or -1. */
export function selectedLeaf(tick) {
  const leaf = tick.decision.selectedLeaf;
  return tick.decision.decided && typeof leaf === 'number' ? leaf : -1;
}

/** A last-resort fallback: named SafeStop, or a behavior declared always invocable and trusted. */
export function isFallback(node) {
  if (!node) return false;
  if (node.name === 'SafeStop') return true;
  return node.kind === 'behavior' && node.contracts.includes('alwaysInvocable') && node.contracts.includes('trusted');
}

/** Contract breaches of a tick: [{node, violations}]. */
export function breaches(tick) {
  const out = [];
  tick.decision.nodes.forEach((record, index) => {
    if (record.violations && record.violations.length > 0) out.push({ node: index, violations: record.violations });
  });
  return out;
}

/** Runs of ticks with the same selected leaf: [{leaf, from, to}] (tick indices, inclusive). */
export function segments(ticks) {
  const out = [];
  ticks.forEach((tick, i) => {
    const leaf = selectedLeaf(tick);
    const last = out[out.length - 1];
    if (last && last.leaf === leaf) last.to = i;
    else out.push({ leaf, from: i, to: i });
  });
  return out;
}

/** The first tick after `from` where `predicate(i)` holds, or -1. */
function nextWhere(ticks, from, predicate) {
  for (let i = from + 1; i < ticks.length; i += 1) if (predicate(i)) return i;
  return -1;
}

/** The next tick after `from` whose selected leaf differs from its predecessor's. */
export function nextBehaviorChange(ticks, from) {
  return nextWhere(ticks, from, (i) => i > 0 && selectedLeaf(ticks[i]) !== selectedLeaf(ticks[i - 1]));
}

/** The next tick after `from` that falls back to a last resort (it was not in control before). */
export function nextFallback(ticks, from, nodes) {
  return nextWhere(ticks, from, (i) => {
    const leaf = selectedLeaf(ticks[i]);
    if (leaf < 0 || !isFallback(nodes[leaf])) return false;
    return i === 0 || selectedLeaf(ticks[i - 1]) !== leaf;
  });
}

/** The next tick after `from` with a contract breach. */
export function nextBreach(ticks, from) {
  return nextWhere(ticks, from, (i) => breaches(ticks[i]).length > 0);
}

/** A condition's value as shown: "true", "false" or "not asked". */
export function truthText(value) {
  if (value === 'true' || value === 'false') return value;
  return 'not asked';
}

/** A cost as shown: two decimals, or the special values the trace writes as strings. */
export function costText(value) {
  if (typeof value === 'number') return value.toFixed(2);
  return String(value);
}

/** One line per node, in the words of the kernel's printed trace (arbitration/print.hpp). */
export function recordText(record) {
  const parts = [`inv=${truthText(record.invocation)}`, `com=${truthText(record.commitment)}`];
  if (record.outcome && record.outcome !== 'notEvaluated') parts.push(record.outcome);
  if (record.reason) parts.push(`(${record.reason})`);
  if (record.cost !== undefined) parts.push(`cost=${costText(record.cost)} effective=${costText(record.effectiveCost)}`);
  if (record.exception) parts.push(`exception: ${record.exception}`);
  if (record.violations) parts.push(`BREACH ${record.violations.join(', ')}`);
  return parts.join('  ');
}

/** A colour per leaf, stable across pages: a fixed palette, SafeStop always red. */
const PALETTE = ['#1f77b4', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2', '#17becf', '#bcbd22', '#7f7f7f'];
export function behaviorColor(nodes, leaf) {
  if (leaf < 0) return '#000000';
  if (isFallback(nodes[leaf])) return '#d62728';
  const leaves = nodes.filter((n) => n.kind === 'behavior' && !isFallback(n)).map((n) => n.index);
  const k = leaves.indexOf(leaf);
  return PALETTE[(k < 0 ? leaf : k) % PALETTE.length];
}

/** Time series for the charts: time, speed, acceleration and every damage key seen. */
export function series(ticks) {
  const time = ticks.map((t) => t.time);
  const speed = ticks.map((t) => (t.ego ? t.ego.speed : null));
  const acceleration = ticks.map((t) => (t.ego ? t.ego.acceleration : null));
  const keys = [];
  for (const t of ticks) for (const k of Object.keys(t.damage || {})) if (!keys.includes(k)) keys.push(k);
  const damage = keys.map((k) => ticks.map((t) => (t.damage && typeof t.damage[k] === 'number' ? t.damage[k] : null)));
  return { time, speed, acceleration, damageKeys: keys, damage };
}

/** The value of `key` in force at tick i: the last one written at or before it (the drive
 * writes the corridor and the trajectory when they change); null when none was, or when the
 * last one written is null (a command without a corridor). */
function inForce(ticks, i, key) {
  for (let k = Math.min(i, ticks.length - 1); k >= 0; k -= 1) if (ticks[k][key] !== undefined) return ticks[k][key];
  return null;
}

/** The corridor in force at tick i. */
export function corridorAt(ticks, i) {
  return inForce(ticks, i, 'corridor');
}

/** The rows [t, x, y, ...] of the trajectory in force at tick i, from the row before the tick's
 * time on (the part already driven is left out). */
export function trajectoryAt(ticks, i) {
  const rows = inForce(ticks, i, 'trajectory');
  if (!rows) return null;
  const now = ticks[i].time;
  let first = 0;
  while (first + 1 < rows.length && rows[first + 1][0] <= now) first += 1;
  return rows.slice(first);
}

/** An object's future as [[t, x, y], ...]: the recorded one ("prediction") or the drive's
 * model's ("predicted"); null when the tick has neither. */
export function predictionOf(object) {
  return object.prediction || object.predicted || null;
}

/** Node indices whose name contains `query` (case-insensitive); none for an empty query. */
export function search(nodes, query) {
  const q = query.trim().toLowerCase();
  if (!q) return [];
  return nodes.filter((n) => n.name.toLowerCase().includes(q)).map((n) => n.index);
}

/** The nodes to show expanded at first: all of a small graph; the active path's and the first two levels of a big one. */
export function initiallyExpanded(nodes, firstPath) {
  const open = new Set();
  if (nodes.length <= 200) {
    for (const n of nodes) open.add(n.index);
    return open;
  }
  for (const n of nodes) if (n.depth < 1) open.add(n.index);
  for (const i of firstPath) open.add(i);
  return open;
}
