// The trace viewer in a real browser (docs/viewer.md): headless Chromium driven by
// puppeteer-core. Each case makes a trace with revmesh, writes its view, opens the page
// from a file, steps through it with the page's own controls and compares what the page
// says with `revmesh replay --json` and with the trace itself.
//
//   node tests/viewer/browser_test.mjs --case 2d|3d|failure --revmesh BIN --modules DIR
//        --work DIR [--chromium /usr/bin/chromium]
//
// DIR (--modules) is where npm ci installed puppeteer-core (build/viewer/npm). The work
// directory keeps the traces, the page and a screenshot (screenshot.png) as artifacts.
// Prints "N passed, M failed"; exit 1 if a check failed.
import { createRequire } from 'node:module';
import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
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
const which = opt('case');
const revmesh = resolve(opt('revmesh'));
const work = resolve(opt('work'), which);
const chromium = opt('chromium', '/usr/bin/chromium');
const puppeteer = createRequire(resolve(opt('modules'), 'package.json'))('puppeteer-core');

let passed = 0;
let failed = 0;
function check(ok, what, detail = '') {
  if (ok) passed++;
  else {
    failed++;
    console.log(`FAIL: ${what}${detail ? `: ${detail}` : ''}`);
  }
}
function equal(actual, expected, what) {
  const a = JSON.stringify(actual);
  const e = JSON.stringify(expected);
  check(a === e, what, `got ${a}, expected ${e}`);
}

// ---- revmesh ----------------------------------------------------------------------------
function run(args) {
  return execFileSync(revmesh, args, { cwd: work, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
}
// `revmesh replay --json`; it exits 1 for a failing line, which is data here.
function replayJson(mesh, trace) {
  const r = spawnSync(revmesh, ['replay', '--mesh', mesh, '--trace', trace, '--json'], {
    cwd: work,
    encoding: 'utf8',
  });
  if (r.status !== 0 && r.status !== 1) throw new Error(`replay exited ${r.status}: ${r.stderr}`);
  return JSON.parse(r.stdout);
}
// A trace's lines, in file order (element k - 1 is line k): the header line that names
// the start mesh first, then the operations.
const traceLines = (file) =>
  readFileSync(join(work, file), 'utf8')
    .split('\n')
    .filter((l) => l.trim() !== '')
    .map((l) => JSON.parse(l));
// The page's positions count operation lines; the header is not one.
const operationLines = (lines) => lines.filter((l) => l.op !== undefined);

// Boundary facets (facets in exactly one element) of a mesh file, counted by meshio: what
// the page draws of a tetrahedral mesh without a clipping plane.
function boundaryFacets(file) {
  const script = `
import itertools, sys, collections, meshio
m = meshio.read(sys.argv[1])
cells = [c.data for c in m.cells if c.type == "tetra"][0]
n = collections.Counter(tuple(sorted(f)) for t in cells.tolist() for f in itertools.combinations(t, 3))
print(sum(1 for k in n.values() if k == 1))`;
  // Debian's python3, which has python3-meshio (scripts/setup.sh), as the interop tests.
  return Number(execFileSync('/usr/bin/python3', ['-c', script, join(work, file)], { encoding: 'utf8' }));
}

// The first k lines of a trace, as a file of its own.
function prefix(trace, k) {
  const name = `prefix-${k}.jsonl`;
  const lines = readFileSync(join(work, trace), 'utf8').split('\n').slice(0, k);
  writeFileSync(join(work, name), lines.join('\n') + '\n');
  return name;
}

// ---- the page ---------------------------------------------------------------------------
async function withPage(html, body) {
  const profile = mkdtempSync(join(tmpdir(), 'revmesh-chromium-'));
  const browser = await puppeteer.launch({
    executablePath: chromium,
    headless: true,
    userDataDir: profile,
    args: [
      '--headless',
      '--no-sandbox',
      '--disable-gpu',
      '--enable-unsafe-swiftshader', // software WebGL, which --disable-gpu needs
      '--disable-quic',
      '--no-first-run',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
    ],
  });
  const errors = [];
  const requests = [];
  try {
    const page = await browser.newPage();
    await page.setViewport({ width: 1400, height: 800 });
    page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
    page.on('pageerror', (e) => errors.push(e.message));
    page.on('request', (r) => requests.push(r.url()));
    const url = pathToFileURL(join(work, html)).href;
    // An error while the page opens fails at once, not after the wait.
    const failed = new Promise((_, reject) => page.on('pageerror', (e) => reject(new Error(`page: ${e.message}`))));
    failed.catch(() => {});
    await page.goto(url);
    await Promise.race([
      page.waitForFunction('window.revmeshViewer && window.revmeshViewer.ready', { timeout: 60000 }),
      failed,
    ]);
    await body(page);
    await page.screenshot({ path: join(work, 'screenshot.png') });
    // Self-contained: the page asked for nothing but itself.
    equal(
      requests.filter((u) => u !== url),
      [],
      'requests other than the page',
    );
    equal(errors, [], 'console errors');
  } finally {
    await browser.close();
    rmSync(profile, { recursive: true, force: true });
  }
}
const state = (page) => page.evaluate(() => window.revmeshViewer.state());
const hook = (page, name, ...args) =>
  page.evaluate((n, a) => window.revmeshViewer[n](...a), name, args);

// What the page says about one line against the trace line itself and against replay
// of the trace up to that line.
function compareLine(st, traceLine, k, mesh, trace) {
  equal(st.line, k, `line ${k}: line number`);
  equal(st.op, traceLine.op, `line ${k}: op`);
  equal(st.removed, (traceLine.remove || []).length, `line ${k}: removed elements`);
  equal(st.added, (traceLine.add || []).length, `line ${k}: added elements`);
  equal(st.new_vertices, (traceLine.new_vertices || []).length, `line ${k}: new vertices`);
  equal(st.moved, (traceLine.moved || []).length, `line ${k}: moved vertices`);
  const r = replayJson(mesh, prefix(trace, k));
  equal(r.lines, k, `line ${k}: replay read the prefix`);
  equal(st.ok, r.valid, `line ${k}: verdict agrees with replay --json`);
  equal(st.verdict, r.valid ? 'valid' : `${r.first_failure.invariant} ${r.first_failure.kind}`, `line ${k}: verdict`);
}

// The mesh the page holds after line k against the trace's own arithmetic: the start
// plus what lines 1..k added, less what they removed.
function compareMesh(st, start, lines, k) {
  let elements = start.elements;
  let vertices = start.vertices;
  for (const l of lines.slice(0, k)) {
    elements += (l.add || []).length - (l.remove || []).length;
    vertices += (l.new_vertices || []).length;
  }
  equal(st.elements, elements, `line ${k}: elements in the page's mesh`);
  check(st.vertices <= vertices, `line ${k}: vertices at most those ever created`, `${st.vertices} > ${vertices}`);
}

async function drawn(page, what) {
  const px = await hook(page, 'drawnPixels');
  check(px.length === 2 && px.every((n) => n > 1000), `${what}: both views drawn`, JSON.stringify(px));
}

// ---- the cases --------------------------------------------------------------------------
const cases = {
  // The thesis's rectangle, stretched in 5 steps: flips, contractions, smoothing, deform.
  async '2d'() {
    run(['generate', 'rect', '-o', 'rect.vtu']);
    run(['run', '--mesh', 'rect.vtu', '--steps', '5', '--frames', 'none', '--out', 'run', '--trace', 't.jsonl', '--quiet']);
    run(['view', '--mesh', 'rect.vtu', '--trace', 't.jsonl', '-o', 'view.html']);
    const lines = traceLines('t.jsonl');
    const report = JSON.parse(run(['check', 'rect.vtu', '--json']));
    const vertices = report.vertices;
    const summary = JSON.parse(readFileSync(join(work, 'run', 'summary.json'), 'utf8'));
    await withPage('view.html', async (page) => {
      let st = await state(page);
      check(lines[0].revmesh_trace === 1, 'the trace starts with its header line', JSON.stringify(lines[0]));
      equal([st.position, st.positions, st.verdict], [0, operationLines(lines).length, 'start'], 'opens at the start');
      equal([st.elements, st.vertices], [report.elements, report.vertices], 'the start mesh: revmesh check --json');
      equal(st.faces, [st.elements, st.elements], '2D: each view draws every triangle');
      await drawn(page, 'start');
      // Keys: two steps right, one left.
      await page.keyboard.press('ArrowRight');
      await page.keyboard.press('ArrowRight');
      await page.keyboard.press('ArrowLeft');
      st = await state(page);
      equal(st.position, 1, 'arrow keys step');
      compareLine(st, lines[1], 2, 'rect.vtu', 't.jsonl'); // line 1 is the header
      // Every kind of line, the first of each op.
      const seen = new Set(operationLines(lines).map((l) => l.op));
      check(seen.has('flip') && seen.has('deform'), 'the trace has flips and deform lines', [...seen].join(' '));
      for (const op of seen) {
        const k = lines.findIndex((l) => l.op === op) + 1;
        st = await hook(page, 'gotoLine', k);
        compareLine(st, lines[k - 1], k, 'rect.vtu', 't.jsonl');
        compareMesh(st, report, lines, k);
      }
      // The "next step" key lands on a deform line.
      await hook(page, 'seek', 0);
      await page.keyboard.press('ArrowDown');
      await page.keyboard.press('ArrowDown');
      st = await state(page);
      equal([st.op, st.step], ['deform', 2], 'arrow down: the second deformation step');
      // The last line, then back to the start: the start mesh again.
      const last = await hook(page, 'seek', operationLines(lines).length);
      compareLine(last, lines[lines.length - 1], lines.length, 'rect.vtu', 't.jsonl');
      equal([last.elements, last.vertices], [summary.final.elements, summary.final.vertices], 'the last line: the final mesh of summary.json');
      equal(last.faces, [last.elements, last.elements], '2D: every triangle drawn at the end');
      st = await hook(page, 'seek', 0);
      equal([st.elements, st.vertices], [report.elements, report.vertices], 'back at the start: the start mesh again');
      // Vertex ids on demand: one label per vertex of the start mesh, in each view.
      await hook(page, 'seek', 0);
      await hook(page, 'showIds', true);
      equal(await page.$$eval('.vid', (l) => l.length), 2 * vertices, 'a vertex id label per vertex, per view');
      await drawn(page, 'with ids');
      await hook(page, 'gotoLine', lines.findIndex((l) => l.op === 'flip') + 1);
    });
  },

  // The thesis's bar twisted in 10 steps through `run --view`: every 3D operation.
  async '3d'() {
    run(['generate', 'box', '-o', 'bar.vtu']);
    run(['run', '--mesh', 'bar.vtu', '--steps', '10', '--frames', 'none', '--out', 'run', '--view', '--quiet']);
    const lines = traceLines('run/trace.jsonl');
    const report = JSON.parse(run(['check', 'bar.vtu', '--json']));
    const summary = JSON.parse(readFileSync(join(work, 'run', 'summary.json'), 'utf8'));
    await withPage('run/view.html', async (page) => {
      await drawn(page, 'start');
      const st0 = await state(page);
      equal(st0.elements, report.elements, 'the start mesh: revmesh check --json');
      const surface = boundaryFacets('bar.vtu');
      equal(st0.faces, [surface, surface], 'the start: each view draws the boundary facets (meshio)');
      for (const op of ['flip23', 'flip32', 'edge_removal', 'contraction', 'insertion', 'smoothing', 'deform']) {
        const k = lines.findIndex((l) => l.op === op) + 1;
        check(k > 0, `the trace has a ${op} line`);
        if (k > 0) {
          const st = await hook(page, 'gotoLine', k);
          compareLine(st, lines[k - 1], k, 'bar.vtu', 'run/trace.jsonl');
          compareMesh(st, report, lines, k);
        }
      }
      // A line that changes no topology (a deformation step, a smoothing) only redraws the
      // faces already drawn: stepping onto one, and back, draws what a rebuild draws; with
      // the clipping plane on too, where elements cross it.
      for (const clip of [null, 0.2]) {
        if (clip !== null) await hook(page, 'setClip', 'x', clip);  // the twist moves x: elements cross
        for (const op of ['deform', 'smoothing']) {
          // The first such line after an operation line of another kind (not the header).
          const k = lines.findIndex((l, i) => l.op === op && i > 1 && lines[i - 1].op !== 'deform' && lines[i - 1].op !== op) + 1;
          const on = await hook(page, 'gotoLine', k);
          equal(on.op, op, `on the ${op} line ${k}`);
          for (const dir of [-1, 1]) {
            const st = await hook(page, 'step', dir);
            equal(st.line, dir > 0 ? k : k - 1, `stepped ${dir > 0 ? 'onto' : 'back over'} line ${k}`);
            const fast = await hook(page, 'facesDigest');
            const full = await hook(page, 'rebuiltDigest');
            equal(fast, full, `${op} line ${k}, step ${dir > 0 ? 'onto it' : 'back'}${clip !== null ? ', clipped' : ''}: the faces a rebuild draws`);
          }
        }
        if (clip !== null) await hook(page, 'setClip', 'none', 0);
      }
      // Stepping back undoes exactly: line k again after going past it and back.
      const k = lines.findIndex((l) => l.op === 'insertion') + 1;
      const there = await hook(page, 'gotoLine', k);
      await hook(page, 'gotoLine', k + 40);
      const back = await hook(page, 'step', -40);
      compareLine(back, lines[k - 1], k, 'bar.vtu', 'run/trace.jsonl');
      compareMesh(back, report, lines, k);
      equal(back.faces, there.faces, 'stepping back: the same faces drawn');
      const end = await hook(page, 'seek', operationLines(lines).length);
      equal([end.elements, end.vertices], [summary.final.elements, summary.final.vertices], 'the last line: the final mesh of summary.json');
      const finalSurface = boundaryFacets('run/final.vtu');
      equal(end.faces, [finalSurface, finalSurface], 'the last line: the boundary facets of final.vtu (meshio)');
      // The clipping plane through the middle of the bar shows its interior.
      const before = await hook(page, 'drawnPixels');
      const st = await hook(page, 'setClip', 'z', 0.5);
      equal(st.clip, { axis: 'z', t: 0.5, flip: false }, 'clip plane set');
      const after = await hook(page, 'drawnPixels');
      check(after[0] < before[0] && after[0] > 1000, 'the clipped bar is smaller, and drawn', `${before} -> ${after}`);
      await hook(page, 'setMeasure', 0);
      equal((await state(page)).measure, 'quality', 'colour by quality');
      // Focus on the insertion's elements, unclipped (the clip could hide what a line
      // touches), and both views draw them.
      await hook(page, 'setClip', 'none', 0.5);
      await hook(page, 'gotoLine', k);
      await hook(page, 'focus');
      await drawn(page, 'focused');
    });
  },

  // A planted invalid line: "first failure" lands on it, and the page says what replay says.
  async failure() {
    run(['generate', 'rect', '-o', 'rect.vtu']);
    run(['run', '--mesh', 'rect.vtu', '--steps', '5', '--frames', 'none', '--out', 'run', '--trace', 't.jsonl', '--quiet']);
    const text = readFileSync(join(work, 't.jsonl'), 'utf8').split('\n');
    // The second flip after line 10, with its first new triangle turned inside out.
    let bad = -1;
    for (let i = 10; i < text.length && bad < 0; i++) if (text[i].startsWith('{"op":"flip"')) bad = i;
    check(bad > 0, 'a flip to plant the failure in');
    const line = JSON.parse(text[bad]);
    line.add[0] = [line.add[0][1], line.add[0][0], line.add[0][2]];
    text[bad] = JSON.stringify(line);
    writeFileSync(join(work, 'planted.jsonl'), text.join('\n'));
    const planted = bad + 1; // 1-based
    const r = replayJson('rect.vtu', 'planted.jsonl');
    equal([r.valid, r.first_failure && r.first_failure.line], [false, planted], 'replay fails at the planted line');
    run(['view', '--mesh', 'rect.vtu', '--trace', 'planted.jsonl', '-o', 'view.html']);
    await withPage('view.html', async (page) => {
      let st = await state(page);
      equal(st.first_failure_line, planted, 'the page knows the first failure');
      // Positions count operation lines: all before the planted one, less the header.
      equal(st.positions, planted - 1, 'replay stopped there: the page ends there');
      await page.click('#fail');
      st = await state(page);
      const f = r.first_failure;
      equal([st.line, st.op, st.ok, st.invariant, st.kind, st.message], [f.line, f.op, false, f.invariant, f.kind, f.message], 'first failure: the line and verdict of replay --json');
      equal(st.violation_elements, (f.elements || []).length, 'the elements the verdict names are highlighted');
      compareLine(st, line, planted, 'rect.vtu', 'planted.jsonl');
      const shown = await page.evaluate(() => ['verdict', 'message'].map((id) => document.getElementById(id).textContent));
      equal(shown, [`${f.invariant} ${f.kind}`, f.message], 'the verdict and its message are on the page as text');
      const listed = await page.$$eval('#violations li', (l) => l.map((e) => e.textContent));
      equal(listed, f.violations, 'every violation replay found is listed');
      await page.keyboard.press('Home');
      await page.keyboard.press('f');
      equal((await state(page)).line, planted, 'the f key: first failure');
      await drawn(page, 'failure');
      // The line before is valid.
      compareLine(await hook(page, 'step', -1), JSON.parse(text[bad - 1]), planted - 1, 'rect.vtu', 'planted.jsonl');
      await hook(page, 'firstFailure');
    });
  },
};

rmSync(work, { recursive: true, force: true });
mkdirSync(work, { recursive: true });
try {
  if (!existsSync(chromium))
    throw new Error(`no Chromium at ${chromium} (scripts/setup.sh installs Debian's chromium)`);
  await cases[which]();
} catch (err) {
  failed++;
  console.log(`FAIL: ${err.stack || err}`);
}
console.log(`viewer ${which}: ${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
