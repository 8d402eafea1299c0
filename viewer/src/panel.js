// One view of the mesh in one space (world or material), drawn with three.js.
//
// The elements are drawn as a set of faces, each in a slot of a growing vertex buffer
// (a free list keeps the slots of faces that disappear), so that a trace line, which
// changes a handful of elements, rewrites a handful of slots.
//  - 2D: every alive triangle, with its edges; an orthographic camera (pan, zoom).
//  - 3D: the faces of the *kept* tetrahedra that have no kept tetrahedron on their other
//    side. Without a clipping plane every tetrahedron is kept and this is the surface of
//    the mesh; with one, a tetrahedron is kept when its vertices' mean lies on the kept
//    side, and the cut shows whole interior tetrahedra ("crinkle clip"), each coloured by
//    its own value. Orbit, zoom, pan.
// On top, the current line: the removed elements as ghosts (dashed, as they were before
// the line), the added ones highlighted, the elements and vertices a violation names,
// and new or moved vertices as dots; in 3D these are drawn through the surface.
// Positions and values come from the model; the only arithmetic here is for display:
// which side of the clipping plane a tetrahedron's vertex mean lies on, and the camera.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { CSS2DRenderer, CSS2DObject } from 'three/addons/renderers/CSS2DRenderer.js';

// Local vertex indices of the faces of an element: for a tetrahedron, the face opposite
// vertex i; for a triangle, the triangle itself.
const FACES = {
  2: [[0, 1, 2]],
  3: [
    [1, 2, 3],
    [0, 3, 2],
    [0, 1, 3],
    [0, 2, 1],
  ],
};
const EDGES = {
  2: [
    [0, 1],
    [1, 2],
    [2, 0],
  ],
  3: [
    [0, 1],
    [0, 2],
    [0, 3],
    [1, 2],
    [1, 3],
    [2, 3],
  ],
};

const COLORS = {
  added: 0x00a651,
  removed: 0xff7a00,
  violation: 0xe00000,
  moved: 0x1f4eff,
  edges: 0x202020,
};

// A buffer of triangles (and their three edges) in slots.
class FaceBuffer {
  constructor(capacity, edgeOpacity, lit) {
    this.capacity = 0;
    this.used = 0; // slots below this index may be in use
    this.free = [];
    // Lit in 3D (flat, so each face reads as a plane); unlit in 2D, where the colour is
    // exactly the legend's.
    const Material = lit ? THREE.MeshLambertMaterial : THREE.MeshBasicMaterial;
    this.faceMaterial = new Material({
      vertexColors: true,
      ...(lit ? { flatShading: true } : {}),
      side: THREE.DoubleSide,
      polygonOffset: true,
      polygonOffsetFactor: 1,
      polygonOffsetUnits: 1,
    });
    this.edgeMaterial = new THREE.LineBasicMaterial({
      color: COLORS.edges,
      transparent: edgeOpacity < 1,
      opacity: edgeOpacity,
    });
    this.faces = new THREE.Mesh(new THREE.BufferGeometry(), this.faceMaterial);
    this.edges = new THREE.LineSegments(new THREE.BufferGeometry(), this.edgeMaterial);
    this.faces.frustumCulled = false;
    this.edges.frustumCulled = false;
    this.grow(Math.max(16, capacity));
  }
  // Room for `capacity` slots, keeping those in use.
  grow(capacity) {
    const pos = new Float32Array(capacity * 9);
    const col = new Float32Array(capacity * 9);
    const epos = new Float32Array(capacity * 18);
    if (this.capacity) {
      pos.set(this.pos);
      col.set(this.col);
      epos.set(this.epos);
    }
    this.pos = pos;
    this.col = col;
    this.epos = epos;
    const fg = new THREE.BufferGeometry();
    fg.setAttribute('position', new THREE.BufferAttribute(pos, 3).setUsage(THREE.DynamicDrawUsage));
    fg.setAttribute('color', new THREE.BufferAttribute(col, 3).setUsage(THREE.DynamicDrawUsage));
    const eg = new THREE.BufferGeometry();
    eg.setAttribute('position', new THREE.BufferAttribute(epos, 3).setUsage(THREE.DynamicDrawUsage));
    this.faces.geometry.dispose();
    this.edges.geometry.dispose();
    this.faces.geometry = fg;
    this.edges.geometry = eg;
    for (let s = capacity - 1; s >= this.capacity; s--) this.free.push(s);
    this.capacity = capacity;
    this.lo = Infinity; // dirty slot range since the last upload
    this.hi = -1;
    this.all = true;
  }
  allocate() {
    if (!this.free.length) this.grow(this.capacity * 2);
    const s = this.free.pop();
    this.used = Math.max(this.used, s + 1);
    return s;
  }
  release(s) {
    this.pos.fill(0, s * 9, s * 9 + 9);
    this.epos.fill(0, s * 18, s * 18 + 18);
    this.free.push(s);
    this.touch(s);
  }
  // Writes the triangle of vertices a, b, c (ids into p, D coordinates each; z = 0 in
  // 2D) with colour `color` into slot s.
  write(s, p, D, a, b, c, color) {
    const pos = this.pos;
    const o = s * 9;
    const corners = [a, b, c];
    for (let k = 0; k < 3; k++) {
      const v = corners[k] * D;
      pos[o + 3 * k] = p[v];
      pos[o + 3 * k + 1] = p[v + 1];
      pos[o + 3 * k + 2] = D === 3 ? p[v + 2] : 0;
      this.col[o + 3 * k] = color.r;
      this.col[o + 3 * k + 1] = color.g;
      this.col[o + 3 * k + 2] = color.b;
    }
    // Edges a-b, b-c, c-a.
    const e = this.epos;
    const q = s * 18;
    for (let k = 0; k < 3; k++) {
      const from = o + 3 * k;
      const to = o + 3 * ((k + 1) % 3);
      for (let c2 = 0; c2 < 3; c2++) {
        e[q + 6 * k + c2] = pos[from + c2];
        e[q + 6 * k + 3 + c2] = pos[to + c2];
      }
    }
    this.touch(s);
  }
  touch(s) {
    if (s < this.lo) this.lo = s;
    if (s > this.hi) this.hi = s;
  }
  // Sends the changed slots to the GPU.
  upload() {
    const fg = this.faces.geometry;
    const eg = this.edges.geometry;
    fg.setDrawRange(0, this.used * 3);
    eg.setDrawRange(0, this.used * 6);
    if (this.hi < 0 && !this.all) return;
    const attrs = [
      [fg.attributes.position, 9],
      [fg.attributes.color, 9],
      [eg.attributes.position, 18],
    ];
    for (const [attr, n] of attrs) {
      attr.clearUpdateRanges();
      if (!this.all) attr.addUpdateRange(this.lo * n, (this.hi - this.lo + 1) * n);
      attr.needsUpdate = true;
    }
    this.all = false;
    this.lo = Infinity;
    this.hi = -1;
  }
  // Empties every slot, with room for `capacity` (a buffer much too large or too small
  // is made anew).
  clear(capacity) {
    if (capacity > this.capacity || capacity * 4 < this.capacity) {
      this.capacity = 0;
      this.free = [];
      this.grow(capacity);
    } else {
      this.pos.fill(0);
      this.epos.fill(0);
      this.free = [];
      for (let s = this.capacity - 1; s >= 0; s--) this.free.push(s);
      this.all = true;
    }
    this.used = 0;
  }
}

export class Panel {
  // `renderer` is shared by both views (one WebGL context: one set of shaders, one
  // canvas under both views); each view draws into the rectangle of its `container`.
  constructor(container, renderer, model, space, bounds) {
    this.model = model;
    this.space = space;
    this.D = model.D;
    this.K = model.K;
    this.F = FACES[this.D].length;
    this.bounds = bounds; // [min x, min y, (min z,) max x, ...] over the whole trace
    this.container = container;
    this.renderer = renderer;
    this.labels = new CSS2DRenderer();
    this.labels.domElement.className = 'labels';
    container.appendChild(this.labels.domElement);
    this.scene = new THREE.Scene();
    this.scene.add(new THREE.AmbientLight(0xffffff, 1.6));
    this.light = new THREE.DirectionalLight(0xffffff, 1.6);
    this.scene.add(this.light);

    // Grown as needed; in 3D mostly the surface is drawn, a few faces per element.
    this.buffer = new FaceBuffer(1024, this.D === 3 ? 0.25 : 0.6, this.D === 3);
    this.scene.add(this.buffer.faces, this.buffer.edges);
    this.slot = new Int32Array(model.elementSlots() * this.F).fill(-1);
    this.kept = new Uint8Array(model.elementSlots());
    this.clip = null; // {axis, t, flip}

    this.overlay = new THREE.Group();
    this.scene.add(this.overlay);
    this.labelGroup = new THREE.Group();
    this.scene.add(this.labelGroup);
    this.makeCamera();
  }

  // ---- camera -----------------------------------------------------------------------
  center() {
    const b = this.bounds;
    const D = this.D;
    const c = [0, 0, 0];
    for (let k = 0; k < D; k++) c[k] = (b[k] + b[D + k]) / 2;
    return new THREE.Vector3(c[0], c[1], c[2]);
  }
  radius() {
    const b = this.bounds;
    const D = this.D;
    let r = 0;
    for (let k = 0; k < D; k++) r += ((b[D + k] - b[k]) / 2) ** 2;
    return Math.sqrt(r) || 1;
  }
  makeCamera() {
    const r = this.radius();
    if (this.D === 2) {
      this.camera = new THREE.OrthographicCamera(-r, r, r, -r, -10 * r, 10 * r);
      this.camera.position.copy(this.center()).add(new THREE.Vector3(0, 0, 5 * r));
    } else {
      this.camera = new THREE.PerspectiveCamera(35, 1, r / 100, r * 100);
    }
    this.controls = new OrbitControls(this.camera, this.container);
    if (this.D === 2) {
      this.controls.enableRotate = false;
      this.controls.screenSpacePanning = true;
    }
    this.home();
  }
  home() {
    const r = this.radius();
    const c = this.center();
    this.controls.target.copy(c);
    if (this.D === 2) {
      this.camera.position.set(c.x, c.y, 5 * r);
      this.camera.zoom = 1;
    } else {
      // Looking at the bar from the side and slightly above, its long axis across.
      this.camera.position.copy(c).add(new THREE.Vector3(1.6, -2.2, 1.2).multiplyScalar(r * 1.45));
      this.camera.up.set(0, 0, 1);
    }
    this.camera.updateProjectionMatrix();
    this.controls.update();
  }
  // Centres the camera on points (flat [x, y(, z)] list), keeping its direction.
  focus(points) {
    if (!points.length) return;
    const D = this.D;
    const lo = [Infinity, Infinity, D === 3 ? Infinity : 0];
    const hi = [-Infinity, -Infinity, D === 3 ? -Infinity : 0];
    for (let j = 0; j < points.length; j += D)
      for (let k = 0; k < D; k++) {
        lo[k] = Math.min(lo[k], points[j + k]);
        hi[k] = Math.max(hi[k], points[j + k]);
      }
    const c = new THREE.Vector3((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2);
    const size = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) || this.radius() / 10;
    const offset = this.camera.position.clone().sub(this.controls.target);
    this.controls.target.copy(c);
    if (this.D === 2) {
      this.camera.position.set(c.x, c.y, this.camera.position.z);
      this.camera.zoom = Math.min(50, this.radius() / (2 * size));
    } else {
      offset.setLength(size * 4);
      this.camera.position.copy(c).add(offset);
    }
    this.camera.updateProjectionMatrix();
    this.controls.update();
  }
  // Copies the other panel's view direction and zoom, scaled to this panel's size.
  follow(other) {
    const s = this.radius() / other.radius();
    const offset = other.camera.position.clone().sub(other.controls.target).multiplyScalar(s);
    const shift = other.controls.target.clone().sub(other.center()).multiplyScalar(s);
    this.controls.target.copy(this.center()).add(shift);
    this.camera.position.copy(this.controls.target).add(offset);
    this.camera.up.copy(other.camera.up);
    this.camera.zoom = other.camera.zoom;
    this.camera.updateProjectionMatrix();
    this.camera.lookAt(this.controls.target);
  }
  resize() {
    const w = this.container.clientWidth;
    const h = this.container.clientHeight;
    this.labels.setSize(w, h);
    const a = w / Math.max(1, h);
    if (this.D === 2) {
      // Fit the bounding box, with a margin.
      const b = this.bounds;
      let hw = ((b[2] - b[0]) / 2) * 1.08 || 1;
      let hh = ((b[3] - b[1]) / 2) * 1.08 || 1;
      if (hw / hh > a) hh = hw / a;
      else hw = hh * a;
      this.camera.left = -hw;
      this.camera.right = hw;
      this.camera.top = hh;
      this.camera.bottom = -hh;
    } else {
      this.camera.aspect = a;
    }
    this.camera.updateProjectionMatrix();
  }
  // This view's rectangle in the shared canvas, in WebGL's pixels (origin bottom left).
  rect() {
    const canvas = this.renderer.domElement.getBoundingClientRect();
    const box = this.container.getBoundingClientRect();
    const x = Math.round(box.left - canvas.left);
    const y = Math.round(canvas.bottom - box.bottom);
    return [x, y, Math.round(box.width), Math.round(box.height)];
  }
  render() {
    this.light.position.copy(this.camera.position);
    this.buffer.upload();
    const [x, y, w, h] = this.rect();
    this.renderer.setViewport(x, y, w, h);
    this.renderer.setScissor(x, y, w, h);
    this.renderer.setScissorTest(true);
    this.renderer.render(this.scene, this.camera);
    if (this.labelGroup.children.length) this.labels.render(this.scene, this.camera);
  }

  // Pixels drawn in something else than the background, read right after drawing (for
  // the tests; a canvas never drawn reads as transparent, and counts nothing).
  drawnPixels() {
    this.render();
    const gl = this.renderer.getContext();
    const [x, y, w, h] = this.rect();
    const px = new Uint8Array(w * h * 4);
    gl.readPixels(x, y, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    let n = 0;
    for (let i = 0; i < px.length; i += 4)
      if (px[i + 3] !== 0 && (px[i] !== 255 || px[i + 1] !== 255 || px[i + 2] !== 255)) n++;
    return n;
  }

  // ---- the mesh -----------------------------------------------------------------------
  point(v) {
    const p = this.model.positions(this.space);
    const D = this.D;
    return [p[v * D], p[v * D + 1], D === 3 ? p[v * D + 2] : 0];
  }
  // Is element e drawn as part of the (clipped) mesh?
  keeps(e) {
    const m = this.model;
    if (!m.elementAlive[e]) return false;
    if (!this.clip || this.D === 2) return true;
    const { axis, t, flip } = this.clip;
    const b = this.bounds;
    const level = b[axis] + t * (b[this.D + axis] - b[axis]);
    let mean = 0;
    const p = m.positions(this.space);
    for (let i = 0; i < this.K; i++) mean += p[m.elements[e * this.K + i] * this.D + axis];
    mean /= this.K;
    return flip ? mean >= level : mean <= level;
  }
  // Is face i of element e drawn?
  shows(e, i) {
    if (!this.kept[e]) return false;
    if (this.D === 2) return true;
    const n = this.model.adjacency[e * this.K + i];
    return n < 0 || !this.kept[n];
  }
  refreshFace(e, i, scale) {
    const f = e * this.F + i;
    const want = this.shows(e, i);
    let s = this.slot[f];
    if (!want) {
      if (s >= 0) {
        this.buffer.release(s);
        this.slot[f] = -1;
      }
      return;
    }
    if (s < 0) s = this.slot[f] = this.buffer.allocate();
    const el = this.model.elements;
    const loc = FACES[this.D][i];
    const base = e * this.K;
    this.buffer.write(
      s,
      this.model.positions(this.space),
      this.D,
      el[base + loc[0]],
      el[base + loc[1]],
      el[base + loc[2]],
      scale.color(this.model.values[scale.index][e]),
    );
  }
  // Redraws the elements in `dirty` (a Dirty: a set of slots) and, in 3D, their neighbours, whose
  // faces show or hide when an element appears, disappears or crosses the plane.
  refresh(dirty, scale) {
    const m = this.model;
    if (!dirty.topology && this.redraw(dirty, scale)) return;
    if (dirty.size * 4 > m.elementSlots()) return this.rebuild(scale);
    for (const e of dirty) this.kept[e] = this.keeps(e) ? 1 : 0;
    const todo = new Set(dirty);
    if (this.D === 3)
      for (const e of dirty)
        for (let i = 0; i < this.K; i++) {
          const n = m.adjacency[e * this.K + i];
          if (n >= 0) todo.add(n);
        }
    for (const e of todo) for (let i = 0; i < this.F; i++) this.refreshFace(e, i, scale);
  }
  // Lines that changed no topology (a deformation step moves thousands of vertices and
  // recolours tens of thousands of elements): if no element entered or left the clipped
  // part either, the same faces are drawn, so only the drawn faces of the elements in
  // `dirty` are written again, instead of a rebuild of every face. False if some element
  // did cross the clipping plane (then refresh() does the full work).
  redraw(dirty, scale) {
    for (const e of dirty) if ((this.keeps(e) ? 1 : 0) !== this.kept[e]) return false;
    const F = this.F;
    for (const e of dirty) for (let i = 0; i < F; i++) if (this.slot[e * F + i] >= 0) this.refreshFace(e, i, scale);
    return true;
  }
  rebuild(scale) {
    const m = this.model;
    const E = m.elementSlots();
    for (let e = 0; e < E; e++) this.kept[e] = this.keeps(e) ? 1 : 0;
    this.slot.fill(-1);
    let faces = 0;
    for (let e = 0; e < E; e++) for (let i = 0; i < this.F; i++) faces += this.shows(e, i) ? 1 : 0;
    this.buffer.clear(Math.ceil(faces * 1.25) + 64);
    for (let e = 0; e < E; e++) for (let i = 0; i < this.F; i++) this.refreshFace(e, i, scale);
  }
  // For the tests: the drawn triangles (positions and colours) as one sorted list,
  // hashed, so that two ways of arriving at the same drawing can be compared.
  facesDigest() {
    const b = this.buffer;
    const free = new Set(b.free);
    const tris = [];
    for (let s = 0; s < b.used; s++) {
      if (free.has(s)) continue;
      tris.push(Array.from(b.pos.subarray(s * 9, s * 9 + 9)).join(',') + ';' + Array.from(b.col.subarray(s * 9, s * 9 + 9)).join(','));
    }
    tris.sort();
    let h = 2166136261;
    for (const t of tris) for (let i = 0; i < t.length; i++) h = Math.imul(h ^ t.charCodeAt(i), 16777619) >>> 0;
    return { triangles: tris.length, hash: h };
  }
  faceCount() {
    return this.buffer.capacity - this.buffer.free.length;
  }
  setEdges(on) {
    this.buffer.edges.visible = on;
  }
  setClip(clip, scale) {
    this.clip = clip;
    this.rebuild(scale);
  }

  // ---- the current line ---------------------------------------------------------------
  // highlight: {added: [slots], removedPoints: flat coordinates of the ghosts' vertices
  // (K per element, D each), violation: [slots], dots: [vertex ids], badDots: [ids]}.
  showLine(h) {
    // The overlay's materials are made once: a material disposed and made again each
    // step would cost a shader compilation per step.
    if (!this.overlayMaterials) this.overlayMaterials = this.makeOverlayMaterials();
    const mats = this.overlayMaterials;
    for (const o of this.overlay.children) o.geometry.dispose();
    this.overlay.clear();
    const D = this.D;
    const K = this.K;
    const edgesOf = (corners) => {
      const out = [];
      for (let j = 0; j < corners.length; j += K)
        for (const [a, b] of EDGES[D]) out.push(...corners[j + a], ...corners[j + b]);
      return out;
    };
    const cornersOfSlots = (slots) => {
      const out = [];
      for (const e of slots)
        for (let i = 0; i < K; i++) out.push(this.point(this.model.elements[e * K + i]));
      return out;
    };
    const geometry = (coords) => {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute(coords, 3));
      return g;
    };
    const lines = (coords, mat) => {
      if (!coords.length) return;
      const l = new THREE.LineSegments(geometry(coords), mat);
      if (mat.isLineDashedMaterial) l.computeLineDistances();
      l.renderOrder = 2;
      this.overlay.add(l);
    };
    const faces = (corners, mat) => {
      if (!corners.length) return;
      const coords = [];
      for (let j = 0; j < corners.length; j += K)
        for (const f of FACES[D]) for (const i of f) coords.push(...corners[j + i]);
      const mesh = new THREE.Mesh(geometry(coords), mat);
      mesh.renderOrder = 1;
      this.overlay.add(mesh);
    };
    const dots = (ids, mat) => {
      if (!ids.length) return;
      const coords = [];
      for (const v of ids) coords.push(...this.point(v));
      const p = new THREE.Points(geometry(coords), mat);
      p.renderOrder = 3;
      this.overlay.add(p);
    };
    const ghost = [];
    const gp = h.removedPoints[this.space];
    for (let j = 0; j < gp.length; j += D) ghost.push([gp[j], gp[j + 1], D === 3 ? gp[j + 2] : 0]);
    faces(ghost, mats.removedFaces);
    lines(edgesOf(ghost), mats.removedEdges);
    const added = cornersOfSlots(h.added);
    faces(added, mats.addedFaces);
    lines(edgesOf(added), mats.addedEdges);
    const bad = cornersOfSlots(h.violation);
    faces(bad, mats.badFaces);
    lines(edgesOf(bad), mats.badEdges);
    dots(h.dots, mats.dots);
    dots(h.badDots, mats.badDots);
  }
  // Compiles the overlay's shaders ahead of the first line that needs them (with software
  // WebGL a compilation takes a tenth of a second or more).
  warmUp() {
    if (!this.overlayMaterials) this.overlayMaterials = this.makeOverlayMaterials();
    const scene = new THREE.Scene();
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute([0, 0, 0, 1, 0, 0, 0, 1, 0], 3));
    for (const m of Object.values(this.overlayMaterials)) {
      const o = m.isPointsMaterial
        ? new THREE.Points(g, m)
        : m.isLineBasicMaterial
          ? new THREE.LineSegments(g, m)
          : new THREE.Mesh(g, m);
      scene.add(o);
    }
    // Drawn once too: a program's first use finishes its compilation (three.js then
    // checks it); the views are drawn again right after, in the same frame.
    this.renderer.compile(scene, this.camera);
    const [x, y, w, h] = this.rect();
    this.renderer.setViewport(x, y, w, h);
    this.renderer.setScissor(x, y, w, h);
    this.renderer.setScissorTest(true);
    this.renderer.render(scene, this.camera);
    g.dispose();
  }
  makeOverlayMaterials() {
    const through = this.D === 3; // drawn through the surface in 3D
    const r = this.radius();
    const faces = (color, opacity) =>
      new THREE.MeshBasicMaterial({
        color,
        transparent: true,
        opacity,
        side: THREE.DoubleSide,
        depthTest: !through,
        depthWrite: false,
      });
    const edges = (color) => new THREE.LineBasicMaterial({ color, depthTest: !through });
    const dots = (color, size) =>
      new THREE.PointsMaterial({ color, size, sizeAttenuation: false, depthTest: !through });
    return {
      removedFaces: faces(COLORS.removed, 0.12),
      removedEdges: new THREE.LineDashedMaterial({
        color: COLORS.removed,
        dashSize: r / 60,
        gapSize: r / 90,
        depthTest: !through,
      }),
      addedFaces: faces(COLORS.added, through ? 0.18 : 0.3),
      addedEdges: edges(COLORS.added),
      badFaces: faces(COLORS.violation, 0.3),
      badEdges: edges(COLORS.violation),
      dots: dots(COLORS.moved, 5),
      badDots: dots(COLORS.violation, 8),
    };
  }

  // Vertex ids as labels (null: none).
  showLabels(ids) {
    for (const o of this.labelGroup.children) o.element.remove();
    this.labelGroup.clear();
    if (!ids) return;
    for (const v of ids) {
      const div = document.createElement('div');
      div.className = 'vid';
      div.textContent = String(v);
      const o = new CSS2DObject(div);
      o.position.set(...this.point(v));
      this.labelGroup.add(o);
    }
  }
}
