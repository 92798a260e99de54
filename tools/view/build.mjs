// Bundles the page script (src/main.js with d3-hierarchy, uPlot and the CSS) into one file that
// `arbiter view` embeds in every page: node build.mjs OUT.js
import { build } from 'esbuild';

const out = process.argv[2] || 'dist/viewer.js';
await build({
  entryPoints: [new URL('./src/main.js', import.meta.url).pathname],
  bundle: true,
  minify: true,
  format: 'iife',
  target: ['chrome110', 'firefox110', 'safari16'],
  loader: { '.css': 'text' },
  outfile: out,
  legalComments: 'eof',
  logLevel: 'warning',
});
