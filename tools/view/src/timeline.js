// The scrubber: a range input over the ticks, on the behavior timeline (one coloured band per
// run of the same behavior in control, as in the paper's figure).
import { segments, behaviorColor } from './model.js';

export class Timeline {
  constructor(container, ticks, nodes, onChange) {
    this.ticks = ticks;
    const wrap = document.createElement('div');
    wrap.className = 'timeline';
    container.appendChild(wrap);
    const bands = document.createElement('div');
    bands.className = 'bands';
    bands.id = 'timeline-bands';
    wrap.appendChild(bands);
    const n = ticks.length;
    const legend = new Map();
    for (const seg of segments(ticks)) {
      const band = document.createElement('div');
      band.className = 'band';
      band.style.left = `${(100 * seg.from) / n}%`;
      band.style.width = `${(100 * (seg.to - seg.from + 1)) / n}%`;
      band.style.background = behaviorColor(nodes, seg.leaf);
      const name = seg.leaf >= 0 ? nodes[seg.leaf].name : 'no decision';
      band.title = `${name}: ticks ${ticks[seg.from].tick}-${ticks[seg.to].tick}`;
      band.dataset.leaf = String(seg.leaf);
      bands.appendChild(band);
      legend.set(name, band.style.background);
    }
    this.input = document.createElement('input');
    this.input.type = 'range';
    this.input.id = 'scrubber';
    this.input.min = '0';
    this.input.max = String(n - 1);
    this.input.value = '0';
    this.input.addEventListener('input', () => onChange(Number(this.input.value)));
    wrap.appendChild(this.input);
    const keys = document.createElement('div');
    keys.className = 'legend';
    for (const [name, color] of legend) {
      const item = document.createElement('span');
      item.className = 'legend-item';
      const swatch = document.createElement('span');
      swatch.className = 'swatch';
      swatch.style.background = color;
      item.append(swatch, document.createTextNode(name));
      keys.appendChild(item);
    }
    container.appendChild(keys);
  }

  show(i) {
    this.input.value = String(i);
  }
}
