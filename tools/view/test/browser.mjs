// The viewer in a real browser: Debian's chromium, driven by puppeteer-core (which downloads no
// browser). Run by ctest (test/view) after `arbiter view` wrote the pages:
//   node browser.mjs PAGES_DIR SCREENSHOT_DIR [ARBITER]
// PAGES_DIR holds drive/ (a short drive of the experiment graph on the embedded town),
// batch/ (two runs and index.html), large/ (a 2,002-node graph), real/ and emergency/ (`arbiter
// drive` of the scenarios cut-in and unavoidable). The expected values come from the trace
// files themselves, never from the page. Exit 0 passed, 1 failed, 77 skipped
// (no chromium).
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import os from 'node:os';
import { spawn } from 'node:child_process';
import path from 'node:path';
import assert from 'node:assert/strict';

const [pagesDir, shotDir, arbiter] = process.argv.slice(2);
const chromium = process.env.ARBITER_CHROMIUM || '/usr/bin/chromium';
if (!existsSync(chromium)) {
  console.log(`SKIP: ${chromium} not found (apt-get install chromium; scripts/debian-packages.txt lists it)`);
  process.exit(77);
}
const { default: puppeteer } = await import('puppeteer-core');

/** The ticks of a trace file: drive traces have a header line first. */
function readTicks(file) {
  const lines = readFileSync(file, 'utf8').split('\n').filter((l) => l.trim());
  const first = JSON.parse(lines[0]);
  const drive = first.format === 'arbiter-drive-trace';
  const ticks = lines.slice(drive ? 1 : 0).map((l) => JSON.parse(l));
  return { header: drive ? first : null, decisions: ticks.map((t) => (drive ? t.decision : t)) };
}

/** Node names in pre-order of a graph file (graph.json) or a drive header. */
function namesOf(graphFile) {
  const names = [];
  const visit = (n) => {
    names.push(n.name);
    for (const o of n.options || []) visit(o);
  };
  visit(JSON.parse(readFileSync(graphFile, 'utf8')).root);
  return names;
}

const failures = [];
async function check(name, fn) {
  const started = Date.now();
  try {
    await fn();
    console.log(`ok   ${name} (${Date.now() - started} ms)`);
  } catch (e) {
    failures.push(name);
    console.log(`FAIL ${name}\n${e.stack || e}`);
  }
}

const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  args: ['--no-sandbox', '--disable-dev-shm-usage', '--log-level=3', '--disable-gpu'],
});

async function open(url, viewport = { width: 1600, height: 1000 }, allowed = (u) => u === url) {
  const page = await browser.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()}`));
  // Self-contained: nothing but the page itself may be fetched.
  await page.setRequestInterception(true);
  page.on('request', (r) => {
    if (allowed(r.url()) || r.url().startsWith('data:')) r.continue();
    else {
      errors.push(`network request: ${r.url()}`);
      r.abort();
    }
  });
  await page.setViewport(viewport);
  const started = Date.now();
  await page.goto(url);
  await page.waitForSelector('body[data-ready="1"]', { timeout: 20000 });
  return { page, errors, loadMs: Date.now() - started };
}

/** Moves the scrubber the way a user does: sets the range input and fires its input event. */
async function scrub(page, index) {
  await page.$eval('#scrubber', (input, i) => {
    input.value = String(i);
    input.dispatchEvent(new Event('input', { bubbles: true }));
  }, index);
}

/** What the graph shows: per drawn node its index, classes and data attributes. */
function shownNodes(page) {
  return page.$$eval('#graph-svg g.node', (gs) => gs.map((g) => ({
    index: Number(g.dataset.index),
    active: g.classList.contains('active'),
    inv: g.dataset.inv,
    com: g.dataset.com,
    outcome: g.dataset.outcome,
    status: g.querySelector('text.status').textContent,
  })));
}

const drivePage = `file://${path.resolve(pagesDir, 'drive/view.html')}`;
const drive = readTicks(path.join(pagesDir, 'drive/trace.jsonl'));
const driveNames = drive.header.nodes;
const leafOf = (d) => (d.decided ? d.selectedLeaf : -1);

await check('the drive page loads with no error and no network request', async () => {
  const { page, errors } = await open(drivePage);
  assert.deepEqual(errors, []);
  const count = await page.$$eval('#graph-svg g.node', (g) => g.length);
  assert.equal(count, driveNames.length, 'a small graph starts fully expanded');
  await page.close();
});

await check('scrubbing to a tick shows that tick\'s active path and conditions', async () => {
  const { page } = await open(drivePage);
  const n = drive.decisions.length;
  // Every tick of the short drive: the path and every node's conditions equal the trace.
  for (let i = 0; i < n; i += 1) {
    await scrub(page, i);
    const d = drive.decisions[i];
    const shown = await shownNodes(page);
    const expectedPath = d.nodes.map((r, k) => (r.activeAfter ? k : -1)).filter((k) => k >= 0);
    assert.deepEqual(shown.filter((s) => s.active).map((s) => s.index), expectedPath, `tick ${i}: active path`);
    for (const s of shown) {
      const r = d.nodes[s.index];
      assert.equal(s.inv, r.invocation, `tick ${i} node ${driveNames[s.index]}: invocation`);
      assert.equal(s.com, r.commitment, `tick ${i} node ${driveNames[s.index]}: commitment`);
      assert.equal(s.outcome, r.outcome, `tick ${i} node ${driveNames[s.index]}: outcome`);
      if (typeof r.cost === 'number') assert.ok(s.status.includes(r.cost.toFixed(2)), `tick ${i} node ${driveNames[s.index]}: cost shown in "${s.status}"`);
    }
    const label = await page.$eval('#tick-label', (e) => e.textContent);
    const leaf = leafOf(d);
    assert.match(label, new RegExp(`^tick ${d.tick} `), `tick ${i}: label`);
    assert.ok(label.endsWith(leaf >= 0 ? driveNames[leaf] : 'no decision'), `tick ${i}: label names the leaf: ${label}`);
    const summary = await page.$eval('#decision-summary', (e) => e.textContent);
    assert.ok(summary.startsWith(d.summary), `tick ${i}: summary`);
  }
  // The node details table of a clicked node says "not asked" where the trace says notEvaluated.
  const k = drive.decisions.findIndex((d) => d.nodes[4].invocation === 'notEvaluated');
  if (k >= 0) {
    await scrub(page, k);
    await page.click('#graph-svg g.node[data-index="4"] rect');
    const rows = await page.$$eval('#details-table tr', (trs) => trs.map((tr) => tr.textContent));
    assert.ok(rows.includes('invocationnot asked'), rows.join(' | '));
  }
  await page.close();
});

await check('the jumps go to the next behavior change and the next fallback to SafeStop', async () => {
  const { page } = await open(drivePage);
  const change = drive.decisions.findIndex((d, i) => i > 0 && leafOf(d) !== leafOf(drive.decisions[i - 1]));
  const safeStop = driveNames.indexOf('SafeStop');
  const fallback = drive.decisions.findIndex((d, i) => leafOf(d) === safeStop && (i === 0 || leafOf(drive.decisions[i - 1]) !== safeStop));
  assert.ok(change > 0, 'the fixture drive changes behavior');
  await page.click('#jump-change');
  assert.equal(await page.evaluate(() => window.arbiterView.index), change);
  await scrub(page, 0);
  await page.click('#jump-fallback');
  assert.equal(await page.evaluate(() => window.arbiterView.index), fallback < 0 ? 0 : fallback);
  await page.click('#jump-breach');
  assert.match(await page.$eval('#jump-note', (e) => e.textContent), /no later contract breach/);
  await page.close();
});

await check('a screenshot of the drive page matches its structure (counts and positions)', async () => {
  const { page } = await open(drivePage);
  const safeStop = driveNames.indexOf('SafeStop');
  const tick = drive.decisions.findIndex((d) => leafOf(d) === driveNames.indexOf('ChangeLaneRight'));
  await scrub(page, tick >= 0 ? tick : 0);
  mkdirSync(shotDir, { recursive: true });
  await page.screenshot({ path: path.join(shotDir, 'drive.png') });
  const layout = await page.evaluate(() => {
    const box = (el) => {
      const r = el.getBoundingClientRect();
      return { x: r.x, y: r.y, w: r.width, h: r.height };
    };
    const nodes = [...document.querySelectorAll('#graph-svg g.node')].map((g) => ({ index: Number(g.dataset.index), ...box(g) }));
    return {
      graph: box(document.getElementById('graph-panel')),
      map: box(document.getElementById('map-svg')),
      charts: box(document.getElementById('chart-panel')),
      scrubber: box(document.getElementById('scrubber')),
      ego: document.getElementById('ego') ? box(document.getElementById('ego')) : null,
      nodes,
      edges: document.querySelectorAll('#graph-svg path.edge').length,
      lanelets: document.querySelectorAll('#map-svg polygon.lanelet').length,
      routeLanelets: document.querySelectorAll('#map-svg polygon.lanelet.route').length,
      bands: document.querySelectorAll('#timeline-bands .band').length,
      trajectory: document.querySelectorAll('#map-svg polyline.trajectory').length,
      corridor: document.querySelectorAll('#map-svg polygon.corridor').length,
      objects: document.querySelectorAll('#map-svg polygon.object').length,
      canvases: document.querySelectorAll('#chart-panel canvas').length,
    };
  });
  const data = readFileSync(path.join(pagesDir, 'drive/view.html'), 'utf8');
  const embedded = JSON.parse(data.match(/<script type="application\/json" id="arbiter-view-data">(.*?)<\/script>/s)[1]);
  // Counts.
  assert.equal(layout.nodes.length, driveNames.length);
  assert.equal(layout.edges, driveNames.length - 1);
  assert.equal(layout.lanelets, embedded.map.lanelets.length);
  assert.ok(layout.lanelets > 100, `the town has its lanelets drawn (${layout.lanelets})`);
  assert.ok(layout.routeLanelets > 10, 'the route is drawn');
  const runs = drive.decisions.filter((d, i) => i === 0 || leafOf(d) !== leafOf(drive.decisions[i - 1])).length;
  assert.equal(layout.bands, runs, 'one timeline band per run of a behavior');
  assert.equal(layout.trajectory, 1);
  assert.equal(layout.corridor, 1);
  assert.equal(layout.objects, 1);
  assert.ok(layout.canvases >= 1, 'the speed chart is drawn');
  // Positions: the graph left of the map, the charts under the map, the scrubber above both.
  assert.ok(layout.graph.x + layout.graph.w <= layout.map.x + 1, 'graph left of map');
  assert.ok(layout.charts.y >= layout.map.y + layout.map.h - 1, 'charts under the map');
  assert.ok(layout.scrubber.y + layout.scrubber.h <= layout.graph.y, 'scrubber above the panels');
  // The tree: every child right of its parent; siblings top to bottom in option order.
  const at = new Map(layout.nodes.map((n) => [n.index, n]));
  const parents = [];
  const visit = (spec, parent) => {
    const me = parents.length;
    parents.push(parent);
    for (const o of spec.options || []) visit(o, me);
  };
  visit(embedded.graph.root, -1);
  parents.forEach((p, i) => {
    if (p >= 0) assert.ok(at.get(i).x > at.get(p).x + at.get(p).w - 1, `${driveNames[i]} right of its parent`);
    if (i > 0 && p >= 0 && parents[i - 1] === p) assert.ok(at.get(i).y > at.get(i - 1).y, `${driveNames[i]} below its previous sibling`);
  });
  // The ego is drawn inside the map's view (the map follows it).
  assert.ok(layout.ego, 'ego drawn');
  const cx = layout.ego.x + layout.ego.w / 2;
  const cy = layout.ego.y + layout.ego.h / 2;
  assert.ok(Math.abs(cx - (layout.map.x + layout.map.w / 2)) < 5 && Math.abs(cy - (layout.map.y + layout.map.h / 2)) < 5,
    `ego at the map's centre (${cx}, ${cy})`);
  assert.ok(safeStop >= 0);
  await page.close();
});

// Real drives (`arbiter drive`, run by the test setup): real/ is the scenario cut-in (SafeStop
// while a car cuts in), emergency/ the scenario unavoidable (the emergency options by expected
// damage). Every expectation is computed here from the trace file.

/** The tick lines of a drive trace (header first), as written. */
function readLines(file) {
  const lines = readFileSync(file, 'utf8').split('\n').filter((l) => l.trim()).map((l) => JSON.parse(l));
  return { header: lines[0], ticks: lines.slice(1) };
}

/** The value of `key` in force at tick i: the last one written at or before it. */
function inForce(ticks, i, key) {
  for (let k = i; k >= 0; k -= 1) if (key in ticks[k]) return ticks[k][key];
  return null;
}

/** Ticks where `pred(i)` holds, after a first tick: what a chain of jumps from tick 0 visits. */
const where = (n, pred) => Array.from({ length: n }, (_, i) => i).filter((i) => i > 0 && pred(i));

/** Presses a jump button from tick 0 until it says "no later ...": the indices it landed on. */
async function jumpChain(page, id) {
  await scrub(page, 0);
  const visited = [];
  for (;;) {
    const before = await page.evaluate(() => window.arbiterView.index);
    await page.click(id);
    const after = await page.evaluate(() => window.arbiterView.index);
    const note = await page.$eval('#jump-note', (e) => e.textContent);
    if (note.startsWith('no later')) {
      assert.equal(after, before, `${id}: "no later" leaves the tick where it was`);
      return visited;
    }
    assert.ok(after > before, `${id} moves forward (${before} -> ${after})`);
    visited.push(after);
  }
}

/** Numbers of an SVG points attribute as [[x, y], ...]. */
const pointsOf = (text) => text.trim().split(/\s+/).map((p) => p.split(',').map(Number));
const near = (a, b, tol, what) => assert.ok(Math.abs(a - b) <= tol, `${what}: ${a} vs ${b}`);

async function checkRealDrive(dir, { wantDamage, wantFallback, wantPredictions }) {
  const trace = readLines(path.join(pagesDir, dir, 'trace.jsonl'));
  const { ticks, header } = trace;
  const names = header.nodes;
  const leaf = (i) => (ticks[i].decision.decided ? ticks[i].decision.selectedLeaf : -1);
  const url = `file://${path.resolve(pagesDir, dir, 'view.html')}`;

  await check(`${dir}: the page shows the real drive's ticks, its ego, corridor, trajectory and predictions`, async () => {
    const { page, errors } = await open(url);
    assert.deepEqual(errors, []);
    assert.equal(await page.evaluate(() => window.arbiterView.ticks.length), ticks.length);
    assert.ok(ticks.length >= 50, `a real drive of ${ticks.length} ticks`);
    let corridors = 0;
    let trajectories = 0;
    let predictions = 0;
    for (let i = 0; i < ticks.length; i += i < 80 || ticks[i].damage ? 1 : 7) {
      await scrub(page, i);
      const t = ticks[i];
      const label = await page.$eval('#tick-label', (e) => e.textContent);
      assert.ok(label.startsWith(`tick ${t.tick} \u00b7 t=${t.time.toFixed(2)} s \u00b7 ${leaf(i) >= 0 ? names[leaf(i)] : 'no decision'}`), `tick ${i}: ${label}`);
      const shown = await page.evaluate(() => {
        const pts = (sel) => [...document.querySelectorAll(sel)].map((e) => e.getAttribute('points'));
        return { ego: pts('#map-svg #ego'), corridor: pts('#map-svg polygon.corridor'), reference: pts('#map-svg polyline.reference'),
          trajectory: pts('#map-svg polyline.trajectory'), prediction: pts('#map-svg polyline.prediction') };
      });
      // The ego: its drawn box is centred on the trace's position.
      assert.equal(shown.ego.length, 1, `tick ${i}: one ego`);
      const corners = pointsOf(shown.ego[0]);
      near(corners.reduce((a, c) => a + c[0], 0) / 4, t.ego.x, 1e-6, `tick ${i}: ego x`);
      near(corners.reduce((a, c) => a + c[1], 0) / 4, t.ego.y, 1e-6, `tick ${i}: ego y`);
      // The corridor in force: the left bound, then the right one backwards, as written.
      const corridor = inForce(ticks, i, 'corridor');
      if (corridor) {
        corridors += 1;
        assert.equal(shown.corridor.length, 1, `tick ${i}: the corridor in force is drawn`);
        assert.deepEqual(pointsOf(shown.corridor[0]), [...corridor.left, ...[...corridor.right].reverse()], `tick ${i}: corridor`);
        assert.deepEqual(pointsOf(shown.reference[0]), corridor.reference, `tick ${i}: reference`);
      } else {
        assert.equal(shown.corridor.length, 0, `tick ${i}: no corridor in force (a command without one)`);
      }
      // The trajectory in force from the row before the tick's time on.
      const rows = inForce(ticks, i, 'trajectory');
      if (rows && rows.length > 1) {
        let first = 0;
        while (first + 1 < rows.length && rows[first + 1][0] <= t.time) first += 1;
        const expected = rows.slice(first).map((r) => [r[1], r[2]]);
        if (expected.length > 1) {
          trajectories += 1;
          assert.deepEqual(pointsOf(shown.trajectory[0]), expected, `tick ${i}: trajectory`);
        }
      }
      const futures = t.objects.filter((o) => (o.prediction || o.predicted || []).length > 1).length;
      predictions += futures;
      assert.equal(shown.prediction.length, futures, `tick ${i}: one dashed line per object with a future`);
    }
    assert.ok(corridors > 0 && trajectories > 0, `corridors (${corridors}) and trajectories (${trajectories}) were checked`);
    if (wantPredictions) assert.ok(predictions > 0, 'predictions were checked');
    await page.close();
  });

  await check(`${dir}: the expected-damage chart shows the values where the emergency was evaluated`, async () => {
    const { page } = await open(url);
    const keys = [];
    for (const t of ticks) for (const k of Object.keys(t.damage || {})) if (!keys.includes(k)) keys.push(k);
    const drawn = await page.evaluate(() => window.arbiterView.charts());
    if (!wantDamage) {
      assert.deepEqual(keys, [], 'this drive has no emergency');
      assert.equal(drawn['chart-damage'], undefined);
      assert.ok(await page.$('#chart-damage-none'), 'the page says it has no expected-damage values');
      await page.close();
      return;
    }
    assert.ok(keys.includes('EmergencyStop') && keys.includes('EvadeObject'), `both emergency options evaluated (${keys})`);
    const chart = drawn['chart-damage'];
    assert.ok(chart, 'the damage chart is drawn');
    assert.deepEqual(chart.labels.slice(1), keys);
    assert.deepEqual(chart.data[0], ticks.map((t) => t.time));
    keys.forEach((k, n) => {
      assert.deepEqual(chart.data[n + 1], ticks.map((t) => (t.damage && k in t.damage ? t.damage[k] : null)), `series ${k}`);
    });
    // The speed chart too, tick by tick.
    assert.deepEqual(drawn['chart-speed'].data[1], ticks.map((t) => t.ego.speed));
    assert.ok(await page.$('#chart-damage canvas'), 'drawn on a canvas');
    await page.close();
  });

  await check(`${dir}: the jumps land on the next behavior change and the next SafeStop, as the trace says`, async () => {
    const { page } = await open(url);
    const safeStop = names.indexOf('SafeStop');
    const changes = where(ticks.length, (i) => leaf(i) !== leaf(i - 1));
    const fallbacks = where(ticks.length, (i) => leaf(i) === safeStop && leaf(i - 1) !== safeStop);
    assert.ok(changes.length > 0, 'the drive changes behavior');
    assert.equal(fallbacks.length > 0, wantFallback, `falls back to SafeStop at ${fallbacks}`);
    assert.deepEqual(await jumpChain(page, '#jump-change'), changes);
    assert.deepEqual(await jumpChain(page, '#jump-fallback'), fallbacks);
    await page.close();
  });
}

await checkRealDrive('real', { wantDamage: false, wantFallback: true, wantPredictions: true });
// (unavoidable's obstacles stand: no futures to draw.)
await checkRealDrive('emergency', { wantDamage: true, wantFallback: false, wantPredictions: false });

const largePage = `file://${path.resolve(pagesDir, 'large/view.html')}`;
const large = readTicks(path.join(pagesDir, 'large/trace.jsonl'));
const largeNames = namesOf(path.join(pagesDir, 'large/graph.json'));

await check('a 2,002-node graph renders in under 2 s, and expanded whole in under 2 s', async () => {
  assert.ok(largeNames.length >= 2000);
  const { page, errors, loadMs } = await open(largePage);
  assert.deepEqual(errors, []);
  assert.ok(loadMs < 2000, `page ready after ${loadMs} ms`);
  const expandMs = await page.evaluate(() => {
    const t0 = performance.now();
    document.getElementById('expand-all').click();
    return performance.now() - t0;
  });
  const drawn = await page.$$eval('#graph-svg g.node', (g) => g.length);
  assert.equal(drawn, largeNames.length, 'expand all draws every node');
  assert.ok(expandMs < 2000, `expand all took ${expandMs} ms`);
  // Scrubbing with every node drawn stays quick.
  const scrubMs = await page.evaluate(() => {
    const t0 = performance.now();
    window.arbiterView.select(10);
    return performance.now() - t0;
  });
  assert.ok(scrubMs < 2000, `a tick with 2,002 nodes drawn took ${scrubMs} ms`);
  console.log(`     load ${loadMs} ms, expand all ${expandMs.toFixed(0)} ms, one tick ${scrubMs.toFixed(0)} ms`);
  await page.close();
});

await check('search finds a node by name and opens the way to it; the breach jump finds tick 21', async () => {
  const { page } = await open(largePage);
  const target = 'Behavior1234';
  const index = largeNames.indexOf(target);
  await page.type('#search', target);
  assert.match(await page.$eval('#search-count', (e) => e.textContent), /^1 match$/);
  const matched = await page.$$eval('#graph-svg g.node.match', (gs) => gs.map((g) => Number(g.dataset.index)));
  assert.deepEqual(matched, [index]);
  const breach = large.decisions.findIndex((d) => d.nodes.some((r) => r.violations));
  assert.ok(breach > 0, 'the fixture has a breach');
  await page.click('#jump-breach');
  assert.equal(await page.evaluate(() => window.arbiterView.index), breach);
  const breached = large.decisions[breach].nodes.findIndex((r) => r.violations);
  const cls = await page.$eval(`#graph-svg g.node[data-index="${breached}"]`, (g) => g.getAttribute('class'));
  assert.match(cls, /breach/);
  assert.match(await page.$eval('#decision-summary', (e) => e.textContent), new RegExp(`contract breach: ${largeNames[breached]}`));
  await page.close();
});

await check('the batch index links a page per run', async () => {
  const url = `file://${path.resolve(pagesDir, 'batch/index.html')}`;
  const page = await browser.newPage();
  await page.goto(url);
  const links = await page.$$eval('#runs a', (as) => as.map((a) => a.getAttribute('href')));
  assert.deepEqual(links, ['east/view.html', 'west/view.html']);
  await page.close();
  const { errors } = await open(`file://${path.resolve(pagesDir, 'batch/east/view.html')}`);
  assert.deepEqual(errors, []);
});

if (arbiter) {
  await check('arbiter view --serve serves the page on localhost', async () => {
    const port = 20000 + Math.floor(Math.random() * 20000);
    const child = spawn(arbiter, ['view', path.join(pagesDir, 'drive'), '--serve', String(port)], { stdio: ['ignore', 'pipe', 'inherit'] });
    try {
      await new Promise((resolve, reject) => {
        child.stdout.on('data', (d) => d.toString().includes('serving') && resolve());
        child.on('exit', (code) => reject(new Error(`arbiter exited with ${code}`)));
      });
      const { page, errors } = await open(`http://127.0.0.1:${port}/`);
      assert.deepEqual(errors, []);
      assert.equal(await page.$$eval('#graph-svg g.node', (g) => g.length), driveNames.length);
      await page.close();
    } finally {
      child.kill();
    }
  });
}

if (arbiter) {
  await check('arbiter drive --live streams a running drive to the page, which follows the newest tick', async () => {
    const port = 20000 + Math.floor(Math.random() * 20000);
    const out = mkdtempSync(path.join(os.tmpdir(), 'arbiter-live-'));
    const child = spawn(arbiter, ['drive', '--graph', 'experiment', '--time-limit', '50', '--live', String(port), '--out', out],
      { stdio: ['ignore', 'pipe', 'inherit'] });
    let stdout = '';
    try {
      await new Promise((resolve, reject) => {
        child.stdout.on('data', (d) => {
          stdout += d.toString();
          if (stdout.includes('live: http://127.0.0.1:')) resolve();
        });
        child.on('exit', (code) => reject(new Error(`arbiter exited with ${code}: ${stdout}`)));
      });
      const base = `http://127.0.0.1:${port}/`;
      const { page, errors } = await open(base, undefined, (u) => u === base || u.startsWith(`${base}events?from=`));
      const first = await page.evaluate(() => window.arbiterView.ticks.length);
      // While the drive runs, the selection moves on with the newest tick.
      await page.waitForFunction(() => window.arbiterView.liveUpdates > 0, { timeout: 60000 });
      const seen = [];
      for (let k = 0; k < 3 && (await page.$eval('body', (b) => b.dataset.live)) === 'streaming'; k += 1) {
        seen.push(await page.evaluate(() => window.arbiterView.index));
        await new Promise((r) => setTimeout(r, 250));
      }
      await page.waitForSelector('body[data-live="ended"]', { timeout: 120000 });
      // The page closes its EventSource on "end", which the browser reports as an aborted request;
      // a stream that really failed would bring no "end" (checked above) and fewer ticks (below).
      assert.deepEqual(errors.filter((e) => !e.startsWith(`request failed: ${base}events?from=`)), []);
      assert.ok(seen.length >= 2 && seen.every((v, k) => k === 0 || v > seen[k - 1]), `the selection follows the stream: ${seen}`);
      // At the end the page holds exactly the drive's trace, the newest tick selected.
      const trace = readLines(path.join(out, 'trace.jsonl'));
      const shown = await page.evaluate(() => ({ ticks: window.arbiterView.ticks, index: window.arbiterView.index }));
      assert.ok(first < trace.ticks.length, `the page opened on ${first} of ${trace.ticks.length} ticks`);
      assert.equal(shown.ticks.length, trace.ticks.length);
      // (Compared as JSON: puppeteer hands -0 over as 0.)
      const asJson = (v) => JSON.parse(JSON.stringify(v));
      shown.ticks.forEach((t, k) => assert.deepEqual(asJson(t), asJson(trace.ticks[k]), `tick ${k}: the page's is the trace line`));
      assert.equal(shown.index, trace.ticks.length - 1);
      const last = trace.ticks[trace.ticks.length - 1];
      assert.match(await page.$eval('#tick-label', (e) => e.textContent), new RegExp(`^tick ${last.tick} `));
      assert.equal(await page.$$eval('#timeline-bands .band', (b) => b.length) > 0, true);
      await page.close();
    } finally {
      child.kill();
      rmSync(out, { recursive: true, force: true });
    }
  });
}

// The pictures of docs/viewer.md (looked at by a person; the checks above are structural).
await check('the pictures for docs/viewer.md are taken', async () => {
  const shots = [
    ['full', 'viewer-drive.png', (ts, names) => ts.findIndex((d) => leafOf(d) === names.indexOf('ChangeLaneLeft'))],
    ['drive', 'viewer-safestop.png', (ts, names) => ts.findIndex((d) => leafOf(d) === names.indexOf('SafeStop'))],
    ['emergency', 'viewer-emergency.png', (ts, names) => ts.findIndex((d) => leafOf(d) === names.indexOf('EmergencyStop')), 1250],
  ];
  mkdirSync(shotDir, { recursive: true });
  for (const [dir, file, pick, height = 900] of shots) {
    const trace = readTicks(path.join(pagesDir, dir, 'trace.jsonl'));
    const { page } = await open(`file://${path.resolve(pagesDir, dir, 'view.html')}`, { width: 1400, height });
    await scrub(page, Math.max(0, pick(trace.decisions, trace.header.nodes)));
    await page.screenshot({ path: path.join(shotDir, file) });
    await page.close();
  }
  const { page } = await open(largePage, { width: 1400, height: 900 });
  await page.click('#jump-breach');
  await page.screenshot({ path: path.join(shotDir, 'viewer-large.png') });
  await page.close();
});

await browser.close();
if (failures.length > 0) {
  console.log(`${failures.length} browser test(s) failed: ${failures.join('; ')}`);
  process.exit(1);
}
console.log('all browser tests passed');
