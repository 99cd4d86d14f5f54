// Benchmark (not a test): the editor's canvas on generated behaviors of 30, 100 and 500 states (or
// --states N[,M...]), in headless Chromium, as the editor opens them (src/bench.tsx): the
// automatic layout (the quick layout at once; up to 120 states elkjs's from its web worker after
// it), the first render until the nodes in view are drawn and measured, the time until elkjs's
// layout is drawn ("refined", from the start), and one edit (a rename) until it is drawn again.
// Each run loads the page afresh; prints every run, the medians per size and the load average
// (the machine is shared: the figures mean little without it). Targets: layout + render under
// 0.5 s for 30 states, under 1 s for 100 and 500.
//
//   npm run build && node bench/render.mjs [--states 30,100,500] [--runs 7] [--warm]
//
// --warm opens the behavior once the layout worker has started up (its first layout run), as when
// the editor opens a behavior a while after the page.

import { createServer } from 'node:http';
import { loadavg } from 'node:os';
import { readFile } from 'node:fs/promises';
import { extname, join, normalize } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const args = process.argv.slice(2);
const option = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : fallback;
};
const sizes = option('--states', '30,100,500').split(',').map(Number);
const runs = Number(option('--runs', 7));
const warm = args.includes('--warm');
const dist = fileURLToPath(new URL('../dist/', import.meta.url));
const types = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.map': 'application/json' };

const server = createServer(async (req, res) => {
  const path = normalize(decodeURIComponent(new URL(req.url, 'http://x').pathname)).replace(/^(\.\.[/\\])+/, '');
  try {
    const body = await readFile(join(dist, path === '/' ? 'bench.html' : path));
    res.writeHead(200, { 'Content-Type': types[extname(path)] ?? 'application/octet-stream' });
    res.end(body);
  } catch {
    res.writeHead(404);
    res.end();
  }
});
await new Promise((r) => server.listen(0, '127.0.0.1', r));
const port = server.address().port;

// playwright-core starts Chromium with a fresh, empty profile of its own
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
const load = () => loadavg().map((l) => l.toFixed(2)).join(' ');
const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};
const summaries = [];
try {
  for (const states of sizes) {
    const loadBefore = load();
    const results = [];
    for (let i = 0; i < runs; i++) {
      const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
      await page.goto(`http://127.0.0.1:${port}/bench.html?states=${states}${warm ? '&warm=1' : ''}`);
      const r = await page.waitForFunction(() => window.benchResult, null, { timeout: 120_000, polling: 50 }).then((h) => h.jsonValue());
      results.push(r);
      console.log(
        `${states} states, run ${i + 1}: layout ${r.layoutMs.toFixed(0)} ms, render ${r.renderMs.toFixed(0)} ms (${r.nodes} nodes), total ${(r.layoutMs + r.renderMs).toFixed(0)} ms, refined ${r.refinedMs.toFixed(0)} ms, edit ${r.editMs.toFixed(0)} ms`,
      );
      await page.close();
    }
    const m = (k) => median(results.map((r) => r[k]));
    const total = median(results.map((r) => r.layoutMs + r.renderMs));
    summaries.push(
      `${states} states${warm ? ' (layout worker started first)' : ''}, ${runs} runs, medians: layout ${m('layoutMs').toFixed(0)} ms, render ${m('renderMs').toFixed(0)} ms, ` +
        `layout + render ${total.toFixed(0)} ms (target < ${states <= 30 ? 500 : 1000}), elkjs's layout drawn ${m('refinedMs').toFixed(0)} ms, edit ${m('editMs').toFixed(0)} ms; ` +
        `load average before ${loadBefore}, after ${load()}`,
    );
  }
} finally {
  await browser.close();
  server.close();
}
console.log('\n' + summaries.join('\n'));
