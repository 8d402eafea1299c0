/// \file
/// The footprint of a journal range: what a span of mutations did, as plain data.
///
/// Elements removed (as they were) and added (as they are), vertices created, removed and
/// moved (with positions before and after). Changes undone inside the range cancel out.
/// This one description serves three clients: the invariant checker's per-operation
/// check (I2, I4), the trace writer (docs/trace-format.md), and replay.
#pragma once

#include <algorithm>
#include <cstring>
#include <utility>
#include <vector>

#include "reference/mesh/mesh.hpp"

namespace revmesh {

namespace detail {
/// The entry of v in a flat map sorted by vertex (Footprint::before), or its end if absent.
template <class Entries>
auto entry_of(Entries& entries, VId v) {
  auto it = std::lower_bound(entries.begin(), entries.end(), v,
                             [](const auto& entry, VId id) { return entry.first < id; });
  return it != entries.end() && it->first == v ? it : entries.end();
}
}  // namespace detail

/// What a journal range did to a mesh, as plain data (see the file comment). Built by
/// footprint_since(); read by check_operation(), trace_line() and replay.
template <int D>
struct Footprint {
  /// A vertex's position in both spaces.
  struct VertexState {
    /// The positions in world and material space.
    ///@{
    Point<D> world, material;
    ///@}
  };
  std::vector<Simplex<D>> removed;    ///< elements present before and gone after
  std::vector<Simplex<D>> added;      ///< elements present after and not before
  std::vector<VId> new_vertices;      ///< created in the range and alive after
  std::vector<VId> moved;             ///< alive before and after, some position changed
  std::vector<VId> removed_vertices;  ///< alive before and dead after
  /// The slots of `removed` and `added`, in the same order (an added element may reuse a
  /// slot the range freed).
  ///@{
  std::vector<EId> removed_ids, added_ids;
  ///@}
  /// Positions before the range of every moved or removed vertex, sorted by vertex (a
  /// flat map: a footprint is rebuilt for every candidate operation, into the same room).
  std::vector<std::pair<VId, VertexState>> before;

  /// True iff the range changed nothing.
  bool empty() const {
    return removed.empty() && added.empty() && new_vertices.empty() && moved.empty() &&
           removed_vertices.empty();
  }
  /// Empties every list, keeping its room.
  void clear() {
    removed.clear();
    added.clear();
    new_vertices.clear();
    moved.clear();
    removed_vertices.clear();
    removed_ids.clear();
    added_ids.clear();
    before.clear();
  }
  /// Position of v in space s before the range (v must have existed then): from `before`,
  /// else its position in m now.
  const Point<D>& position_before(const Mesh<D>& m, Space s, VId v) const {
    const auto it = detail::entry_of(before, v);
    if (it == before.end()) return m.position(s, v);
    return s == Space::world ? it->second.world : it->second.material;
  }
};

/// Footprint of the journal records from `begin` (a Mesh::mark()) to the end of m's
/// journal, with m as it is now, into fp (its lists' room reused). Changes undone inside
/// the range cancel out; an element removed and re-added with the same vertices counts as
/// removed and added.
template <int D>
void footprint_since(const Mesh<D>& m, std::size_t begin, Footprint<D>& fp) {
  fp.clear();
  const auto& j = m.journal();
  std::vector<EId>& added_ids = fp.added_ids;  // element slots created in the range
  std::vector<VId>& new_ids = fp.new_vertices;
  auto erase_one = [](std::vector<std::int32_t>& v, std::int32_t x) {
    auto it = std::find(v.begin(), v.end(), x);
    if (it == v.end()) return false;
    v.erase(it);
    return true;
  };
  // A vertex's position before the range is the one its oldest record of each space
  // saved (a removal saves both); a space without a record has not changed.
  for (std::size_t k = begin; k < j.size(); ++k) {
    const RecordKind kind = j[k].kind;
    if (kind == RecordKind::set_world || kind == RecordKind::set_material ||
        kind == RecordKind::remove_vertex)
      fp.before.push_back({j[k].id, {}});
  }
  std::sort(fp.before.begin(), fp.before.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  fp.before.erase(std::unique(fp.before.begin(), fp.before.end(),
                              [](const auto& a, const auto& b) { return a.first == b.first; }),
                  fp.before.end());
  for (auto& [v, st] : fp.before) st = {m.world(v), m.material(v)};
  // Walked backwards, the oldest record of a vertex is the last one applied.
  auto state_of = [&](VId v) -> typename Footprint<D>::VertexState& {
    return detail::entry_of(fp.before, v)->second;  // every such vertex has its entry
  };
  for (std::size_t k = j.size(); k-- > begin;) {
    const Record& r = j[k];
    if (r.kind == RecordKind::set_world) state_of(r.id).world = j.position(r);
    if (r.kind == RecordKind::set_material) state_of(r.id).material = j.position(r);
    if (r.kind == RecordKind::remove_vertex) {
      auto& st = state_of(r.id);
      st.world = j.position(r, 0);
      st.material = j.position(r, 1);
    }
  }
  for (std::size_t k = begin; k < j.size(); ++k) {
    const Record& r = j[k];
    switch (r.kind) {
      case RecordKind::add_element:
        added_ids.push_back(r.id);
        break;
      case RecordKind::remove_element:
        if (!erase_one(added_ids, r.id)) {
          fp.removed.push_back(j.simplex(r));
          fp.removed_ids.push_back(r.id);
        }
        break;
      case RecordKind::add_vertex:
      case RecordKind::revive_vertex:
        new_ids.push_back(r.id);
        break;
      case RecordKind::remove_vertex:
        if (!erase_one(new_ids, r.id)) fp.removed_vertices.push_back(r.id);
        break;
      default:
        break;
    }
  }
  for (EId e : added_ids) fp.added.push_back(m.element(e));
  // Created vertices have no "before"; a removed-then-recreated slot is both.
  auto in = [](const std::vector<VId>& list, VId v) {
    return std::find(list.begin(), list.end(), v) != list.end();
  };
  fp.before.erase(std::remove_if(fp.before.begin(), fp.before.end(),
                                 [&](const auto& entry) {
                                   return in(new_ids, entry.first) &&
                                          !in(fp.removed_vertices, entry.first);
                                 }),
                  fp.before.end());
  auto same = [](const Point<D>& a, const Point<D>& b) {
    return std::memcmp(a.data(), b.data(), sizeof a) == 0;
  };
  for (const auto& [v, st] : fp.before) {
    if (!m.vertex_alive(v) || in(new_ids, v)) continue;
    if (!same(st.world, m.world(v)) || !same(st.material, m.material(v))) fp.moved.push_back(v);
  }
}

/// The same, as a new footprint.
template <int D>
Footprint<D> footprint_since(const Mesh<D>& m, std::size_t begin) {
  Footprint<D> fp;
  footprint_since(m, begin, fp);
  return fp;
}

/// What a journal range touched, as the mesh is now, for check_region: every alive
/// element added in the range or containing a vertex that moved; the vertices whose stars
/// gained or lost elements; the vertices whose stars only moved. In one pass over the
/// records, without building a footprint (a whole remeshing step may hold many thousands
/// of records). Each list sorted, without repeats.
template <int D>
struct Touched {
  std::vector<EId> elements;  ///< alive elements added, or containing a moved vertex
  /// stars_changed: vertices whose stars gained or lost elements; stars_moved: vertices of
  /// elements that a moved vertex reshaped.
  ///@{
  std::vector<VId> stars_changed, stars_moved;
  ///@}
};

/// The Touched sets of the journal records from `begin` to the end of m's journal: the
/// arguments of check_region() for that range. Each id enters its list once (a bit per
/// slot says it is in): a busy step of a large mesh names some vertices hundreds of times,
/// and lists with the repeats, sorted and cut afterwards, were the largest allocation at
/// the end of such a step.
template <int D>
Touched<D> touched_since(const Mesh<D>& m, std::size_t begin) {
  const auto& j = m.journal();
  Touched<D> t;
  const auto nv = static_cast<std::size_t>(m.vertex_slots());
  std::vector<bool> changed(nv), moved(nv), reshaped(nv);
  std::vector<bool> element_in(static_cast<std::size_t>(m.element_slots()));
  auto once = [](std::vector<bool>& in, std::vector<std::int32_t>& list, std::int32_t id) {
    const auto k = static_cast<std::size_t>(id);
    if (k >= in.size()) in.resize(k + 1);  // (defensive: the range's ids are slots of m)
    if (in[k]) return;
    in[k] = true;
    list.push_back(id);
  };
  std::vector<VId> moved_list;
  for (std::size_t k = begin; k < j.size(); ++k) {
    const Record& r = j[k];
    switch (r.kind) {
      case RecordKind::add_element:
        if (m.element_alive(r.id)) {
          once(element_in, t.elements, r.id);
          for (VId v : m.element(r.id)) once(changed, t.stars_changed, v);
        }
        break;
      case RecordKind::remove_element:
        for (VId v : j.simplex(r)) once(changed, t.stars_changed, v);
        break;
      case RecordKind::set_world:
      case RecordKind::set_material:
        once(moved, moved_list, r.id);
        break;
      default:
        break;
    }
  }
  for (VId v : moved_list) {  // (in any order: the lists are sorted below)
    if (!m.vertex_alive(v)) continue;
    for (EId e : m.incident(v)) {
      once(element_in, t.elements, e);
      for (VId w : m.element(e)) once(reshaped, t.stars_moved, w);
    }
  }
  std::sort(t.elements.begin(), t.elements.end());
  std::sort(t.stars_changed.begin(), t.stars_changed.end());
  std::sort(t.stars_moved.begin(), t.stars_moved.end());
  return t;
}

}  // namespace revmesh
