// How fast the trace viewer opens and steps, in headless Chromium (docs/performance.md,
// "Trace viewer"). Not a test: it measures and prints.
//
//   node scripts/viewer_perf.mjs --page VIEW.html --modules build/viewer/npm
//        [--chromium /usr/bin/chromium] [--steps 300] [--runs 3]
//
// Open: from page.goto to the test hook's `ready` (data parsed, both views built and
// drawn once), with the page's own figure (performance.now() at ready, whose origin is
// the navigation), then until one more frame has been presented. Step: one call of
// step(+1) or step(-1) through the hook, which updates the model and both views and
// draws them, followed by a one-pixel readPixels that waits for the GPU (here
// SwiftShader, software) to finish; taken over `--steps` consecutive lines from the
// middle of the trace, forwards and backwards.
import { createRequire } from 'node:module';
import { mkdtempSync, rmSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';

const argv = process.argv.slice(2);
const opt = (name, fallback) => {
  const i = argv.indexOf(`--${name}`);
  if (i >= 0 && i + 1 < argv.length) return argv[i + 1];
  if (fallback === undefined) throw new Error(`missing --${name}`);
  return fallback;
};
const page = resolve(opt('page'));
const puppeteer = createRequire(resolve(opt('modules'), 'package.json'))('puppeteer-core');
const chromium = opt('chromium', '/usr/bin/chromium');
const steps = Number(opt('steps', '300'));
const runs = Number(opt('runs', '3'));

const stats = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  const q = (p) => s[Math.min(s.length - 1, Math.floor(p * s.length))];
  return { median: q(0.5), p95: q(0.95), max: s[s.length - 1], n: s.length };
};
const ms = (x) => `${x.toFixed(1)} ms`;

async function once() {
  const profile = mkdtempSync(join(tmpdir(), 'revmesh-chromium-'));
  const browser = await puppeteer.launch({
    executablePath: chromium,
    headless: true,
    userDataDir: profile,
    protocolTimeout: 600000,
    args: [
      '--headless',
      '--no-sandbox',
      '--disable-gpu',
      '--enable-unsafe-swiftshader',
      '--disable-quic',
      '--no-first-run',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
    ],
  });
  try {
    const tab = await browser.newPage();
    await tab.setViewport({ width: 1400, height: 800 });
    const errors = [];
    tab.on('pageerror', (e) => errors.push(e.message));
    tab.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
    const t0 = Date.now();
    await tab.goto(pathToFileURL(page).href, { timeout: 600000 });
    await tab.waitForFunction('window.revmeshViewer && window.revmeshViewer.ready', { timeout: 600000, polling: 10 });
    const ready = Date.now() - t0;
    await tab.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const presented = Date.now() - t0;
    const inPage = await tab.evaluate(() => window.revmeshViewer.readyAt);
    const result = await tab.evaluate((n) => {
      const v = window.revmeshViewer;
      const gl = document.getElementById('canvas').getContext('webgl2');
      const px = new Uint8Array(4);
      const timed = (f) => {
        const t = performance.now();
        f();
        gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
        return performance.now() - t;
      };
      const total = v.state().positions;
      const start = Math.max(0, Math.floor(total / 2) - Math.floor(n / 2));
      timed(() => v.seek(start)); // and wait for its drawing, which is not a step
      const forward = [];
      const ops = [];
      for (let i = 0; i < n; i++) {
        forward.push(timed(() => v.step(1)));
        const st = v.state();
        ops.push(`line ${st.line} (${st.op}, ${st.removed} removed, ${st.added} added, ${st.moved} moved)`);
      }
      const slowest = ops[forward.indexOf(Math.max(...forward))];
      const backward = [];
      for (let i = 0; i < n; i++) backward.push(timed(() => v.step(-1)));
      // A deformation line moves thousands of vertices: the step onto the first one.
      timed(() => v.seek(0));
      const deform = timed(() => v.step(1));
      const deformLine = v.state();
      const jump = timed(() => v.seek(total));
      const first = timed(() => v.seek(0));
      const s = v.state();
      return { forward, backward, jump, first, total, start, slowest, deform, deformLine, elements: s.elements };
    }, steps);
    return { ready, presented, inPage, errors, ...result };
  } finally {
    await browser.close();
    rmSync(profile, { recursive: true, force: true });
  }
}

console.log(`page: ${page} (${(statSync(page).size / 1e6).toFixed(1)} MB)`);
for (let r = 1; r <= runs; r++) {
  const o = await once();
  const f = stats(o.forward);
  const b = stats(o.backward);
  console.log(
    `run ${r}: open ${o.ready} ms to ready (in page ${o.inPage.toFixed(0)} ms), ${o.presented} ms to the next frame; ` +
      `step forward median ${ms(f.median)}, p95 ${ms(f.p95)}, max ${ms(f.max)}; ` +
      `back median ${ms(b.median)}, p95 ${ms(b.p95)}, max ${ms(b.max)} ` +
      `(${f.n} lines from position ${o.start} of ${o.total}); ` +
      `jump to the end ${ms(o.jump)}, back to the start ${ms(o.first)}; ` +
      `slowest step forward: ${o.slowest}; ` +
      `onto line ${o.deformLine.line} (${o.deformLine.op}, ${o.deformLine.moved} vertices moved) ${ms(o.deform)}` +
      (o.errors.length ? `; page errors: ${o.errors.join(' | ')}` : ''),
  );
}
