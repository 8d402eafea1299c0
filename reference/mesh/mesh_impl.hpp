// Implementation of Mesh<D> (included by mesh.hpp).
#pragma once

#include <cstring>
#include <sstream>

namespace revmesh {

namespace detail {
// Whether s holds every one of the n ids at vs. Without early exits: the incidence scans
// that call it reject most elements, and a branch per comparison mispredicts there.
template <int D>
bool contains_all(const Simplex<D>& s, const VId* vs, int n) {
  int held = 0;
  for (int k = 0; k < n; ++k) {
    bool in = false;
    for (int i = 0; i <= D; ++i) in |= s[i] == vs[k];
    held += in;
  }
  return held == n;
}
inline bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
}  // namespace detail

template <int D>
Mesh<D> Mesh<D>::from_soup(std::vector<Point<D>> world, std::vector<Point<D>> material,
                           std::vector<Simplex<D>> elements) {
  if (material.size() != world.size())
    throw std::invalid_argument("world and material must have as many vertices");
  Mesh m;
  const std::size_t nv = world.size();
  m.world_ = std::move(world);
  m.material_ = std::move(material);
  m.elements_ = std::move(elements);
  // Room from the start for an eighth more vertices and elements (the room every later
  // growth leaves): the first insertions of a run then find it, where growing would copy
  // each array while still holding the old one (on a large mesh, that moment was the peak
  // of the whole run).
  detail::make_room(m.world_, nv + 1);
  detail::make_room(m.material_, nv + 1);
  detail::make_room(m.vertex_alive_, nv + 1);
  m.incident_.make_room(nv + 1);
  detail::make_room(m.elements_, m.elements_.size() + 1);
  m.vertex_alive_.assign(nv, 1);
  // Incidence: appending in id order keeps every list sorted. Count first to lay the
  // lists out once, each with room for exactly its elements.
  std::vector<std::int32_t> count(nv, 0);
  for (const auto& s : m.elements_)
    for (int i = 0; i < kVerts; ++i)
      if (std::find(s.begin(), s.begin() + i, s[i]) == s.begin() + i) ++count[s[i]];
  m.incident_.build(count);
  for (EId e = 0; e < m.element_slots(); ++e) {
    const auto& s = m.elements_[e];
    for (int i = 0; i < kVerts; ++i) {
      const auto list = m.incident_[s[i]];
      if (list.empty() || list.back() != e) m.incident_.append(s[i], e);  // repeated vertex: once
    }
  }
  // Adjacency: a facet held by exactly two elements links them. Each facet's holders are
  // found in the incidence list of its vertex with the fewest elements (as link() does),
  // so no list of all facets is built: memory stays at the mesh's own size. Elements with
  // a repeated vertex take no part (see link()).
  detail::make_room(m.adjacency_, m.elements_.size() + 1);
  m.adjacency_.assign(m.elements_.size(), {});
  for (auto& a : m.adjacency_) a.fill(kNone);
  for (EId e = 0; e < m.element_slots(); ++e) {
    if (has_repeated_vertex<D>(m.elements_[e])) continue;
    for (int i = 0; i < kVerts; ++i) {
      if (m.adjacency_[e][i] != kNone) continue;  // linked from the other side
      const Facet<D> f = m.facet(e, i);
      const VId w = m.fewest_incident(f);
      EId other = kNone;
      int found = 0;
      for (EId g : m.incident_[w]) {
        if (g == e) continue;
        const Simplex<D>& t = m.elements_[g];
        bool holds = true;
        for (int k = 0; k < D && holds; ++k)
          if (f[k] != w) holds = std::find(t.begin(), t.end(), f[k]) != t.end();
        if (!holds || has_repeated_vertex<D>(t)) continue;
        other = g;
        if (++found > 1) break;
      }
      if (found == 1) {
        m.adjacency_[e][i] = other;
        m.adjacency_[other][m.local_opposite(other, f)] = e;
      }
    }
  }
  return m;
}

template <int D>
Facet<D> Mesh<D>::facet(EId e, int i) const {
  return facet_of<D>(elements_[e], i);
}

template <int D>
bool Mesh<D>::is_boundary_vertex(VId v) const {
  for (EId e : incident_[v]) {
    const int li = local_index(e, v);
    for (int i = 0; i < kVerts; ++i)
      if (i != li && adjacency_[e][i] == kNone) return true;
  }
  return false;
}

template <int D>
std::vector<std::uint8_t> Mesh<D>::boundary_vertex_flags() const {
  std::vector<std::uint8_t> flags(world_.size(), 0);
  for (EId e = 0; e < element_slots(); ++e) {
    if (!element_alive(e)) continue;
    for (int i = 0; i < kVerts; ++i) {
      if (adjacency_[e][i] != kNone) continue;
      for (int k = 0; k < kVerts; ++k)
        if (k != i) flags[elements_[e][k]] = 1;
    }
  }
  return flags;
}

template <int D>
std::vector<EId> Mesh<D>::elements_containing(const VId* vs, int n) const {
  std::vector<EId> out;
  if (n <= 0 || !vertex_alive(vs[0])) return out;
  for (EId e : incident_[vs[0]])
    if (detail::contains_all<D>(elements_[e], vs + 1, n - 1)) out.push_back(e);
  return out;
}

template <int D>
int Mesh<D>::elements_containing(const VId* vs, int n, EId* out, int cap) const {
  if (n <= 0 || !vertex_alive(vs[0])) return 0;
  // Scan the shortest incidence list among the given vertices.
  VId from = vs[0];
  for (int k = 1; k < n; ++k)
    if (vertex_alive(vs[k]) && incident_[vs[k]].size() < incident_[from].size()) from = vs[k];
  int found = 0;
  for (EId e : incident_[from])
    if (detail::contains_all<D>(elements_[e], vs, n)) {
      if (found < cap) out[found] = e;
      ++found;
    }
  return found;
}

template <int D>
std::vector<VId> Mesh<D>::vertex_neighbors(VId v) const {
  std::vector<VId> out;
  for (EId e : incident_[v])
    for (VId w : elements_[e])
      if (w != v) out.push_back(w);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

template <int D>
EId Mesh<D>::find_element(const Simplex<D>& s) const {
  if (!vertex_alive(s[0])) return kNone;
  for (EId e : incident_[s[0]]) {
    if (detail::contains_all<D>(elements_[e], s.data(), kVerts)) return e;
  }
  return kNone;
}

// ---- linking ------------------------------------------------------------------------

// The vertex of f in the fewest elements: the elements on f are among its.
template <int D>
VId Mesh<D>::fewest_incident(const Facet<D>& f) const {
  VId best = f[0];
  for (int k = 1; k < D; ++k)
    if (incident_[f[k]].size() < incident_[best].size()) best = f[k];
  return best;
}

template <int D>
void Mesh<D>::link(EId e) {
  const auto& s = elements_[e];
  // (A full list grows by a few entries, not by doubling: Incidence::insert.)
  for (int i = 0; i < kVerts; ++i) incident_.insert(s[i], e);
  // An element with a repeated vertex (broken input) has no neighbours.
  if (has_repeated_vertex<D>(s)) return;
  // Re-derive the adjacency of each facet of e from scratch: the facet's elements, found
  // in the incidence list of its vertex with the fewest elements.
  for (int i = 0; i < kVerts; ++i) {
    const Facet<D> f = facet(e, i);
    const VId w = fewest_incident(f);
    EId others[3];
    int found = 0;
    for (EId g : incident_[w]) {
      if (g == e) continue;
      const Simplex<D>& t = elements_[g];
      if (!detail::contains_all<D>(t, f.data(), D) || has_repeated_vertex<D>(t)) continue;
      if (found < 3) others[found] = g;
      ++found;
    }
    if (found == 1) {
      adjacency_[e][i] = others[0];
      adjacency_[others[0]][local_opposite(others[0], f)] = e;
    } else {
      adjacency_[e][i] = kNone;
      // A third element on a facet: nobody on it has a neighbour.
      for (int k = 0; k < std::min(found, 3); ++k)
        adjacency_[others[k]][local_opposite(others[k], f)] = kNone;
    }
  }
}

template <int D>
void Mesh<D>::unlink(EId e) {
  const auto s = elements_[e];
  // (A list that shrank to a quarter of its room gives the rest back: Incidence::erase.)
  for (int i = 0; i < kVerts; ++i) incident_.erase(s[i], e);
  for (int i = 0; i < kVerts; ++i) {
    const Facet<D> f = facet(e, i);
    const EId g = adjacency_[e][i];
    adjacency_[e][i] = kNone;
    if (g != kNone) {
      // A linked facet lies in exactly e and g: g is alone on it now.
      adjacency_[g][local_opposite(g, f)] = kNone;
      continue;
    }
    // A facet on the boundary, or in three or more elements: the facet's remaining
    // elements; two of them become neighbours again (this only happens in broken inputs
    // with three elements on one facet).
    EId others[3];
    int found = 0;
    for (EId g : incident_[fewest_incident(f)]) {
      if (has_repeated_vertex<D>(elements_[g]) ||
          !detail::contains_all<D>(elements_[g], f.data(), D))
        continue;
      if (found < 3) others[found] = g;
      ++found;
    }
    if (found == 2) {
      adjacency_[others[0]][local_opposite(others[0], f)] = others[1];
      adjacency_[others[1]][local_opposite(others[1], f)] = others[0];
    } else if (found == 1) {
      adjacency_[others[0]][local_opposite(others[0], f)] = kNone;
    }
  }
}

template <int D>
int Mesh<D>::local_opposite(EId e, const Facet<D>& f) const {
  for (int i = 0; i < kVerts; ++i)
    if (std::find(f.begin(), f.end(), elements_[e][i]) == f.end()) return i;
  return 0;  // unreachable for an element that contains the facet
}

// ---- primitive mutators -------------------------------------------------------------

template <int D>
EId Mesh<D>::add_element(const Simplex<D>& s) {
  EId e;
  bool appended = free_elements_.empty();
  if (appended) {
    e = element_slots();
    detail::make_room(elements_, elements_.size() + 1);
    detail::make_room(adjacency_, adjacency_.size() + 1);
    elements_.push_back(s);
    adjacency_.push_back({});
    adjacency_.back().fill(kNone);
  } else {
    e = free_elements_.back();
    free_elements_.pop_back();
    elements_[e] = s;
  }
  link(e);
  journal_.push(RecordKind::add_element, e, appended);
  return e;
}

template <int D>
void Mesh<D>::remove_element(EId e) {
  journal_.push(RecordKind::remove_element, e, elements_[e]);
  unlink(e);
  elements_[e].fill(kNone);
  free_elements_.push_back(e);
}

template <int D>
void Mesh<D>::grow_vertex_arrays() {
  const std::size_t n = world_.size() + 1;
  detail::make_room(world_, n);
  detail::make_room(material_, n);
  detail::make_room(vertex_alive_, n);
  incident_.make_room(n);
}

template <int D>
VId Mesh<D>::add_vertex(const Point<D>& w, const Point<D>& m) {
  VId v;
  bool appended = free_vertices_.empty();
  if (appended) {
    v = vertex_slots();
    grow_vertex_arrays();
    world_.push_back(w);
    material_.push_back(m);
    vertex_alive_.push_back(1);
    incident_.push_slot();
  } else {
    v = free_vertices_.back();
    free_vertices_.pop_back();
    world_[v] = w;
    material_[v] = m;
    vertex_alive_[v] = 1;
  }
  journal_.push(RecordKind::add_vertex, v, appended);
  return v;
}

template <int D>
VId Mesh<D>::add_vertex_at(VId id, const Point<D>& w, const Point<D>& m) {
  if (id == vertex_slots() && free_vertices_.empty()) return add_vertex(w, m);
  if (id == vertex_slots()) {
    // Append without touching the free list.
    grow_vertex_arrays();
    world_.push_back(w);
    material_.push_back(m);
    vertex_alive_.push_back(1);
    incident_.push_slot();
    journal_.push(RecordKind::add_vertex, id, true);
    return id;
  }
  if (id < 0 || id > vertex_slots() || vertex_alive_[id])
    throw std::invalid_argument("vertex id " + std::to_string(id) + " is in use or out of range");
  const auto it = std::find(free_vertices_.begin(), free_vertices_.end(), id);
  const auto index = static_cast<std::uint32_t>(it - free_vertices_.begin());
  free_vertices_.erase(it);
  world_[id] = w;
  material_[id] = m;
  vertex_alive_[id] = 1;
  journal_.push_index(RecordKind::revive_vertex, id, index);
  return id;
}

template <int D>
void Mesh<D>::remove_vertex(VId v) {
  if (!incident_[v].empty()) throw std::logic_error("remove_vertex: vertex still in use");
  incident_.release(v);  // a dead vertex holds no room for a list
  const Point<D> both[2] = {world_[v], material_[v]};
  journal_.push(RecordKind::remove_vertex, v, both, 2);
  // A free slot always holds zeros, so that reusing and undoing leaves no trace.
  world_[v].fill(0.0);
  material_[v].fill(0.0);
  vertex_alive_[v] = 0;
  free_vertices_.push_back(v);
}

template <int D>
void Mesh<D>::set_world(VId v, const Point<D>& p) {
  journal_.push(RecordKind::set_world, v, &world_[v], 1);
  world_[v] = p;
}

template <int D>
void Mesh<D>::set_material(VId v, const Point<D>& p) {
  journal_.push(RecordKind::set_material, v, &material_[v], 1);
  material_[v] = p;
}

// ---- undo ---------------------------------------------------------------------------

template <int D>
void Mesh<D>::undo_to(std::size_t mark) {
  while (journal_.size() > mark) {
    const Record r = journal_[journal_.size() - 1];
    switch (r.kind) {
      case RecordKind::add_element:
        unlink(r.id);
        elements_[r.id].fill(kNone);
        if (r.appended) {
          elements_.pop_back();
          adjacency_.pop_back();
        } else {
          free_elements_.push_back(r.id);
        }
        break;
      case RecordKind::remove_element: {
        // LIFO: the slot freed by this removal is on top of the free list.
        free_elements_.pop_back();
        elements_[r.id] = journal_.simplex(r);
        link(r.id);
        break;
      }
      case RecordKind::add_vertex:
        if (r.appended) {
          world_.pop_back();
          material_.pop_back();
          vertex_alive_.pop_back();
          incident_.pop_slot();
        } else {
          world_[r.id].fill(0.0);
          material_[r.id].fill(0.0);
          vertex_alive_[r.id] = 0;
          free_vertices_.push_back(r.id);
        }
        break;
      case RecordKind::revive_vertex:
        world_[r.id].fill(0.0);
        material_[r.id].fill(0.0);
        vertex_alive_[r.id] = 0;
        free_vertices_.insert(
            free_vertices_.begin() + static_cast<std::ptrdiff_t>(journal_.free_index(r)), r.id);
        break;
      case RecordKind::remove_vertex:
        free_vertices_.pop_back();
        world_[r.id] = journal_.position(r, 0);
        material_[r.id] = journal_.position(r, 1);
        vertex_alive_[r.id] = 1;
        break;
      case RecordKind::set_world:
        world_[r.id] = journal_.position(r);
        break;
      case RecordKind::set_material:
        material_[r.id] = journal_.position(r);
        break;
    }
    journal_.pop();
  }
}

// ---- snapshot comparison ------------------------------------------------------------

template <int D>
std::string Mesh<D>::first_difference(const Mesh& o) const {
  std::ostringstream out;
  auto points_differ = [](const std::vector<Point<D>>& a, const std::vector<Point<D>>& b,
                          const char* what, std::ostringstream& os) {
    if (a.size() != b.size()) {
      os << what << " count " << a.size() << " vs " << b.size();
      return true;
    }
    for (std::size_t v = 0; v < a.size(); ++v)
      for (int k = 0; k < D; ++k)
        if (!detail::same_bits(a[v][k], b[v][k])) {
          os << what << " of vertex " << v << " differs in coordinate " << k;
          return true;
        }
    return false;
  };
  if (points_differ(world_, o.world_, "world position", out)) return out.str();
  if (points_differ(material_, o.material_, "material position", out)) return out.str();
  if (vertex_alive_ != o.vertex_alive_) return "vertex liveness differs";
  if (elements_ != o.elements_) {
    if (elements_.size() != o.elements_.size()) return "element slot count differs";
    for (std::size_t e = 0; e < elements_.size(); ++e)
      if (elements_[e] != o.elements_[e]) {
        out << "element " << e << " differs";
        return out.str();
      }
  }
  if (adjacency_ != o.adjacency_) return "adjacency differs";
  if (incident_ != o.incident_) return "vertex incidence differs";
  if (free_vertices_ != o.free_vertices_) return "vertex free list differs";
  if (free_elements_ != o.free_elements_) return "element free list differs";
  return "";
}

template <int D>
bool Mesh<D>::identical(const Mesh& o) const {
  return first_difference(o).empty();
}

}  // namespace revmesh
