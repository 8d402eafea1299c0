// The mesh as it is after each trace line, rebuilt from the data revmesh wrote.
//
// Everything here is bookkeeping of numbers computed in C++ (reference/cli/cmd_view.cpp):
// which element slot holds which vertices, which elements are neighbours, where each
// vertex is in both spaces, and each element's quality and energy. Applying a line
// copies its data into these arrays; nothing is derived from coordinates. Like revmesh's
// own mesh journal, every write records the value it overwrites, so a line is undone by
// playing its records backwards and stepping back is exact.

export class Model {
  constructor(data) {
    const D = data.dimension;
    this.D = D;
    this.K = D + 1; // vertices per element
    this.lines = data.lines;
    const V = data.vertex_slots;
    const E = data.element_slots;
    const s = data.start;
    this.world = new Float32Array(V * D); // as WebGL draws them
    this.material = new Float32Array(V * D);
    this.world.set(s.world);
    this.material.set(s.material);
    this.vertexAlive = new Uint8Array(V);
    this.vertexAlive.fill(1, 0, s.world.length / D);
    this.elements = new Int32Array(E * this.K).fill(-1);
    this.elements.set(s.elements);
    this.elementAlive = new Uint8Array(E);
    this.elementAlive.fill(1, 0, s.elements.length / this.K);
    this.adjacency = new Int32Array(E * this.K).fill(-1);
    this.adjacency.set(s.adjacency);
    // One value array per measure (quality, energy); NaN stands for "inverted or
    // degenerate" (the JSON null revmesh writes for an infinite energy).
    this.values = data.measures.map((_, k) => {
      const a = new Float32Array(E).fill(NaN);
      const src = s.values[k];
      for (let e = 0; e < src.length; e++) a[e] = src[e] === null ? NaN : src[e];
      return a;
    });
    this.position = 0; // number of lines applied
    this.undo = []; // per applied line: its records and what the page shows for it
  }

  vertexSlots() {
    return this.vertexAlive.length;
  }
  elementSlots() {
    return this.elementAlive.length;
  }
  positions(space) {
    return space === 'world' ? this.world : this.material;
  }

  // Applies line number `position` (0-based index into lines). Returns the set of element
  // slots whose drawing may have changed.
  forward(dirty) {
    const line = this.lines[this.position];
    if (changesTopology(line)) dirty.topology = true;
    const { D, K } = this;
    const rec = [];
    const set = (array, i, v) => {
      rec.push(array, i, array[i]);
      array[i] = v;
    };
    // What the removed elements were, for their ghosts: vertices and positions as they
    // were before the line.
    const ghost = { world: [], material: [], values: this.values.map(() => []) };
    for (const e of line.removed) {
      for (let i = 0; i < K; i++) {
        const v = this.elements[e * K + i];
        for (let c = 0; c < D; c++) {
          ghost.world.push(this.world[v * D + c]);
          ghost.material.push(this.material[v * D + c]);
        }
      }
      this.values.forEach((a, k) => ghost.values[k].push(a[e]));
      set(this.elementAlive, e, 0);
      dirty.add(e);
    }
    const added = line.added;
    for (let j = 0; j < added.length; j += K + 1) {
      const e = added[j];
      for (let i = 0; i < K; i++) set(this.elements, e * K + i, added[j + 1 + i]);
      set(this.elementAlive, e, 1);
      dirty.add(e);
    }
    const place = (list) => {
      for (let j = 0; j < list.length; j += 1 + 2 * D) {
        const v = list[j];
        for (let c = 0; c < D; c++) {
          set(this.world, v * D + c, list[j + 1 + c]);
          set(this.material, v * D + c, list[j + 1 + D + c]);
        }
        set(this.vertexAlive, v, 1);
      }
    };
    place(line.new_vertices);
    place(line.moved);
    for (const v of line.died) set(this.vertexAlive, v, 0);
    const adj = line.adjacency; // rows of the added elements
    for (let j = 0; j < adj.length; j += K + 1) {
      const e = adj[j];
      for (let i = 0; i < K; i++) set(this.adjacency, e * K + i, adj[j + 1 + i]);
      dirty.add(e);
    }
    const links = line.links; // single entries of other elements: slot, local index, neighbour
    for (let j = 0; j < links.length; j += 3) {
      set(this.adjacency, links[j] * K + links[j + 1], links[j + 2]);
      dirty.add(links[j]);
    }
    const vals = line.values;
    const M = this.values.length;
    for (let j = 0; j < vals.length; j += M + 1) {
      const e = vals[j];
      for (let k = 0; k < M; k++) {
        const x = vals[j + 1 + k];
        set(this.values[k], e, x === null ? NaN : x);
      }
      dirty.add(e);
    }
    this.undo.push({ rec, ghost });
    this.position++;
  }

  // Undoes the last applied line.
  backward(dirty) {
    const { rec } = this.undo.pop();
    for (let j = rec.length - 3; j >= 0; j -= 3) rec[j][rec[j + 1]] = rec[j + 2];
    this.position--;
    const line = this.lines[this.position];
    if (changesTopology(line)) dirty.topology = true;
    for (const e of line.removed) dirty.add(e);
    const K = this.K;
    for (let j = 0; j < line.added.length; j += K + 1) dirty.add(line.added[j]);
    for (let j = 0; j < line.adjacency.length; j += K + 1) dirty.add(line.adjacency[j]);
    for (let j = 0; j < line.links.length; j += 3) dirty.add(line.links[j]);
    const M = this.values.length;
    for (let j = 0; j < line.values.length; j += M + 1) dirty.add(line.values[j]);
  }

  // Moves to `position` (0 = the start mesh, lines.length = after the last judged line).
  seek(position, dirty) {
    position = Math.max(0, Math.min(this.lines.length, position));
    while (this.position < position) this.forward(dirty);
    while (this.position > position) this.backward(dirty);
  }

  // The line whose result is shown (null at the start).
  current() {
    return this.position > 0 ? this.lines[this.position - 1] : null;
  }
  currentGhost() {
    return this.position > 0 ? this.undo[this.position - 1].ghost : null;
  }
}

// Does the line add or remove elements or change adjacency (and with it which faces are
// drawn)? A line that only moves vertices and changes values (a deformation step, a
// smoothing) does not: \`dirty.topology\` stays unset and the views only redraw.
function changesTopology(line) {
  return line.removed.length > 0 || line.added.length > 0 || line.adjacency.length > 0 || line.links.length > 0;
}
