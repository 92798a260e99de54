// Speed, acceleration and expected damage over time (uPlot), the selected tick marked by a line.
import uPlot from 'uplot';
import { series } from './model.js';

function marker(getTime) {
  return {
    hooks: {
      draw: [(u) => {
        const t = getTime();
        if (t === null) return;
        const x = Math.round(u.valToPos(t, 'x', true));
        const ctx = u.ctx;
        ctx.save();
        ctx.strokeStyle = '#d62728';
        ctx.lineWidth = 2;
        ctx.beginPath();
        ctx.moveTo(x, u.bbox.top);
        ctx.lineTo(x, u.bbox.top + u.bbox.height);
        ctx.stroke();
        ctx.restore();
      }],
    },
  };
}

export class Charts {
  constructor(container, ticks, onPick) {
    this.selected = null;
    this.plots = [];
    const s = series(ticks);
    const width = Math.max(300, container.clientWidth - 10);
    const pick = (u) => {
      u.over.addEventListener('click', () => {
        const idx = u.cursor.idx;
        if (idx !== null && idx !== undefined) onPick(idx);
      });
    };
    const add = (id, title, data, names, colors, points = false) => {
      const div = document.createElement('div');
      div.className = 'chart';
      div.id = id;
      container.appendChild(div);
      const opts = {
        title,
        width,
        height: 190,
        legend: { live: false },
        plugins: [marker(() => this.selected)],
        scales: { x: { time: false } },
        series: [{ label: 't (s)' }, ...names.map((n, k) => ({
          label: n, stroke: colors[k % colors.length], width: 1.5, ...(points ? { points: { show: true, size: 5, fill: colors[k % colors.length] } } : {}),
        }))],
        axes: [{ label: 't (s)' }, { size: 46 }],
      };
      const plot = new uPlot(opts, data, div);
      pick(plot);
      this.plots.push(plot);
    };
    add('chart-speed', 'speed (m/s) and acceleration (m/s\u00b2)', [s.time, s.speed, s.acceleration],
      ['speed m/s', 'acceleration m/s\u00b2'], ['#1f77b4', '#ff7f0e']);
    if (s.damageKeys.length > 0) {
      // Dots: an option is evaluated only in some ticks, and a lone value has no line to draw.
      add('chart-damage', 'expected damage (where evaluated)', [s.time, ...s.damage], s.damageKeys, ['#d62728', '#9467bd', '#8c564b', '#2ca02c'], true);
    } else {
      const note = document.createElement('p');
      note.className = 'note';
      note.id = 'chart-damage-none';
      note.textContent = 'No expected-damage values in this trace.';
      container.appendChild(note);
    }
  }

  /** What each chart draws: its series labels and data columns (for the tests). */
  drawn() {
    const out = {};
    for (const p of this.plots) out[p.root.parentElement.id] = { labels: p.series.map((x) => x.label), data: p.data };
    return out;
  }

  show(time) {
    this.selected = time;
    for (const p of this.plots) p.redraw(false, false);
  }
}
