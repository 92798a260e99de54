// The viewer's model on small hand-made traces: tree order, active path, jumps, series.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  flattenGraph, activePath, segments, nextBehaviorChange, nextFallback, nextBreach, recordText,
  series, corridorAt, trajectoryAt, predictionOf, search, initiallyExpanded, behaviorColor, isFallback,
} from '../../src/model.js';

const graph = {
  root: {
    name: 'Root', kind: 'priority', options: [
      { name: 'Urban', kind: 'cost', options: [{ name: 'Follow', kind: 'behavior' }, { name: 'Change', kind: 'behavior' }] },
      { name: 'SafeStop', kind: 'behavior', contracts: ['alwaysInvocable', 'trusted', 'noThrow'] },
    ],
  },
};
const nodes = flattenGraph(graph);
const record = (over = {}) => ({ invocation: 'notEvaluated', commitment: 'notEvaluated', outcome: 'notEvaluated', activeBefore: false, activeAfter: false, ...over });
// Tick shapes: the leaf in control and the records' active flags follow it.
const tick = (i, leaf, extra = {}) => {
  const path = { 2: [0, 1, 2], 3: [0, 1, 3], 4: [0, 4] }[leaf] || [];
  return {
    tick: i + 1, time: 0.5 * i,
    decision: { decided: leaf >= 0, selectedLeaf: leaf, summary: '', nodes: nodes.map((n) => record({ activeAfter: path.includes(n.index) })) },
    ...extra,
  };
};

test('the graph is flattened in pre-order, the node order of the kernel trace', () => {
  assert.deepEqual(nodes.map((n) => n.name), ['Root', 'Urban', 'Follow', 'Change', 'SafeStop']);
  assert.deepEqual(nodes[1].children, [2, 3]);
  assert.equal(nodes[4].parent, 0);
  assert.equal(nodes[2].depth, 2);
});

test('the active path is the nodes in control after the tick', () => {
  assert.deepEqual(activePath(tick(0, 3).decision), [0, 1, 3]);
});

test('segments group runs of the same leaf', () => {
  const ticks = [tick(0, 2), tick(1, 2), tick(2, 3), tick(3, 4)];
  assert.deepEqual(segments(ticks), [{ leaf: 2, from: 0, to: 1 }, { leaf: 3, from: 2, to: 2 }, { leaf: 4, from: 3, to: 3 }]);
});

test('jumps find the next behavior change, fallback and breach, and -1 when there is none', () => {
  const breach = tick(3, 4);
  breach.decision.nodes[2].violations = ['threw'];
  const ticks = [tick(0, 2), tick(1, 2), tick(2, 4), breach, tick(4, 2), tick(5, 4)];
  assert.equal(nextBehaviorChange(ticks, 0), 2);
  assert.equal(nextBehaviorChange(ticks, 2), 4);
  assert.equal(nextFallback(ticks, 0, nodes), 2);
  assert.equal(nextFallback(ticks, 2, nodes), 5, 'staying in SafeStop is not a new fallback');
  assert.equal(nextBreach(ticks, 0), 3);
  assert.equal(nextBreach(ticks, 3), -1);
});

test('SafeStop and always-invocable trusted behaviors are fallbacks, others not', () => {
  assert.equal(isFallback(nodes[4]), true);
  assert.equal(isFallback(nodes[2]), false);
  assert.equal(behaviorColor(nodes, 4), '#d62728');
  assert.notEqual(behaviorColor(nodes, 2), behaviorColor(nodes, 3));
});

test('a record reads like the printed trace, with "not asked" for conditions not evaluated', () => {
  const text = recordText(record({ invocation: 'true', outcome: 'accepted', cost: -15, effectiveCost: -16 }));
  assert.equal(text, 'inv=true  com=not asked  accepted  cost=-15.00 effective=-16.00');
  assert.match(recordText(record({ violations: ['threw'], exception: 'boom' })), /exception: boom {2}BREACH threw/);
});

test('series take speed, acceleration and every damage key; missing values are null', () => {
  const ticks = [tick(0, 2, { ego: { speed: 1, acceleration: 0.5 } }), tick(1, 4, { ego: { speed: 2, acceleration: -1 }, damage: { SafeStop: 0.2 } })];
  const s = series(ticks);
  assert.deepEqual(s.speed, [1, 2]);
  assert.deepEqual(s.damageKeys, ['SafeStop']);
  assert.deepEqual(s.damage[0], [null, 0.2]);
});

test('the corridor in force is the last one written', () => {
  const ticks = [tick(0, 2, { corridor: { left: [[0, 1]], right: [[0, -1]] } }), tick(1, 2), tick(2, 3, { corridor: { left: [[5, 1]], right: [[5, -1]] } })];
  assert.deepEqual(corridorAt(ticks, 1).left, [[0, 1]]);
  assert.deepEqual(corridorAt(ticks, 2).left, [[5, 1]]);
  // null: the command in force has no corridor (an emergency maneuver), until one is written.
  const none = [...ticks, tick(3, 4, { corridor: null }), tick(4, 4)];
  assert.equal(corridorAt(none, 4), null);
  assert.equal(corridorAt([tick(0, 2)], 0), null);
});

test('the trajectory in force is the last one written, from the row before the tick\'s time on', () => {
  const rows = [[0, 0, 0], [0.5, 5, 0], [1, 10, 0], [1.5, 15, 0]];
  const ticks = [tick(0, 2, { trajectory: rows }), tick(1, 2), tick(2, 2), tick(3, 2, { trajectory: [[1.5, 20, 0], [2, 25, 0]] })];
  assert.deepEqual(trajectoryAt(ticks, 0), rows);
  assert.deepEqual(trajectoryAt(ticks, 1), rows.slice(1), 'tick 1 is at t = 0.5 s');
  assert.deepEqual(trajectoryAt(ticks, 2), rows.slice(2));
  assert.deepEqual(trajectoryAt(ticks, 3)[0], [1.5, 20, 0]);
  assert.equal(trajectoryAt([tick(0, 2)], 0), null);
});

test('an object\'s future is its recorded prediction, else the drive model\'s', () => {
  assert.deepEqual(predictionOf({ prediction: [[0, 1, 2, 0, 3]], predicted: [[0, 9, 9]] }), [[0, 1, 2, 0, 3]]);
  assert.deepEqual(predictionOf({ predicted: [[0, 9, 9]] }), [[0, 9, 9]]);
  assert.equal(predictionOf({}), null);
});

test('search matches names case-insensitively; a big graph starts collapsed to its active path', () => {
  assert.deepEqual(search(nodes, 'stop'), [4]);
  assert.deepEqual(search(nodes, '  '), []);
  assert.equal(initiallyExpanded(nodes, []).size, nodes.length);
  const big = flattenGraph({ root: { name: 'R', kind: 'priority', options: Array.from({ length: 300 }, (_, i) => ({ name: `B${i}`, kind: 'behavior' })) } });
  assert.deepEqual([...initiallyExpanded(big, [0, 7])].sort((a, b) => a - b), [0, 7]);
});
