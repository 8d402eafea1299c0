// The mesh as it is after each trace line, rebuilt from the data revmesh wrote.
//
// Everything here is bookkeeping of numbers computed in C++ (reference/cli/cmd_view.cpp):
// which element slot holds which vertices, which elements are neighbours, where each
// vertex is in both spaces, and each element's quality and energy. Applying a line
// copies its data into these arrays; nothing is derived from coordinates. Like revmesh's
// own mesh journal, every write records the value it overwrites, so a line is undone by
// playing its records backwards and stepping back is exact.

// The arrays a line writes, by number in a Record (the value arrays from VALUES on).
const [WORLD, MATERIAL, VERTEX_ALIVE, ELEMENTS, ELEMENT_ALIVE, ADJACENCY, VALUES] = [0, 1, 2, 3, 4, 5, 6];

// The writes of one line, in order: which array, which index, the value overwritten. In
// typed arrays sized for the line, so that noting a write allocates nothing and no number
// is boxed. (Every value written fits a double exactly: float32 positions and values,
// int32 ids, uint8 flags.)
class Record {
  constructor(capacity) {
    this.array = new Uint8Array(capacity);
    this.index = new Int32Array(capacity);
    this.old = new Float64Array(capacity);
    this.n = 0;
  }
  note(array, index, old) {
    const n = this.n++;
    this.array[n] = array;
    this.index[n] = index;
    this.old[n] = old;
  }
}

// A set of element slots, as forward() and backward() report them: a flag per slot and
// the list in the order added (a JavaScript Set of tens of thousands of numbers cost
// more than the whole rest of a deformation step). Iterable like a Set; `topology` says
// whether the line changed which elements exist or which are neighbours.
export class Dirty {
  constructor(slots) {
    this.flag = new Uint8Array(slots);
    this.list = [];
    this.topology = false;
  }
  add(e) {
    if (this.flag[e]) return;
    this.flag[e] = 1;
    this.list.push(e);
  }
  has(e) {
    return this.flag[e] === 1;
  }
  get size() {
    return this.list.length;
  }
  [Symbol.iterator]() {
    return this.list[Symbol.iterator]();
  }
}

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

  // Applies line number `position` (0-based index into lines). Adds the element slots
  // whose drawing may have changed to `dirty` (a Dirty).
  forward(dirty) {
    const line = this.lines[this.position];
    if (changesTopology(line)) dirty.topology = true;
    const { D, K, world, material, vertexAlive, elements, elementAlive, adjacency, values } = this;
    const M = values.length;
    // Every write is noted with the value it overwrites; each site writes one array, so
    // the engine keeps them all monomorphic (a deformation line writes some 80,000).
    const rec = new Record(
      line.removed.length +
        line.added.length +
        line.new_vertices.length +
        line.moved.length +
        line.died.length +
        line.adjacency.length +
        line.links.length / 3 +
        line.values.length,
    );
    // What the removed elements were, for their ghosts: vertices and positions as they
    // were before the line.
    const ghost = { world: [], material: [], values: values.map(() => []) };
    for (const e of line.removed) {
      for (let i = 0; i < K; i++) {
        const v = elements[e * K + i];
        for (let c = 0; c < D; c++) {
          ghost.world.push(world[v * D + c]);
          ghost.material.push(material[v * D + c]);
        }
      }
      values.forEach((a, k) => ghost.values[k].push(a[e]));
      rec.note(ELEMENT_ALIVE, e, elementAlive[e]);
      elementAlive[e] = 0;
      dirty.add(e);
    }
    const added = line.added;
    for (let j = 0; j < added.length; j += K + 1) {
      const e = added[j];
      for (let i = 0; i < K; i++) {
        rec.note(ELEMENTS, e * K + i, elements[e * K + i]);
        elements[e * K + i] = added[j + 1 + i];
      }
      rec.note(ELEMENT_ALIVE, e, elementAlive[e]);
      elementAlive[e] = 1;
      dirty.add(e);
    }
    const place = (list) => {
      for (let j = 0; j < list.length; j += 1 + 2 * D) {
        const v = list[j];
        for (let c = 0; c < D; c++) {
          const at = v * D + c;
          rec.note(WORLD, at, world[at]);
          world[at] = list[j + 1 + c];
          rec.note(MATERIAL, at, material[at]);
          material[at] = list[j + 1 + D + c];
        }
        rec.note(VERTEX_ALIVE, v, vertexAlive[v]);
        vertexAlive[v] = 1;
      }
    };
    place(line.new_vertices);
    place(line.moved);
    for (const v of line.died) {
      rec.note(VERTEX_ALIVE, v, vertexAlive[v]);
      vertexAlive[v] = 0;
    }
    const adj = line.adjacency; // rows of the added elements
    for (let j = 0; j < adj.length; j += K + 1) {
      const e = adj[j];
      for (let i = 0; i < K; i++) {
        rec.note(ADJACENCY, e * K + i, adjacency[e * K + i]);
        adjacency[e * K + i] = adj[j + 1 + i];
      }
      dirty.add(e);
    }
    const links = line.links; // single entries of other elements: slot, local index, neighbour
    for (let j = 0; j < links.length; j += 3) {
      const at = links[j] * K + links[j + 1];
      rec.note(ADJACENCY, at, adjacency[at]);
      adjacency[at] = links[j + 2];
      dirty.add(links[j]);
    }
    const vals = line.values;
    for (let j = 0; j < vals.length; j += M + 1) {
      const e = vals[j];
      for (let k = 0; k < M; k++) {
        const x = vals[j + 1 + k];
        rec.note(VALUES + k, e, values[k][e]);
        values[k][e] = x === null ? NaN : x;
      }
      dirty.add(e);
    }
    this.undo.push({ rec, ghost });
    this.position++;
  }

  // Undoes the last applied line: its writes, last first.
  backward(dirty) {
    const { rec } = this.undo.pop();
    const { world, material, vertexAlive, elements, elementAlive, adjacency, values } = this;
    for (let j = rec.n - 1; j >= 0; j--) {
      const i = rec.index[j];
      const old = rec.old[j];
      switch (rec.array[j]) {
        case WORLD:
          world[i] = old;
          break;
        case MATERIAL:
          material[i] = old;
          break;
        case VERTEX_ALIVE:
          vertexAlive[i] = old;
          break;
        case ELEMENTS:
          elements[i] = old;
          break;
        case ELEMENT_ALIVE:
          elementAlive[i] = old;
          break;
        case ADJACENCY:
          adjacency[i] = old;
          break;
        default:
          values[rec.array[j] - VALUES][i] = old;
      }
    }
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
