// The revmesh trace viewer: the page's controls, its text, and the test hook.
//
// The data (mesh, trace lines, replay's verdict of every line, element values) is the
// JSON that `revmesh view` embedded in the page (docs/viewer.md describes it). The page
// shows the mesh after line k in world and material space side by side; stepping moves
// k. Nothing the page says about validity or quality is computed here.
import { WebGLRenderer } from 'three';
import { Dirty, Model } from './model.js';
import { Panel } from './panel.js';
import { ColorScale, drawLegend } from './colors.js';

// A line that moves more vertices than this does not mark them with dots.
const MAX_MOVED_DOTS = 1000;

const t0 = performance.now();
const $ = (id) => document.getElementById(id);

function readData() {
  const text = $('revmesh-data').textContent;
  return JSON.parse(text);
}

class Viewer {
  constructor(data) {
    this.data = data;
    this.model = new Model(data);
    // For each judged line, its place among the lines of its deformation step.
    this.inStep = [];
    let first = 0;
    data.lines.forEach((l, k) => {
      if (k > 0 && l.step !== data.lines[k - 1].step) first = k;
      this.inStep.push(k - first + 1);
    });
    this.stepLength = new Map();
    for (const l of data.lines) this.stepLength.set(l.step, (this.stepLength.get(l.step) || 0) + 1);
    this.scales = data.measures.map((m, k) => Object.assign(new ColorScale(m), { index: k }));
    this.scale = this.scales[data.initial_measure];
    this.showIds = false;
    this.clipAxis = -1;
    this.clipT = 0.5;
    this.clipFlip = false;
    // Large meshes open without antialiasing and without element edges: with software
    // WebGL (no GPU) both cost more than the rest of a frame (docs/performance.md).
    const big = data.start.elements.length / (data.dimension + 1) > 20000;
    this.edges = !big;
    this.renderer = new WebGLRenderer({ antialias: !big });
    this.renderer.setPixelRatio(1);
    this.renderer.setClearColor(0xffffff);
    this.renderer.domElement.id = 'canvas';
    $('views').prepend(this.renderer.domElement);
    this.panels = ['world', 'material'].map(
      (space) => new Panel($(`view-${space}`), this.renderer, this.model, space, data.bounds[space]),
    );
    for (const p of this.panels) p.setEdges(this.edges);
    this.linkCameras();
    this.buildControls();
    // The views change size with the window and with the text above them.
    new ResizeObserver(() => {
      const size = `${$('views').clientWidth}x${$('views').clientHeight}`;
      if (size !== this.size) this.resize(), this.render();
    }).observe($('views'));
    this.resize();
    for (const p of this.panels) p.rebuild(this.scale);
    this.update();
    // Once the first frame is out, prepare the shaders of the highlights.
    requestAnimationFrame(() =>
      setTimeout(() => {
        for (const p of this.panels) p.warmUp();
        this.render();
      }, 0),
    );
  }

  // ---- navigation ---------------------------------------------------------------------
  seek(position) {
    const dirty = new Dirty(this.model.elementSlots());
    this.model.seek(position, dirty);
    for (const p of this.panels) p.refresh(dirty, this.scale);
    this.update();
  }
  step(n) {
    this.seek(this.model.position + n);
  }
  // Shows the result of the line with this file line number (if it was judged).
  gotoLine(line) {
    const k = this.data.lines.findIndex((l) => l.line === line);
    if (k < 0) return false;
    this.seek(k + 1);
    return true;
  }
  firstFailure() {
    const f = this.data.summary.first_failure;
    if (f === null) return false;
    this.seek(f + 1);
    return true;
  }
  // The next (dir = 1) or previous (dir = -1) deformation step's first line.
  stepBoundary(dir) {
    const lines = this.data.lines;
    let k = this.model.position + dir;
    while (k > 0 && k <= lines.length && lines[k - 1].op !== 'deform') k += dir;
    this.seek(k);
  }

  // ---- drawing ------------------------------------------------------------------------
  linkCameras() {
    // Orbiting, panning or zooming one view moves the other the same way. `this.unlinked`
    // is set while a view is placed on its own (focus, home).
    const [a, b] = this.panels;
    const link = (from, to) =>
      from.controls.addEventListener('change', () => {
        if (!this.unlinked) {
          this.unlinked = true;
          to.follow(from);
          this.unlinked = false;
        }
        this.requestRender();
      });
    link(a, b);
    link(b, a);
  }
  requestRender() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.render();
    });
  }
  render() {
    for (const p of this.panels) p.render();
  }
  resize() {
    this.size = `${$('views').clientWidth}x${$('views').clientHeight}`;
    this.renderer.setSize($('views').clientWidth, $('views').clientHeight);
    for (const p of this.panels) p.resize();
  }
  setEdges(on) {
    this.edges = on;
    $('edges').checked = on;
    for (const p of this.panels) p.setEdges(on);
    this.render();
  }
  setMeasure(k) {
    this.scale = this.scales[k];
    $('measure').value = String(k);
    for (const p of this.panels) p.rebuild(this.scale);
    this.update();
    // Once the first frame is out, prepare the shaders of the highlights.
    requestAnimationFrame(() =>
      setTimeout(() => {
        for (const p of this.panels) p.warmUp();
        this.render();
      }, 0),
    );
  }
  setClip(axis, t = this.clipT, flip = this.clipFlip) {
    this.clipAxis = axis;
    this.clipT = t;
    this.clipFlip = flip;
    $('clip-axis').value = String(axis);
    $('clip-t').value = String(Math.round(t * 1000));
    $('clip-flip').checked = flip;
    const clip = axis < 0 ? null : { axis, t, flip };
    for (const p of this.panels) p.setClip(clip, this.scale);
    this.update();
  }
  focus() {
    this.unlinked = true;
    const h = this.highlight();
    for (const p of this.panels) {
      const pts = [...h.removedPoints[p.space]];
      const D = this.model.D;
      const pos = this.model.positions(p.space);
      for (const v of [...h.dots, ...this.cornerIds(h.added)]) for (let k = 0; k < D; k++) pts.push(pos[v * D + k]);
      p.focus(pts);
    }
    this.unlinked = false;
    this.render();
  }
  cornerIds(slots) {
    const out = [];
    const K = this.model.K;
    for (const e of slots) for (let i = 0; i < K; i++) out.push(this.model.elements[e * K + i]);
    return out;
  }

  // What the current line highlights, in slots and vertex ids.
  highlight() {
    const line = this.model.current();
    const K = this.model.K;
    const h = { added: [], removedPoints: { world: [], material: [] }, violation: [], dots: [], badDots: [] };
    if (!line) return h;
    for (let j = 0; j < line.added.length; j += K + 1) h.added.push(line.added[j]);
    const g = this.model.currentGhost();
    h.removedPoints = { world: g.world, material: g.material };
    h.violation = (line.elements || []).filter((e) => this.model.elementAlive[e]);
    const D = this.model.D;
    // Moved vertices are marked unless there are thousands (a deformation line moves
    // every driven vertex: the dots would cover the mesh, and drawing them doubled the
    // time of the step); the text still gives their number.
    const lists = line.moved.length / (1 + 2 * D) > MAX_MOVED_DOTS ? [line.new_vertices] : [line.new_vertices, line.moved];
    for (const list of lists) for (let j = 0; j < list.length; j += 1 + 2 * D) h.dots.push(list[j]);
    h.badDots = (line.vertices || []).filter((v) => this.model.vertexAlive[v]);
    return h;
  }

  update() {
    const h = this.highlight();
    for (const p of this.panels) {
      p.showLine(h);
      p.showLabels(this.labelIds(h));
    }
    this.writeText(h);
    this.render();
  }
  labelIds(h) {
    if (!this.showIds) return null;
    const m = this.model;
    let alive = 0;
    for (let v = 0; v < m.vertexSlots(); v++) alive += m.vertexAlive[v];
    if (alive <= 2000) {
      const ids = [];
      for (let v = 0; v < m.vertexSlots(); v++) if (m.vertexAlive[v]) ids.push(v);
      return ids;
    }
    const ids = new Set([...h.dots, ...h.badDots, ...this.cornerIds(h.added)]);
    const line = m.current();
    if (line) for (const v of line.died) ids.add(v);
    return [...ids].filter((v) => m.vertexAlive[v]);
  }

  // ---- text -----------------------------------------------------------------------------
  state() {
    const line = this.model.current();
    const h = this.highlight();
    const s = this.data.summary;
    return {
      position: this.model.position,
      positions: this.data.lines.length,
      line: line ? line.line : 0,
      op: line ? line.op : '',
      step: line ? line.step : 0,
      verdict: line ? verdictOf(line) : s.start_invalid ? 'start invalid' : 'start',
      ok: line ? line.ok : !s.start_invalid,
      invariant: line ? line.invariant || '' : '',
      kind: line ? line.kind || '' : '',
      message: line ? line.message || '' : '',
      removed: line ? line.removed.length : 0,
      added: h.added.length,
      new_vertices: line ? line.new_vertices.length / (1 + 2 * this.model.D) : 0,
      moved: line ? line.moved.length / (1 + 2 * this.model.D) : 0,
      violation_elements: h.violation.length,
      first_failure_line: s.first_failure === null ? null : this.data.lines[s.first_failure].line,
      measure: this.scale.measure.name,
      clip: this.clipAxis < 0 ? null : { axis: 'xyz'[this.clipAxis], t: this.clipT, flip: this.clipFlip },
      ids: this.showIds,
      edges: this.edges,
      // The mesh the page holds now, and the faces each view draws.
      elements: count(this.model.elementAlive),
      vertices: count(this.model.vertexAlive),
      faces: this.panels.map((p) => p.faceCount()),
    };
  }

  writeText(h) {
    const st = this.state();
    const line = this.model.current();
    const d = this.data;
    $('slider').value = String(st.position);
    const where =
      st.position === 0
        ? 'start mesh (before line 1)'
        : `line ${st.line} · ${st.position} of ${st.positions} judged` +
          (d.steps
            ? ` · step ${st.step} of ${d.steps}, line ${this.inStep[st.position - 1]} of ${this.stepLength.get(st.step)} in it`
            : '');
    $('where').textContent = where;
    $('op').textContent = st.op || '';
    const verdict = $('verdict');
    verdict.textContent = st.verdict;
    verdict.className = st.ok ? (st.kind ? 'note' : 'ok') : 'bad';
    $('message').textContent = line
      ? line.message || ''
      : d.summary.start_invalid
        ? d.summary.start_message
        : '';
    const also = $('violations');
    also.replaceChildren();
    if (line && line.violations)
      for (const v of line.violations) {
        const li = document.createElement('li');
        li.textContent = v;
        also.appendChild(li);
      }
    const sc = this.scale;
    let counts = '';
    if (line) {
      const g = this.model.currentGhost();
      const before = sc.worstOf(g.values[sc.index]);
      const after = sc.worstOf(h.added.map((e) => this.model.values[sc.index][e]));
      counts =
        `removed ${st.removed}` +
        (st.removed ? ` (worst ${sc.measure.name} ${sc.format(before)})` : '') +
        ` · added ${st.added}` +
        (st.added ? ` (worst ${sc.format(after)})` : '') +
        (st.new_vertices ? ` · new vertices ${st.new_vertices}` : '') +
        (st.moved ? ` · moved vertices ${st.moved}${st.moved > MAX_MOVED_DOTS ? ' (too many to mark)' : ''}` : '') +
        (line.elements && line.elements.length ? ` · elements named by the verdict: ${line.elements.join(' ')}` : '') +
        (line.vertices && line.vertices.length ? ` · vertices named: ${line.vertices.join(' ')}` : '');
    }
    $('counts').textContent = counts;
    if (this.legendOf !== sc) drawLegend($('legend'), sc);
    this.legendOf = sc;
  }

  // ---- controls -------------------------------------------------------------------------
  buildControls() {
    const d = this.data;
    const s = d.summary;
    document.title = `revmesh view: ${d.trace}`;
    $('title').textContent = `${d.mesh} + ${d.trace}`;
    let sum = `${d.dimension}D · ${d.start.elements.length / (d.dimension + 1)} elements at the start · ${d.trace_lines} trace lines`;
    if (s.start_invalid) sum += ' · the starting mesh is invalid: nothing replayed';
    else if (s.first_failure === null) sum += ` · all ${d.lines.length} valid`;
    else
      sum += ` · replay stops at line ${d.lines[s.first_failure].line}: ${verdictOf(d.lines[s.first_failure])}`;
    if (d.steps) sum += ` · ${d.steps} deformation steps`;
    $('summary').textContent = sum;
    const slider = $('slider');
    slider.max = String(d.lines.length);
    slider.addEventListener('input', () => this.seek(Number(slider.value)));
    $('first').addEventListener('click', () => this.seek(0));
    $('prev').addEventListener('click', () => this.step(-1));
    $('next').addEventListener('click', () => this.step(1));
    $('last').addEventListener('click', () => this.seek(d.lines.length));
    $('fail').addEventListener('click', () => this.firstFailure());
    $('fail').disabled = s.first_failure === null;
    $('goto').addEventListener('change', () => this.gotoLine(Number($('goto').value)));
    const measure = $('measure');
    d.measures.forEach((m, k) => measure.add(new Option(m.label, String(k))));
    measure.value = String(d.initial_measure);
    measure.addEventListener('change', () => this.setMeasure(Number(measure.value)));
    $('edges').checked = this.edges;
    $('edges').addEventListener('change', () => this.setEdges($('edges').checked));
    $('ids').addEventListener('change', () => {
      this.showIds = $('ids').checked;
      this.update();
    });
    const axis = $('clip-axis');
    const t = $('clip-t');
    const flip = $('clip-flip');
    const clipChanged = () => this.setClip(Number(axis.value), Number(t.value) / 1000, flip.checked);
    axis.addEventListener('change', clipChanged);
    t.addEventListener('input', clipChanged);
    flip.addEventListener('change', clipChanged);
    if (d.dimension === 2) $('clip-box').style.display = 'none';
    $('home').addEventListener('click', () => {
      this.unlinked = true;
      for (const p of this.panels) p.home();
      this.unlinked = false;
      this.render();
    });
    $('focus').addEventListener('click', () => this.focus());
    window.addEventListener('keydown', (e) => this.key(e));
  }
  key(e) {
    if (e.target instanceof HTMLInputElement && e.target.type === 'number') return;
    const big = e.shiftKey ? 10 : 1;
    const actions = {
      ArrowRight: () => this.step(big),
      ArrowLeft: () => this.step(-big),
      ArrowDown: () => this.stepBoundary(1),
      ArrowUp: () => this.stepBoundary(-1),
      PageDown: () => this.step(100),
      PageUp: () => this.step(-100),
      Home: () => this.seek(0),
      End: () => this.seek(this.data.lines.length),
      f: () => this.firstFailure(),
      g: () => $('goto').focus(),
      i: () => {
        $('ids').checked = !$('ids').checked;
        this.showIds = $('ids').checked;
        this.update();
      },
      e: () => this.setEdges(!this.edges),
      m: () => this.setMeasure((this.scales.indexOf(this.scale) + 1) % this.scales.length),
      c: () => this.data.dimension === 3 && this.setClip(this.clipAxis >= 2 ? -1 : this.clipAxis + 1),
      '[': () => this.clipAxis >= 0 && this.setClip(this.clipAxis, Math.max(0, this.clipT - 0.02)),
      ']': () => this.clipAxis >= 0 && this.setClip(this.clipAxis, Math.min(1, this.clipT + 0.02)),
      h: () => $('home').click(),
      z: () => this.focus(),
    };
    const act = actions[e.key];
    if (!act) return;
    e.preventDefault();
    act();
  }
}

function count(flags) {
  let n = 0;
  for (let i = 0; i < flags.length; i++) n += flags[i];
  return n;
}

// "valid", "valid (note: unknown_op)", or "INVARIANT kind" as `revmesh replay` prints it.
function verdictOf(line) {
  if (line.ok) return line.kind ? `valid (note: ${line.kind})` : 'valid';
  return line.invariant === line.kind ? line.kind : `${line.invariant} ${line.kind}`;
}

let viewer = null;
try {
  viewer = new Viewer(readData());
} catch (err) {
  $('summary').textContent = `revmesh view: cannot show this page: ${err.message}`;
  throw err;
}

// The test hook (docs/viewer.md): the page's state and its navigation, for scripts.
window.revmeshViewer = {
  ready: true,
  // Milliseconds from the navigation to the page being ready, and of this script alone.
  readyAt: performance.now(),
  scriptMs: performance.now() - t0,
  state: () => viewer.state(),
  step: (n = 1) => (viewer.step(n), viewer.state()),
  seek: (position) => (viewer.seek(position), viewer.state()),
  gotoLine: (line) => viewer.gotoLine(line) && viewer.state(),
  firstFailure: () => (viewer.firstFailure(), viewer.state()),
  stepBoundary: (dir) => (viewer.stepBoundary(dir), viewer.state()),
  setMeasure: (k) => (viewer.setMeasure(k), viewer.state()),
  setClip: (axis, t, flip = false) => (viewer.setClip('xyz'.indexOf(axis), t, flip), viewer.state()),
  setEdges: (on) => (viewer.setEdges(on), viewer.state()),
  showIds: (on) => (($('ids').checked = on), (viewer.showIds = on), viewer.update(), viewer.state()),
  focus: () => (viewer.focus(), viewer.state()),
  // Each view's drawn triangles, hashed; and the same after rebuilding both views from the
  // model (what the views draw must not depend on how the page got to this line).
  facesDigest: () => viewer.panels.map((p) => p.facesDigest()),
  rebuiltDigest: () => (viewer.panels.forEach((p) => p.rebuild(viewer.scale)), viewer.update(), viewer.panels.map((p) => p.facesDigest())),
  // Non-background pixels of the world and material views, read right after drawing.
  drawnPixels: () => viewer.panels.map((p) => p.drawnPixels()),
};
