#include "invariants/checker.hpp"

#include <algorithm>
#include <charconv>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

#include "predicates/filter.hpp"

namespace revmesh {

const char* invariant_name(Invariant i) {
  switch (i) {
    case Invariant::I1_material:
      return "I1";
    case Invariant::I2_world:
      return "I2";
    case Invariant::I3_manifold:
      return "I3";
    case Invariant::I4_domain:
      return "I4";
    case Invariant::I5_revert:
      return "I5";
    case Invariant::data_structure:
      return "data";
  }
  return "?";
}

// ---- report -------------------------------------------------------------------------

bool CheckReport::has(Invariant inv) const {
  return std::any_of(violations.begin(), violations.end(),
                     [&](const Violation& v) { return v.invariant == inv; });
}
bool CheckReport::has(const std::string& kind) const {
  return count(kind) > 0;
}
std::int64_t CheckReport::count(const std::string& kind) const {
  for (const auto& [k, n] : counts)
    if (k == kind) return n;
  return 0;
}
void CheckReport::add(Violation v, std::size_t max_examples) {
  for (auto& [k, n] : counts)
    if (k == v.kind) {
      if (static_cast<std::size_t>(n++) < max_examples) violations.push_back(std::move(v));
      return;
    }
  counts.emplace_back(v.kind, 1);
  violations.push_back(std::move(v));
}
void CheckReport::merge(const CheckReport& other, std::size_t max_examples) {
  for (const auto& [k, n] : other.counts) {
    std::int64_t kept = 0;
    for (const auto& v : other.violations)
      if (v.kind == k) {
        add(v, max_examples);
        ++kept;
      }
    // Account for the examples the other report counted but did not keep.
    for (auto& [k2, n2] : counts)
      if (k2 == k) n2 += n - kept;
  }
}
std::string CheckReport::summary() const {
  std::ostringstream out;
  for (const auto& [k, n] : counts) {
    for (const auto& v : violations)
      if (v.kind == k) {
        out << invariant_name(v.invariant) << " " << k << " (" << n << "): " << v.message << "\n";
        break;
      }
  }
  return out.str();
}

namespace {

std::string ids_text(const std::vector<std::int64_t>& ids) {
  std::ostringstream out;
  for (std::size_t i = 0; i < ids.size(); ++i) out << (i ? " " : "") << ids[i];
  return out.str();
}

// A measure for a message: the nearest double, in its shortest round-trip form (at most
// 17 significant digits). The exact rational goes into Violation::exact.
std::string decimal(double x) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, x);
  return std::string(b, r.ptr);
}

// An element as messages name it (CheckOptions::element_name).
std::string element_text(const CheckOptions& opt, EId e) {
  return opt.element_name ? opt.element_name(e) : std::to_string(e);
}

// Grows a per-slot array to n entries of 0, as the mesh grows its own (an eighth to
// spare, not resize()'s doubling): these arrays follow the element slots, one at a time.
template <class T>
void grow_to(std::vector<T>& v, std::size_t n) {
  if (v.size() >= n) return;
  detail::make_room(v, n);
  v.resize(n, 0);
}

template <class Array>
std::vector<std::int64_t> to_ids(const Array& a) {
  return std::vector<std::int64_t>(a.begin(), a.end());
}

// Sorts the ids of a simplex-like array and returns the parity of the sorting
// permutation (0 even, 1 odd): two elements sharing a facet consistently see it with
// opposite parities.
template <std::size_t N>
int sort_with_parity(std::array<VId, N>& a) {
  int swaps = 0;
  for (std::size_t i = 1; i < N; ++i)
    for (std::size_t j = i; j > 0 && a[j - 1] > a[j]; --j) {
      std::swap(a[j - 1], a[j]);
      ++swaps;
    }
  return swaps & 1;
}

// The exact orientation with the floating-point filter inlined (the checker's inner
// loops call it millions of times); the exact fallback is predicates.cpp's.
template <int D>
int orient_inline(const double* const* p) {
  if constexpr (D == 2)
    return pred::filtered::orient2d(p[0], p[1], p[2]);
  else
    return pred::filtered::orient3d(p[0], p[1], p[2], p[3]);
}

template <int D>
int orientation_of(const Mesh<D>& m, const Simplex<D>& s, Space sp) {
  const double* p[D + 1];
  for (int i = 0; i <= D; ++i) p[i] = m.position(sp, s[i]).data();
  return orient_inline<D>(p);
}

// Orientation of the simplex s with its vertex at local index k replaced by point q.
template <int D>
int orientation_replacing(const Mesh<D>& m, const Simplex<D>& s, Space sp, int k, const double* q) {
  const double* p[D + 1];
  for (int i = 0; i <= D; ++i) p[i] = (i == k) ? q : m.position(sp, s[i]).data();
  return orient_inline<D>(p);
}

// The exact orientations of elements in one space, each computed at most once while the
// memo lives: a check visits each element from up to D+1 vertex stars. One byte per
// element slot, kept between checks: the memo's generation (6 bits) and the sign plus one
// (2 bits); an entry of another generation is not known yet. Every 63rd memo clears the
// array (a byte per slot, where 16-bit entries cleared less often took twice the room).
template <int D>
class OrientationMemo {
 public:
  OrientationMemo(const Mesh<D>& m, Space sp) : m_(m), sp_(sp), st_(storage(sp)) {
    grow_to(st_.entry, static_cast<std::size_t>(m.element_slots()));
    if (++st_.generation == kGenerations) {  // wrapped: start afresh
      std::fill(st_.entry.begin(), st_.entry.end(), 0);
      st_.generation = 1;
    }
    generation_ = st_.generation;
  }
  int sign(EId e) {
    std::uint8_t& x = st_.entry[e];
    if (x >> 2 != generation_) {
      const int o = orientation_of(m_, m_.element(e), sp_);
      x = static_cast<std::uint8_t>(generation_ << 2 | (o + 1));
    }
    return (x & 3) - 1;
  }
  Space space() const { return sp_; }
  // Gives back the per-slot arrays of this thread's memos (none may be alive).
  static void release() {
    storage(Space::world) = Storage{};
    storage(Space::material) = Storage{};
  }

 private:
  static constexpr unsigned kGenerations = 1u << 6;  // generations 1 .. 63; 0: none
  struct Storage {
    std::vector<std::uint8_t> entry;
    unsigned generation = 0;
  };
  static Storage& storage(Space sp) {
    thread_local Storage st[2];
    return st[sp == Space::world ? 0 : 1];
  }
  const Mesh<D>& m_;
  Space sp_;
  Storage& st_;
  unsigned generation_;
};

template <int D>
struct Memos {
  OrientationMemo<D>* world = nullptr;
  OrientationMemo<D>* material = nullptr;
  OrientationMemo<D>* of(Space sp) const { return sp == Space::world ? world : material; }
};

void add_orientation_violation(CheckReport& r, const CheckOptions& opt, Space sp, int o, EId e,
                               const std::vector<std::int64_t>& verts) {
  Violation v;
  v.invariant = sp == Space::material ? Invariant::I1_material : Invariant::I2_world;
  v.kind = std::string(o < 0 ? "inverted_" : "degenerate_") + space_name(sp);
  v.elements = {e};
  v.vertices = verts;
  v.message = "element " + element_text(opt, e) +
              (opt.element_name_shows_vertices ? "" : " (vertices " + ids_text(verts) + ")") +
              " is " + (o < 0 ? "inverted" : "degenerate") + " in " + space_name(sp) + " space";
  r.add(std::move(v), opt.max_examples);
}

}  // namespace

template <int D>
bool star_winding(const Mesh<D>& m, VId v, std::span<const EId> star, Space sp, int& winding);
template <int D>
bool star_winding_memo(const Mesh<D>& m, VId v, std::span<const EId> star, Space sp, int& winding,
                       OrientationMemo<D>* memo);

namespace {

// ---- vertex stars -------------------------------------------------------------------
//
// In 3D the link of v must also be a surface at each of its vertices w: the tets around
// the edge (v, w) form one fan, connected through the facets that contain the edge. Two
// fans meeting only along the edge (a "singular" edge, as a 2-3 flip that creates an
// edge which already exists makes) can pass every other topological test; otherwise
// only the winding of an all-positive interior star notices it. Reports the first
// singular edge. Each edge is checked from its smaller end, so callers check the stars
// of all vertices of every element that changed (check_mesh: every vertex).
template <int D, class NeighborFn>
bool check_edge_fans(const Mesh<D>& m, VId v, NeighborFn neighbor, const CheckOptions& opt,
                     CheckReport& r, const std::vector<VId>* only_to) {
  if constexpr (D != 3) {
    return true;
  } else {
    const auto& star = m.incident(v);
    thread_local std::vector<std::pair<VId, EId>> around;  // (w, tet containing v and w)
    thread_local std::vector<std::uint8_t> reached;
    thread_local std::vector<EId> todo;
    around.clear();
    for (EId e : star)
      for (VId w : m.element(e))
        // Each edge once, from its smaller end; with only_to (sorted), only the edges to
        // those vertices: an edge's fan changed only if a tet holding both ends did.
        if (w > v && (!only_to || std::binary_search(only_to->begin(), only_to->end(), w)))
          around.emplace_back(w, e);
    std::sort(around.begin(), around.end());
    reached.assign(around.size(), 0);
    for (std::size_t a = 0; a < around.size();) {
      std::size_t b = a;
      while (b < around.size() && around[b].first == around[a].first) ++b;
      const VId w = around[a].first;
      // The tets around edge (v, w) are around[a, b), sorted: walk from the first one
      // across the two facets of each that contain the edge.
      std::size_t fan = 1;
      reached[a] = 1;
      todo.assign(1, around[a].second);
      while (!todo.empty()) {
        const EId e = todo.back();
        todo.pop_back();
        const int lv = m.local_index(e, v), lw = m.local_index(e, w);
        for (int i = 0; i < 4; ++i) {  // the two facets opposite neither v nor w
          if (i == lv || i == lw) continue;
          const EId f = neighbor(e, i);
          if (f == kNone) continue;
          const auto it =
              std::lower_bound(around.begin() + a, around.begin() + b, std::make_pair(w, f));
          if (it == around.begin() + b || it->second != f) continue;
          const std::size_t at = static_cast<std::size_t>(it - around.begin());
          if (!reached[at]) {
            reached[at] = 1;
            ++fan;
            todo.push_back(f);
          }
        }
      }
      if (fan != b - a) {
        Violation viol;
        viol.invariant = Invariant::I3_manifold;
        viol.kind = "edge_not_manifold";
        viol.vertices = {v, w};
        for (std::size_t k = a; k < b; ++k) viol.elements.push_back(around[k].second);
        viol.message = "the " + std::to_string(b - a) + " tetrahedra around edge (" +
                       std::to_string(v) + ", " + std::to_string(w) + ") are not one fan: only " +
                       std::to_string(fan) + " are reachable through facets containing the edge";
        r.add(std::move(viol), opt.max_examples);
        return false;
      }
      a = b;
    }
    return true;
  }
}

// The star of v: the elements containing v. It must be connected through facets that
// contain v. If v is interior (no boundary facet contains v), its star must cover a
// neighbourhood of v exactly once: the link of v, seen from v, must wind around it
// exactly once. We count the winding exactly: pick a point p strictly inside one star
// element, and count, with the sign of each element's orientation, the elements whose
// cone at v contains the ray from v through p.
template <int D>
void check_winding(const Mesh<D>& m, VId v, const CheckOptions& opt, CheckReport& r,
                   bool interior_known = false, const Memos<D>& memos = {});

// check_star()'s per-slot walk state, one per thread.
std::vector<std::uint8_t>& star_walk_state() {
  thread_local std::vector<std::uint8_t> state;
  return state;
}

template <int D, class NeighborFn>
void check_star(const Mesh<D>& m, VId v, NeighborFn neighbor, const CheckOptions& opt,
                CheckReport& r, const Memos<D>& memos = {},
                const std::vector<VId>* fans_to = nullptr) {
  const auto& star = m.incident(v);
  if (star.empty()) return;
  // Connectivity by a walk across facets containing v. `state` is indexed by element
  // slot (0: not in the star, 1: in it, 2: walked to); it is all 0 between calls, and
  // shared by every instance of this template (a byte per slot each, otherwise).
  std::vector<std::uint8_t>& state = star_walk_state();
  thread_local std::vector<EId> todo;
  grow_to(state, static_cast<std::size_t>(m.element_slots()));
  for (EId e : star) state[e] = 1;
  todo.assign(1, star[0]);
  state[star[0]] = 2;
  std::size_t count = 1;
  bool boundary = false, foreign = false;
  while (!todo.empty()) {
    const EId e = todo.back();
    todo.pop_back();
    const int lv = m.local_index(e, v);
    for (int i = 0; i <= D; ++i) {
      if (i == lv) continue;
      const EId f = neighbor(e, i);
      if (f == kNone) {
        boundary = true;
        continue;
      }
      const std::uint8_t st = static_cast<std::size_t>(f) < state.size() ? state[f] : 0;
      if (st == 0) {
        foreign = true;  // a neighbour across a facet of v that does not contain v
        continue;
      }
      if (st == 1) {
        state[f] = 2;
        ++count;
        todo.push_back(f);
      }
    }
  }
  for (EId e : star) state[e] = 0;
  if (count != star.size() || foreign) {
    const std::size_t seen_size = count;
    Violation viol;
    viol.invariant = Invariant::I3_manifold;
    viol.kind = "star_not_connected";
    viol.vertices = {v};
    viol.elements = to_ids(star);
    viol.message = "the star of vertex " + std::to_string(v) + " (" + std::to_string(star.size()) +
                   " elements) falls into pieces: only " + std::to_string(seen_size) +
                   " reachable through facets";
    r.add(std::move(viol), opt.max_examples);
    return;
  }
  if (!check_edge_fans<D>(m, v, neighbor, opt, r, fans_to)) return;
  if (boundary) return;
  check_winding<D>(m, v, opt, r, /*interior_known=*/true, memos);
}

// The winding part of check_star: an interior vertex's star covers its neighbourhood
// once, in each space asked for.
template <int D>
void check_winding(const Mesh<D>& m, VId v, const CheckOptions& opt, CheckReport& r,
                   bool interior_known, const Memos<D>& memos) {
  const auto& star = m.incident(v);
  if (star.empty() || (!interior_known && m.is_boundary_vertex(v))) return;
  for (Space sp : {Space::world, Space::material}) {
    if ((sp == Space::world && !opt.world) || (sp == Space::material && !opt.material)) continue;
    int winding = 0;
    if (!star_winding_memo<D>(m, v, star, sp, winding, memos.of(sp)))
      continue;  // a star element not positive: reported as such
    if (sp == Space::world && opt.world_memo && winding == 1) opt.world_memo->set(v, true);
    if (winding != 1) {
      Violation viol;
      viol.invariant = Invariant::I3_manifold;
      viol.kind = std::string("star_not_injective_") + space_name(sp);
      viol.vertices = {v};
      viol.elements = to_ids(star);
      viol.message = "the star of interior vertex " + std::to_string(v) + " covers its " +
                     space_name(sp) + " neighbourhood " + std::to_string(winding) +
                     " times instead of once";
      r.add(std::move(viol), opt.max_examples);
    }
  }
}

}  // namespace

// Winding number of the link of v around v in space sp (see check_star). Returns false
// if it cannot be decided because a star element is degenerate.
template <int D>
bool star_winding(const Mesh<D>& m, VId v, std::span<const EId> star, Space sp, int& winding) {
  return star_winding_memo<D>(m, v, star, sp, winding, nullptr);
}

template <int D>
bool star_winding_of_positive(const Mesh<D>& m, VId v, std::span<const EId> star, Space sp,
                              int& winding) {
  // Try the centroids of the star elements in turn until one gives a generic ray.
  for (std::size_t t = 0; t < star.size(); ++t) {
    const Simplex<D>& s = m.element(star[t]);
    Point<D> p{};
    for (int i = 0; i <= D; ++i)
      for (int k = 0; k < D; ++k) p[k] += m.position(sp, s[i])[k];
    for (int k = 0; k < D; ++k) p[k] /= (D + 1);
    // p must lie strictly inside element t (rounding may push it out of a tiny one).
    bool inside = true;
    for (int i = 0; i <= D && inside; ++i)
      inside = orientation_replacing(m, s, sp, i, p.data()) > 0;
    if (!inside) continue;
    int count = 0;
    bool generic = true;
    for (std::size_t k = 0; k < star.size() && generic; ++k) {
      const Simplex<D>& q = m.element(star[k]);
      const int lv = m.local_index(star[k], v);
      // The ray v->p is in the cone of q at v iff every barycentric coordinate of p for
      // a vertex other than v is positive (q is positive). One negative coordinate puts
      // p, and with it the whole ray, strictly outside the cone; a zero one with no
      // negative one means the ray grazes the cone's boundary: try another p.
      bool outside = false, grazes = false;
      for (int i = 0; i <= D && !outside; ++i) {
        if (i == lv) continue;
        const int o = orientation_replacing(m, q, sp, i, p.data());
        if (o < 0) outside = true;
        if (o == 0) grazes = true;
      }
      if (outside) continue;
      if (grazes) {
        generic = false;
        break;
      }
      ++count;
    }
    if (generic) {
      winding = count;
      return true;
    }
  }
  return false;
}

template <int D>
bool star_winding_memo(const Mesh<D>& m, VId v, std::span<const EId> star, Space sp, int& winding,
                       OrientationMemo<D>* memo) {
  // Only a star of positive elements is judged: a non-positive element is already a
  // violation of I1 / I2 of its own, and with one the winding says nothing new.
  for (EId e : star)
    if ((memo ? memo->sign(e) : orientation_of(m, m.element(e), sp)) <= 0) return false;
  return star_winding_of_positive<D>(m, v, star, sp, winding);
}

namespace {

template <int D>
struct FacetRecord {
  Facet<D> key;  // sorted ids
  EId e;
  std::int8_t i;
  std::int8_t parity;
  bool operator<(const FacetRecord& o) const { return key < o.key || (key == o.key && e < o.e); }
};

template <int D>
void report_facet_group(CheckReport& r, const CheckOptions& opt, const Facet<D>& key,
                        const std::vector<EId>& es) {
  Violation v;
  v.invariant = Invariant::I3_manifold;
  v.kind = "facet_in_" + std::to_string(es.size()) + "_elements";
  v.vertices = to_ids(key);
  v.elements = std::vector<std::int64_t>(es.begin(), es.end());
  v.message = std::string(D == 2 ? "edge " : "triangle ") + ids_text(v.vertices) + " lies in " +
              std::to_string(es.size()) + " elements:";
  for (EId e : es) {
    v.message += ' ';
    v.message += element_text(opt, e);
  }
  r.add(std::move(v), opt.max_examples);
}

template <int D>
void report_same_side(CheckReport& r, const CheckOptions& opt, const Facet<D>& key, EId a, EId b) {
  Violation v;
  v.invariant = Invariant::I3_manifold;
  v.kind = "facet_orientation";
  v.vertices = to_ids(key);
  v.elements = {a, b};
  v.message = "elements " + element_text(opt, a) + " and " + element_text(opt, b) +
              " induce the same orientation on their shared facet " + ids_text(v.vertices) +
              " (they fold over each other)";
  r.add(std::move(v), opt.max_examples);
}

// Every ridge of the boundary (a vertex in 2D, an edge in 3D) must lie in exactly two
// boundary facets, which see it with opposite orientations.
template <int D>
void check_boundary_closed(const std::vector<Facet<D>>& boundary_facets, const CheckOptions& opt,
                           CheckReport& r, const std::vector<VId>* only_through = nullptr) {
  struct Ridge {
    std::array<VId, D - 1> key;
    int parity;
    bool operator<(const Ridge& o) const { return key < o.key; }
  };
  std::vector<Ridge> ridges;
  ridges.reserve(boundary_facets.size() * D);
  for (const auto& f : boundary_facets)
    for (int i = 0; i < D; ++i) {
      // Ridge opposite f[i], oriented like facet() orients facets of elements.
      Ridge rg;
      for (int k = 0, j = 0; k < D; ++k)
        if (k != i) rg.key[j++] = f[k];
      int parity = (D - 1 - i) & 1;
      parity ^= sort_with_parity(rg.key);
      rg.parity = parity;
      ridges.push_back(rg);
    }
  std::sort(ridges.begin(), ridges.end());
  for (std::size_t a = 0; a < ridges.size();) {
    std::size_t b = a;
    while (b < ridges.size() && ridges[b].key == ridges[a].key) ++b;
    const bool ok = (b - a == 2) && ridges[a].parity != ridges[a + 1].parity;
    // With only_through (sorted), ridges through none of those vertices are not judged:
    // the facet list is partial, complete only around them.
    bool judged = !only_through;
    for (std::size_t k = 0; k < D - 1 && !judged; ++k)
      judged = std::binary_search(only_through->begin(), only_through->end(), ridges[a].key[k]);
    if (!ok && judged) {
      Violation v;
      v.invariant = Invariant::I3_manifold;
      v.kind = "boundary_not_closed";
      v.vertices = to_ids(ridges[a].key);
      v.message = std::string("boundary ") + (D == 2 ? "vertex " : "edge ") + ids_text(v.vertices) +
                  " lies in " + std::to_string(b - a) + " boundary facets" +
                  (b - a == 2 ? " with equal orientation" : "") + " instead of two";
      r.add(std::move(v), opt.max_examples);
    }
    a = b;
  }
}

}  // namespace

// ---- whole mesh ---------------------------------------------------------------------

template <int D>
CheckReport check_mesh(const Mesh<D>& m, const CheckOptions& opt) {
  CheckReport r;
  const int n = m.element_slots();
  std::vector<std::uint8_t> usable(n, 0);  // alive, no repeated vertex
  for (EId e = 0; e < n; ++e) {
    if (!m.element_alive(e)) continue;
    const Simplex<D>& s = m.element(e);
    if (has_repeated_vertex<D>(s)) {
      Violation v;
      v.invariant = Invariant::I3_manifold;
      v.kind = "repeated_vertex";
      v.elements = {e};
      v.vertices = to_ids(s);
      v.message = "element " + element_text(opt, e) + " repeats a vertex" +
                  (opt.element_name_shows_vertices ? "" : ": " + ids_text(v.vertices));
      r.add(std::move(v), opt.max_examples);
      ++r.world.degenerate;
      ++r.material.degenerate;
      continue;
    }
    usable[e] = 1;
    for (Space sp : {Space::world, Space::material}) {
      if ((sp == Space::world && !opt.world) || (sp == Space::material && !opt.material)) continue;
      const auto c = m.corners(sp, e);
      const int o = pred::orient<D>(c.data());
      auto& counts = sp == Space::world ? r.world : r.material;
      if (o > 0) {
        ++counts.positive;
        continue;
      }
      (o < 0 ? counts.negative : counts.degenerate)++;
      add_orientation_violation(r, opt, sp, o, e, to_ids(s));
    }
  }
  if (!opt.manifold) return r;

  // Incidence: every vertex's list holds, in increasing order, exactly the alive elements
  // containing it (the facet walk below and the star checks rely on it).
  std::size_t expected = 0, listed = 0;
  bool incidence_ok = true;
  for (EId e = 0; e < n; ++e) {
    if (!m.element_alive(e)) continue;
    Simplex<D> s = m.element(e);
    std::sort(s.begin(), s.end());
    expected += static_cast<std::size_t>(std::unique(s.begin(), s.end()) - s.begin());
  }
  for (VId v = 0; v < m.vertex_slots() && incidence_ok; ++v) {
    if (!m.vertex_alive(v)) {
      incidence_ok = m.incident(v).empty();
      continue;
    }
    const auto& list = m.incident(v);
    listed += list.size();
    for (std::size_t k = 0; k < list.size() && incidence_ok; ++k)
      incidence_ok = m.element_alive(list[k]) && m.local_index(list[k], v) >= 0 &&
                     (k == 0 || list[k - 1] < list[k]);
  }
  if (!incidence_ok || listed != expected) {
    Violation v;
    v.invariant = Invariant::data_structure;
    v.kind = "incidence";
    v.message = "the vertices' incidence lists do not list exactly the elements containing them";
    r.add(std::move(v), opt.max_examples);
    return r;
  }
  // Facets, grouped by their smallest vertex v: each is found once, among the facets of
  // v's star, and sorted there (never a list of all facets: memory stays small). Groups of
  // one are boundary, of two interior (opposite parities required), of three or more a
  // violation. The mesh's own adjacency must agree with these groups (delaunator-style
  // involution): one neighbour across a facet of two elements, none otherwise.
  std::vector<Facet<D>> boundary;
  auto adjacency_violation = [&](EId e, int i, EId want) {
    Violation v;
    v.invariant = Invariant::data_structure;
    v.kind = "adjacency";
    v.elements = {e};
    v.message = "stored neighbour " + std::to_string(m.neighbor(e, i)) + " of element " +
                std::to_string(e) + " across facet " + std::to_string(i) +
                " disagrees with the facets (" + std::to_string(want) + ")";
    r.add(std::move(v), opt.max_examples);
  };
  thread_local std::vector<FacetRecord<D>> recs;
  for (VId v = 0; v < m.vertex_slots(); ++v) {
    if (!m.vertex_alive(v)) continue;
    recs.clear();
    for (EId e : m.incident(v)) {
      if (!usable[e]) continue;
      for (int i = 0; i <= D; ++i) {
        FacetRecord<D> fr{m.facet(e, i), e, static_cast<std::int8_t>(i), 0};
        fr.parity = static_cast<std::int8_t>(sort_with_parity(fr.key));
        if (fr.key[0] == v) recs.push_back(fr);  // v is the facet's smallest vertex
      }
    }
    std::sort(recs.begin(), recs.end());
    for (std::size_t a = 0; a < recs.size();) {
      std::size_t b = a;
      while (b < recs.size() && recs[b].key == recs[a].key) ++b;
      if (b - a == 1) {
        boundary.push_back(m.facet(recs[a].e, recs[a].i));
        if (m.neighbor(recs[a].e, recs[a].i) != kNone)
          adjacency_violation(recs[a].e, recs[a].i, kNone);
      } else if (b - a == 2) {
        const auto &x = recs[a], &y = recs[a + 1];
        if (x.parity == y.parity) report_same_side<D>(r, opt, x.key, x.e, y.e);
        if (m.neighbor(x.e, x.i) != y.e) adjacency_violation(x.e, x.i, y.e);
        if (m.neighbor(y.e, y.i) != x.e) adjacency_violation(y.e, y.i, x.e);
      } else {
        std::vector<EId> es;
        for (std::size_t k = a; k < b; ++k) {
          es.push_back(recs[k].e);
          if (m.neighbor(recs[k].e, recs[k].i) != kNone)
            adjacency_violation(recs[k].e, recs[k].i, kNone);
        }
        report_facet_group<D>(r, opt, recs[a].key, es);
      }
      a = b;
    }
  }
  check_boundary_closed<D>(boundary, opt, r);
  // (The mesh's adjacency, now known to agree with the facets or reported.)
  auto neighbor = [&](EId e, int i) { return m.neighbor(e, i); };
  OrientationMemo<D> world_memo(m, Space::world), material_memo(m, Space::material);
  const Memos<D> memos{&world_memo, &material_memo};
  for (VId v = 0; v < m.vertex_slots(); ++v) {
    if (!m.vertex_alive(v)) continue;
    bool all_usable = true;
    for (EId e : m.incident(v)) all_usable = all_usable && usable[e];
    if (all_usable) check_star<D>(m, v, neighbor, opt, r, memos);
  }
  return r;
}

// ---- local --------------------------------------------------------------------------

namespace {

bool g_certificate_audit = false;

// The stars of verts (sorted, alive) in full: boundary closedness through each vertex,
// connectivity, edge fans, winding.
template <int D>
void check_stars_in_full(const Mesh<D>& m, const std::vector<VId>& verts, const CheckOptions& opt,
                         CheckReport& r, const Memos<D>& memos) {
  // Boundary closedness around the touched vertices: the boundary facets of their stars
  // (each once: sorted by its sorted key).
  std::vector<std::pair<Facet<D>, Facet<D>>> keyed;  // (sorted key, facet)
  for (VId v : verts)
    for (EId e : m.incident(v))
      for (int i = 0; i <= D; ++i) {
        if (m.neighbor(e, i) != kNone || i == m.local_index(e, v)) continue;
        Facet<D> f = m.facet(e, i), key = f;
        std::sort(key.begin(), key.end());
        keyed.emplace_back(key, f);
      }
  std::sort(keyed.begin(), keyed.end());
  std::vector<Facet<D>> boundary;
  for (std::size_t k = 0; k < keyed.size(); ++k)
    if (k == 0 || keyed[k].first != keyed[k - 1].first) boundary.push_back(keyed[k].second);
  // Only ridges through a touched vertex are complete in this partial list: every
  // boundary facet holding such a ridge lies in that vertex's star.
  check_boundary_closed<D>(boundary, opt, r, &verts);
  auto neighbor = [&](EId e, int i) { return m.neighbor(e, i); };
  for (VId v : verts) check_star<D>(m, v, neighbor, opt, r, memos, &verts);
}

// The elements holding each facet of e (facet i: opposite vertex i; e among them), up to
// 8 each in held[i], their number in n[i], from the incidence lists. The D facets through
// the vertex w of e with the shortest list come from one scan of that list (an element
// holds facet i iff it holds every vertex of e but perhaps the i-th); the one opposite w
// from the shortest list among its own vertices.
template <int D>
void facet_holders(const Mesh<D>& m, EId e, EId (&held)[D + 1][8], int (&n)[D + 1]) {
  const Simplex<D>& s = m.element(e);
  int w = 0;
  for (int i = 1; i <= D; ++i)
    if (m.incident(s[i]).size() < m.incident(s[w]).size()) w = i;
  constexpr unsigned kAll = (1u << (D + 1)) - 1;
  for (int i = 0; i <= D; ++i) n[i] = 0;
  for (EId g : m.incident(s[w])) {
    const Simplex<D>& t = m.element(g);
    unsigned mask = 0;  // which vertices of e g holds (without branches: most hold few)
    for (int i = 0; i <= D; ++i) {
      bool in = false;
      for (int j = 0; j <= D; ++j) in |= t[j] == s[i];
      mask |= static_cast<unsigned>(in) << i;
    }
    for (int i = 0; i <= D; ++i)
      if (i != w && (mask | (1u << i)) == kAll) {
        if (n[i] < 8) held[i][n[i]] = g;
        ++n[i];
      }
  }
  const Facet<D> f = m.facet(e, w);
  n[w] = m.elements_containing(f.data(), D, held[w], 8);
}

// check_region; with topology_known (check_operation's certificate, see there) the stars
// of stars_changed are only wound, not walked, and the boundary around them is not
// checked for closedness; with world_known as well, no touched star (changed or moved)
// is even wound (their world windings are certified too, and the material ones are off).
// With orientation_judged the elements' orientations are not computed (check_operation
// has judged them, by its own rule for changed elements, and drops these verdicts).
template <int D>
CheckReport check_region_impl(const Mesh<D>& m, const std::vector<EId>& elements,
                              const std::vector<VId>& stars_changed,
                              const std::vector<VId>& stars_moved, const CheckOptions& opt,
                              bool topology_known, bool world_known = false,
                              bool orientation_judged = false) {
  CheckReport r;
  // What the memo said about these stars was about the mesh before: forget it; the
  // windings below say it again for the mesh now. (With world_known the certificate says
  // it: check_operation sets the memo.)
  if (opt.world_memo && !world_known) {
    for (VId v : stars_changed) opt.world_memo->set(v, false);
    for (VId v : stars_moved) opt.world_memo->set(v, false);
  }
  thread_local std::vector<EId> es;  // scratch: no allocation per operation
  es.clear();
  for (EId e : elements)
    if (m.element_alive(e)) es.push_back(e);
  std::sort(es.begin(), es.end());
  es.erase(std::unique(es.begin(), es.end()), es.end());
  for (EId e : es) {
    const Simplex<D>& s = m.element(e);
    if (has_repeated_vertex<D>(s)) {
      Violation v{Invariant::I3_manifold,
                  "repeated_vertex",
                  {e},
                  to_ids(s),
                  "element " + element_text(opt, e) + " repeats a vertex"};
      r.add(std::move(v), opt.max_examples);
      continue;
    }
    for (Space sp : {Space::world, Space::material}) {
      if (orientation_judged) break;
      if ((sp == Space::world && !opt.world) || (sp == Space::material && !opt.material)) continue;
      const int o = orientation_of(m, s, sp);
      if (o <= 0) add_orientation_violation(r, opt, sp, o, e, to_ids(s));
    }
    if (!opt.manifold) continue;
    // Facets of e: the elements containing each one, from the incidence lists.
    EId held[D + 1][8];
    int n_held[D + 1];
    facet_holders(m, e, held, n_held);
    for (int i = 0; i <= D; ++i) {
      const Facet<D> f = m.facet(e, i);
      const int n_holders = n_held[i];
      const EId* const holders = held[i];  // the first min(n_holders, 8) of them
      const EId* const holders_end = holders + std::min(n_holders, 8);
      if (std::find(holders, holders_end, e) == holders_end) {
        Violation v{Invariant::data_structure,
                    "incidence",
                    {e},
                    to_ids(s),
                    "element " + std::to_string(e) + " is missing from its vertices' incidence"};
        r.add(std::move(v), opt.max_examples);
        continue;
      }
      if (n_holders > 2) {
        report_facet_group<D>(r, opt, f, m.elements_containing(f.data(), D));
        continue;
      }
      const EId other = n_holders == 2 ? (holders[0] == e ? holders[1] : holders[0]) : kNone;
      if (m.neighbor(e, i) != other) {
        Violation v{Invariant::data_structure,
                    "adjacency",
                    {e, other},
                    to_ids(f),
                    "stored neighbour of element " + std::to_string(e) + " across facet " +
                        std::to_string(i) + " is " + std::to_string(m.neighbor(e, i)) +
                        ", the facet's other element is " + std::to_string(other)};
        r.add(std::move(v), opt.max_examples);
      }
      if (other != kNone) {
        // Opposite orientation: the other element's facet must be f reversed.
        const int j = m.local_opposite(other, f);
        auto g = m.facet(other, j);
        auto fk = f;
        // (Reported once per pair when both elements are being checked.)
        const bool seen_from_other = other < e && std::binary_search(es.begin(), es.end(), other);
        if (!seen_from_other && sort_with_parity(fk) == sort_with_parity(g))
          report_same_side<D>(r, opt, fk, e, other);
      }
    }
  }
  if (!opt.manifold) return r;
  thread_local std::vector<VId> verts, moved;  // scratch, as es
  verts.clear();
  moved.clear();
  for (VId v : stars_changed)
    if (m.vertex_alive(v)) verts.push_back(v);
  std::sort(verts.begin(), verts.end());
  verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
  OrientationMemo<D> world_memo(m, Space::world), material_memo(m, Space::material);
  const Memos<D> memos{&world_memo, &material_memo};
  if (world_known) {
    // Certified (with the topology): nothing to compute, the memo stands (see above).
  } else if (topology_known) {
    for (VId v : verts) check_winding<D>(m, v, opt, r, false, memos);
  } else {
    check_stars_in_full(m, verts, opt, r, memos);
  }
  // Stars whose elements are the same but some of whose vertices moved: only the winding
  // (of an interior vertex) can have changed.
  for (VId v : stars_moved)
    if (m.vertex_alive(v) && !std::binary_search(verts.begin(), verts.end(), v)) moved.push_back(v);
  std::sort(moved.begin(), moved.end());
  moved.erase(std::unique(moved.begin(), moved.end()), moved.end());
  if (!world_known)  // (certified too)
    for (VId v : moved) check_winding<D>(m, v, opt, r, false, memos);
  return r;
}

}  // namespace

template <int D>
CheckReport check_region(const Mesh<D>& m, const std::vector<EId>& elements,
                         const std::vector<VId>& stars_changed, const std::vector<VId>& stars_moved,
                         const CheckOptions& opt) {
  return check_region_impl(m, elements, stars_changed, stars_moved, opt, false);
}

void set_certificate_audit(bool on) {
  g_certificate_audit = on;
}

void release_check_memory() {
  OrientationMemo<2>::release();
  OrientationMemo<3>::release();
}

template <int D>
CheckReport check_local(const Mesh<D>& m, const std::vector<EId>& elements,
                        const CheckOptions& opt) {
  std::vector<VId> verts;
  for (EId e : elements)
    if (m.element_alive(e))
      for (VId w : m.element(e)) verts.push_back(w);
  return check_region(m, elements, verts, {}, opt);
}

// ---- one operation ------------------------------------------------------------------

namespace {

// Oriented facets appearing once in a set of simplices (the region's boundary), as
// (sorted key, parity) pairs in increasing order, into out. Each facet is packed into one
// 128-bit integer (its sorted ids, 31 bits each, then the parity), so that the sort that
// pairs equal facets compares integers (this runs twice for every operation checked).
template <int D>
void region_boundary(const std::vector<Simplex<D>>& ss,
                     std::vector<std::pair<Facet<D>, int>>& out) {
  using Key = unsigned __int128;
  thread_local std::vector<Key> all;  // scratch, its room kept from call to call
  all.clear();
  for (const auto& s : ss)
    for (int i = 0; i <= D; ++i) {
      Facet<D> f;
      for (int k = 0, j = 0; k <= D; ++k)
        if (k != i) f[j++] = s[k];
      int parity = (D - i) & 1;
      parity ^= sort_with_parity(f);
      Key key = 0;
      for (int k = 0; k < D; ++k) key = key << 31 | static_cast<std::uint32_t>(f[k]);
      all.push_back(key << 1 | static_cast<unsigned>(parity));
    }
  std::sort(all.begin(), all.end());
  out.clear();
  for (std::size_t a = 0; a < all.size();) {
    std::size_t b = a;
    while (b < all.size() && all[b] >> 1 == all[a] >> 1) ++b;
    if (b - a == 1) {
      Facet<D> f;
      Key key = all[a] >> 1;
      for (int k = D - 1; k >= 0; --k, key >>= 31) f[k] = static_cast<VId>(key & 0x7fffffff);
      out.emplace_back(f, static_cast<int>(all[a] & 1));
    }
    a = b;
  }
}

// Three points in 3D on one line, exactly: every projection onto a coordinate plane is
// collinear too (and then no plane is spanned).
bool collinear3(const double* a, const double* b, const double* c) {
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    const double x[3][2] = {{a[i], a[j]}, {b[i], b[j]}, {c[i], c[j]}};
    if (pred::orient2d(x[0], x[1], x[2]) != 0) return false;
  }
  return true;
}

}  // namespace

template <int D>
bool exactly_flat(const std::vector<const double*>& pts) {
  if (pts.size() <= static_cast<std::size_t>(D)) return true;
  if constexpr (D == 2) {
    // Find two distinct points, then every point must be collinear with them.
    std::size_t j = 1;
    while (j < pts.size() && pts[j][0] == pts[0][0] && pts[j][1] == pts[0][1]) ++j;
    if (j == pts.size()) return true;
    for (const double* p : pts)
      if (pred::orient2d(pts[0], pts[j], p) != 0) return false;
    return true;
  } else {
    for (std::size_t j = 1; j < pts.size(); ++j)
      for (std::size_t k = j + 1; k < pts.size(); ++k) {
        // pts[0], pts[j], pts[k] not collinear: a plane. All points must lie on it.
        const double* a = pts[0];
        const double* b = pts[j];
        const double* c = pts[k];
        if (collinear3(a, b, c)) continue;
        for (const double* p : pts)
          if (pred::orient3d(a, b, c, p) != 0) return false;
        return true;
      }
    return true;
  }
}

// True iff the facets (D consecutive points each) lie on one exact line (2D), or on at most
// two exact planes (3D), each facet on one of them.
template <int D>
bool on_flat_pieces(const std::vector<const double*>& pts) {
  if constexpr (D == 2) {
    return exactly_flat<2>(pts);
  } else {
    const double* plane[2][3] = {{nullptr, nullptr, nullptr}, {nullptr, nullptr, nullptr}};
    int planes = 0;
    auto on = [](const double* const* pl, const double* q) {
      return pred::orient3d(pl[0], pl[1], pl[2], q) == 0;
    };
    // Planes from the facets that span one (a facet never is degenerate in a valid mesh;
    // a collinear one must lie on a plane found from the others).
    for (std::size_t f = 0; f + 2 < pts.size(); f += 3) {
      const double* const* q = pts.data() + f;
      if (collinear3(q[0], q[1], q[2])) continue;
      bool found = false;
      for (int k = 0; k < planes && !found; ++k)
        found = on(plane[k], q[0]) && on(plane[k], q[1]) && on(plane[k], q[2]);
      if (found) continue;
      if (planes == 2) return false;
      plane[planes][0] = q[0];
      plane[planes][1] = q[1];
      plane[planes][2] = q[2];
      ++planes;
    }
    for (std::size_t f = 0; f + 2 < pts.size(); f += 3) {
      const double* const* q = pts.data() + f;
      bool found = false;
      for (int k = 0; k < planes && !found; ++k)
        found = on(plane[k], q[0]) && on(plane[k], q[1]) && on(plane[k], q[2]);
      if (!found && planes > 0) return false;
    }
    return true;
  }
}

namespace {

// The connected pieces of a set of facets, two facets joined when they share a ridge (a
// vertex in 2D, an edge in 3D); each piece as indices into `facets`, in increasing order.
template <int D>
std::vector<std::vector<int>> changed_pieces(const std::vector<std::pair<Facet<D>, bool>>& facets) {
  const int n = static_cast<int>(facets.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  // Every ridge with its facet; equal ridges become adjacent when sorted.
  std::vector<std::pair<std::array<VId, D - 1>, int>> ridges;
  for (int f = 0; f < n; ++f)
    for (int skip = 0; skip < D; ++skip) {
      std::array<VId, D - 1> ridge{};
      for (int i = 0, k = 0; i < D; ++i)
        if (i != skip) ridge[k++] = facets[f].first[i];
      std::sort(ridge.begin(), ridge.end());
      ridges.push_back({ridge, f});
    }
  std::sort(ridges.begin(), ridges.end());
  for (std::size_t i = 1; i < ridges.size(); ++i)
    if (ridges[i].first == ridges[i - 1].first)
      parent[root(ridges[i].second)] = root(ridges[i - 1].second);
  std::vector<std::vector<int>> pieces;
  std::vector<int> piece_of(n, -1);
  for (int f = 0; f < n; ++f) {
    int& p = piece_of[root(f)];
    if (p < 0) {
      p = static_cast<int>(pieces.size());
      pieces.emplace_back();
    }
    pieces[p].push_back(f);
  }
  return pieces;
}

// One boundary facet of a change, oriented (outward), with its points and the sign it has
// in the difference "new facets minus old ones". Vertex keys tell positions apart: a
// vertex that moved has one key before and another after.
template <int D>
struct SignedFacet {
  std::array<const double*, D> p;
  std::array<std::int64_t, D> v;
  int sign;
};

// A second way for a piece of a boundary change to keep the boundary's point set, for
// changes on more than two planes (several 2-2 flips along a bowed side, made inside one
// insertion): group the piece's facets by the exact plane (3D) or line (2D) each spans;
// if on each one the difference (new minus old) has no boundary, it is a closed chain in a
// plane, hence zero (its winding number is 0 far away and changes only across its
// boundary), so there the old and the new facets cover the same points. A facet that
// spans no plane fails.
template <int D>
bool closed_on_each_plane(const std::vector<SignedFacet<D>>& facets) {
  std::vector<const SignedFacet<D>*> rep;  // one facet per plane (line)
  std::vector<std::pair<std::pair<int, std::array<std::int64_t, D - 1>>, int>> ridges;
  for (const SignedFacet<D>& f : facets) {
    int group = -1;
    if constexpr (D == 2) {
      if (f.p[0][0] == f.p[1][0] && f.p[0][1] == f.p[1][1]) return false;
      for (std::size_t g = 0; g < rep.size() && group < 0; ++g)
        if (pred::orient2d(rep[g]->p[0], rep[g]->p[1], f.p[0]) == 0 &&
            pred::orient2d(rep[g]->p[0], rep[g]->p[1], f.p[1]) == 0)
          group = static_cast<int>(g);
    } else {
      if (collinear3(f.p[0], f.p[1], f.p[2])) return false;  // spans no plane
      for (std::size_t g = 0; g < rep.size() && group < 0; ++g) {
        bool on = true;
        for (const double* q : f.p)
          on = on && pred::orient3d(rep[g]->p[0], rep[g]->p[1], rep[g]->p[2], q) == 0;
        if (on) group = static_cast<int>(g);
      }
    }
    if (group < 0) {
      group = static_cast<int>(rep.size());
      rep.push_back(&f);
    }
    // The boundary of the oriented facet: sum over i of (-1)^i (the facet without v_i).
    for (int skip = 0; skip < D; ++skip) {
      std::array<std::int64_t, D - 1> r{};
      for (int i = 0, k = 0; i < D; ++i)
        if (i != skip) r[k++] = f.v[i];
      int sign = f.sign * ((skip & 1) ? -1 : 1);
      for (int i = 0; i < D - 1; ++i)  // sort, tracking the permutation's parity
        for (int j = i + 1; j < D - 1; ++j)
          if (r[j] < r[i]) std::swap(r[i], r[j]), sign = -sign;
      ridges.push_back({{group, r}, sign});
    }
  }
  std::sort(ridges.begin(), ridges.end());
  for (std::size_t a = 0; a < ridges.size();) {
    std::size_t b = a;
    int sum = 0;
    for (; b < ridges.size() && ridges[b].first == ridges[a].first; ++b) sum += ridges[b].second;
    if (sum != 0) return false;
    a = b;
  }
  return true;
}

}  // namespace

// The vertex c whose star after the operation is exactly the region after, and which
// lies inside that region (on no facet of its boundary), or kNone. A contraction's kept
// vertex, an insertion's new vertex and a smoothed vertex are such centres.
template <int D>
VId new_star_centre(const Mesh<D>& m, const std::vector<EId>& after_ids,
                    const std::vector<Simplex<D>>& after_simplices,
                    const std::vector<VId>& on_boundary) {
  thread_local std::vector<EId> distinct;  // scratch, its room reused
  distinct.assign(after_ids.begin(), after_ids.end());
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  // Every element after holds c, so they are among c's star: as many means the same.
  for (VId c : common_vertices<D>(after_simplices))
    if (!std::binary_search(on_boundary.begin(), on_boundary.end(), c) &&
        m.incident(c).size() == distinct.size())
      return c;
  return kNone;
}

// The star of c winds exactly once around c in space sp (every element of it positive
// there: the caller has checked).
template <int D>
bool wound_once(const Mesh<D>& m, VId c, Space sp) {
  int winding = 0;
  return star_winding_of_positive<D>(m, c, m.incident(c), sp, winding) && winding == 1;
}

// The world windings, certified (given the topology certificate: the region's boundary
// the same facets at the same positions, the region after embedded in material space).
// The same argument in world space. If the region is embedded in the world before or
// after, and every element after is positive there, the elements after tile the same
// point set exactly once, and near any vertex of the region only the elements holding it
// cover, before and after. So a touched star inside the region (on no boundary facet of
// it: all its elements are in the region, before and after) covers its neighbourhood
// once, and a touched star on the region's boundary covers it as often as before.
// Embedded before: a common vertex u of the region before had a world star all positive
// and wound once (the memo says so; its cones at u do not overlap, and the region lies
// among them). Or embedded after: the region after is the star of a vertex c inside it
// (new_star_centre), wound once around c (computed), and the region before was all
// positive (then it covers every point exactly as the region after does: at most once).
// The memo must then also say that every touched interior vertex on the region's
// boundary wound once before.
template <int D, class BeforePositive>
bool world_certified(const Mesh<D>& m, const CheckOptions& opt, const CheckReport& r,
                     bool positive_after, const CommonVertices<D>& common_before, VId centre,
                     const std::vector<VId>& on_boundary, BeforePositive before_positive) {
  if (!opt.world || !opt.world_memo || !positive_after || r.has(Invariant::I2_world)) return false;
  const WorldWindingMemo& memo = *opt.world_memo;
  const bool embedded_before =
      std::any_of(common_before.begin(), common_before.end(), [&](VId u) { return memo.known(u); });
  // (Every vertex of the region's boundary is touched: it is a vertex of a removed element
  // or of a survivor.)
  for (VId v : on_boundary)
    if (!memo.known(v) && m.vertex_alive(v) && !m.is_boundary_vertex(v)) return false;
  return embedded_before ||
         (centre != kNone && before_positive() && wound_once(m, centre, Space::world));
}

template <int D>
CheckReport check_operation(const Mesh<D>& m, const Footprint<D>& fp, const CheckOptions& opt) {
  CheckReport r;
  // This runs after every operation: its lists are scratch whose room is reused from call
  // to call (thread_local; nothing below calls check_operation again).
  // The region after: added elements and the stars of moved vertices.
  thread_local std::vector<EId> after_ids;
  thread_local std::vector<std::uint8_t> is_added;
  after_ids.clear();
  for (const auto& s : fp.added) {
    const EId e = m.find_element(s);
    if (e == kNone) {
      Violation v{Invariant::data_structure,
                  "missing_element",
                  {},
                  to_ids(s),
                  "added element " + ids_text(to_ids(s)) + " is not in the mesh"};
      r.add(std::move(v), opt.max_examples);
      continue;
    }
    after_ids.push_back(e);
  }
  const std::size_t n_added = after_ids.size();
  // A vertex the operation left in no element is a bug of the operation (it must remove
  // the vertex: docs/decisions.md, "Vertices left in no element die"): the vertices of
  // removed elements and the new vertices, if alive, must each be in an element. (A mesh
  // given with isolated vertices is fine: check_mesh does not judge them.)
  {
    thread_local std::vector<VId> held;
    held.assign(fp.new_vertices.begin(), fp.new_vertices.end());
    for (const auto& s : fp.removed) held.insert(held.end(), s.begin(), s.end());
    std::sort(held.begin(), held.end());
    held.erase(std::unique(held.begin(), held.end()), held.end());
    for (VId v : held)
      if (m.vertex_alive(v) && m.incident(v).empty()) {
        Violation viol{Invariant::I3_manifold,
                       "vertex_in_no_element",
                       {},
                       {v},
                       "the operation left vertex " + std::to_string(v) +
                           " in no element without removing it"};
        r.add(std::move(viol), opt.max_examples);
      }
  }
  thread_local std::vector<Simplex<D>> survivors;
  survivors.clear();
  for (VId v : fp.moved)
    for (EId e : m.incident(v))
      if (std::find(after_ids.begin(), after_ids.end(), e) == after_ids.end()) {
        after_ids.push_back(e);
        survivors.push_back(m.element(e));
      }
  is_added.assign(after_ids.size(), 0);
  std::fill(is_added.begin(), is_added.begin() + n_added, 1);

  auto before_corners = [&](const Simplex<D>& s, Space sp) {
    std::array<const double*, D + 1> p;
    for (int i = 0; i <= D; ++i) p[i] = fp.position_before(m, sp, s[i]).data();
    return p;
  };
  // I1 / I2 on the region after.
  bool world_positive_after = true;  // every element after (survivors too)
  for (std::size_t k = 0; k < after_ids.size(); ++k) {
    const EId e = after_ids[k];
    const Simplex<D>& s = m.element(e);
    const int om = orientation_of(m, s, Space::material);
    if (om <= 0) add_orientation_violation(r, opt, Space::material, om, e, to_ids(s));
    const int ow = orientation_of(m, s, Space::world);
    if (ow > 0) continue;
    world_positive_after = false;
    // A changed (not new) element may stay non-positive only if it was so before.
    if (!is_added[k] && pred::orient<D>(before_corners(s, Space::world).data()) <= 0) continue;
    add_orientation_violation(r, opt, Space::world, ow, e, to_ids(s));
  }
  // I4: boundary vertices never move.
  // A boundary vertex may move only within the flat boundary around it: its boundary
  // facets, with its position before and after, on one exact line (2D) or plane (3D), in
  // both spaces. (Then the boundary as a point set is the same: the facets are positive,
  // so they tile the same flat piece.)
  // (In 3D: or along the line where two such planes meet, a feature edge.)
  for (VId v : fp.moved)
    if (m.is_boundary_vertex(v)) {
      bool flat = true;
      for (Space sp : {Space::world, Space::material}) {
        std::vector<const double*> pts;  // v's boundary facets, before and after
        for (EId e : m.incident(v))
          for (int i = 0; i <= D; ++i)
            if (m.neighbor(e, i) == kNone && i != m.local_index(e, v))
              for (bool after : {false, true})
                for (VId w : m.facet(e, i))
                  pts.push_back(after ? m.position(sp, w).data()
                                      : fp.position_before(m, sp, w).data());
        flat = flat && on_flat_pieces<D>(pts);
      }
      if (flat) continue;
      Violation viol{
          Invariant::I4_domain,
          "boundary_vertex_moved",
          {},
          {v},
          "boundary vertex " + std::to_string(v) + " was moved off the flat boundary around it"};
      r.add(std::move(viol), opt.max_examples);
    }
  // I4: the region's boundary is kept, except mesh-boundary facets re-tessellated flat.
  thread_local std::vector<Simplex<D>> after_simplices, before_simplices;
  after_simplices.clear();
  for (EId e : after_ids) after_simplices.push_back(m.element(e));
  before_simplices.assign(fp.removed.begin(), fp.removed.end());
  before_simplices.insert(before_simplices.end(), survivors.begin(), survivors.end());
  thread_local std::vector<std::pair<Facet<D>, int>> rb, ab;  // scratch
  region_boundary<D>(before_simplices, rb);
  region_boundary<D>(after_simplices, ab);
  thread_local std::vector<std::pair<Facet<D>, int>> only_before, only_after;
  only_before.clear();
  only_after.clear();
  std::set_difference(rb.begin(), rb.end(), ab.begin(), ab.end(), std::back_inserter(only_before));
  std::set_difference(ab.begin(), ab.end(), rb.begin(), rb.end(), std::back_inserter(only_after));
  // I4: exact measure of the region before equals after, in both spaces. The signed
  // measure of a chain of simplices is a sum over its boundary facets alone (each facet's
  // cone from the origin; interior facets cancel), so when the oriented boundary is the
  // same before and after and none of its vertices moved, the two measures are equal
  // exactly, and this is certified without summing. Otherwise the exact sums decide.
  bool boundary_vertex_moved = false;
  thread_local std::vector<VId> on_boundary;  // the vertices of the region's boundary (when kept)
  on_boundary.clear();
  if (only_before.empty() && only_after.empty()) {
    for (const auto& [key, parity] : rb)
      on_boundary.insert(on_boundary.end(), key.begin(), key.end());
    std::sort(on_boundary.begin(), on_boundary.end());
    on_boundary.erase(std::unique(on_boundary.begin(), on_boundary.end()), on_boundary.end());
    for (VId v : fp.moved)
      boundary_vertex_moved =
          boundary_vertex_moved || std::binary_search(on_boundary.begin(), on_boundary.end(), v);
  }
  const bool certified = only_before.empty() && only_after.empty() && !boundary_vertex_moved;
  for (Space sp : {Space::world, Space::material}) {
    if (certified) break;
    pred::ExactMeasure before, after;
    for (const auto& s : fp.removed) before.add_simplex<D>(before_corners(s, sp).data());
    for (const auto& s : survivors) before.add_simplex<D>(before_corners(s, sp).data());
    for (EId e : after_ids) after.add_simplex<D>(m.corners(sp, e).data());
    if (before != after) {
      // Decimals in the message (the change too: two measures a rounding apart print
      // alike), the exact rationals beside it.
      pred::ExactMeasure change = after;
      change.add(before, -1);
      Violation v{Invariant::I4_domain,
                  std::string("measure_changed_") + space_name(sp),
                  {},
                  {},
                  std::string("the operation changed the exact ") + space_name(sp) +
                      " measure of its region from " + decimal(before.to_double()) + " to " +
                      decimal(after.to_double()) + " (by " + decimal(change.to_double()) + ")"};
      v.exact = {{"before", before.to_string()},
                 {"after", after.to_string()},
                 {"change", change.to_string()}};
      r.add(std::move(v), opt.max_examples);
    }
  }
  thread_local std::vector<std::pair<Facet<D>, bool>>
      leftover;  // changed boundary facets, was_before
  leftover.clear();
  auto leftover_problem = [&](const Facet<D>& key, bool was_before) {
    // Such a facet must be on the mesh boundary: no element outside the region holds it.
    const auto holders = m.elements_containing(key.data(), D);
    const std::size_t expected = was_before ? 0 : 1;
    if (holders.size() != expected) {
      Violation v{Invariant::I4_domain,
                  "region_boundary_changed",
                  {},
                  to_ids(key),
                  std::string("facet ") + ids_text(to_ids(key)) +
                      (was_before ? " bounded the region before but is not covered after"
                                  : " bounds the new elements but is not on the mesh boundary")};
      r.add(std::move(v), opt.max_examples);
    }
    leftover.push_back({key, was_before});
  };
  thread_local std::vector<int> leftover_parity;  // the orientation of each (region_boundary's)
  leftover_parity.clear();
  for (const auto& [key, parity] : only_before)
    leftover_problem(key, true), leftover_parity.push_back(parity);
  for (const auto& [key, parity] : only_after)
    leftover_problem(key, false), leftover_parity.push_back(parity);
  // Each connected piece of the change (old and new boundary facets joined through shared
  // ridges) on one exact line (2D) or on at most two exact planes (3D): then its old and
  // new facets cover the same point set. (Their difference is a cycle: outside the piece
  // the boundary is the same. A cycle on a line, or on two planes, is zero: on each plane
  // its part has a boundary only on the planes' common line, so its winding number is
  // constant on either side of that line, hence zero.)
  for (const auto& piece : changed_pieces<D>(leftover)) {
    bool flat[2] = {true, true};  // world, material
    for (Space sp : {Space::world, Space::material}) {
      std::vector<const double*> pts;
      for (int f : piece)
        for (VId w : leftover[f].first)
          pts.push_back(leftover[f].second ? fp.position_before(m, sp, w).data()
                                           : m.position(sp, w).data());
      bool ok = on_flat_pieces<D>(pts);
      if (!ok) {
        // Or: flat plane by plane (closed_on_each_plane), the facets oriented outward,
        // new ones counted +1 and old ones -1.
        std::vector<SignedFacet<D>> signed_facets;
        for (std::size_t i = 0; i < piece.size(); ++i) {
          const auto& [key, was_before] = leftover[piece[i]];
          SignedFacet<D> sf;
          sf.sign = was_before ? -1 : 1;
          for (int k = 0; k < D; ++k) {
            sf.p[k] = pts[i * D + k];
            const bool moved =
                was_before && fp.position_before(m, sp, key[k]) != m.position(sp, key[k]);
            sf.v[k] = 2 * static_cast<std::int64_t>(key[k]) + (moved ? 1 : 0);
          }
          if (leftover_parity[piece[i]]) {
            std::swap(sf.p[0], sf.p[1]);
            std::swap(sf.v[0], sf.v[1]);
          }
          signed_facets.push_back(sf);
        }
        ok = closed_on_each_plane<D>(signed_facets);
      }
      flat[sp == Space::world ? 0 : 1] = ok;
    }
    if (flat[0] && flat[1]) continue;
    std::vector<std::vector<std::int64_t>> facets;
    std::string was, now;
    for (bool before : {true, false})
      for (int f : piece) {
        if (leftover[f].second != before) continue;
        std::string& out = before ? was : now;
        out +=
            std::string(out.empty() ? "" : ", ") + "(" + ids_text(to_ids(leftover[f].first)) + ")";
        facets.push_back(to_ids(leftover[f].first));
      }
    std::vector<std::int64_t> vertices;
    for (const auto& f : facets) vertices.insert(vertices.end(), f.begin(), f.end());
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    Violation v{Invariant::I4_domain,
                "boundary_changed",
                {},
                vertices,
                "boundary facets " + (was.empty() ? std::string("none") : was) +
                    " were replaced by " + (now.empty() ? std::string("none") : now) +
                    ", but these facets neither lie on " +
                    (D == 2 ? "one exact line nor close up line by line"
                            : "at most two exact planes nor close up plane by plane") +
                    " in " +
                    (!flat[0] && !flat[1] ? "world and material space"
                     : !flat[0]           ? "world space"
                                          : "material space")};
    v.facets = facets;
    r.add(std::move(v), opt.max_examples);
  }
  // The local check, less its orientation verdicts: those were judged above (for world
  // elements with the rule for changed elements).
  // Stars that gained or lost elements are checked in full; stars that only moved (around
  // the survivors' vertices), for their winding.
  thread_local std::vector<VId> changed, moved;
  changed.clear();
  moved.clear();
  for (const auto& s : fp.added) changed.insert(changed.end(), s.begin(), s.end());
  for (const auto& s : fp.removed) changed.insert(changed.end(), s.begin(), s.end());
  for (const auto& s : survivors) moved.insert(moved.end(), s.begin(), s.end());
  // Material injectivity, certified: if the material mesh was valid before, the region
  // before (removed elements and survivors) all share one vertex u, so it lies in u's
  // star, whose cones at u do not overlap: the region is embedded, covering each point at
  // most once. The new region has the same oriented boundary, so it covers every point
  // exactly as often (a chain's covering number is fixed by its boundary), and all its
  // elements are positive (checked above): it is embedded too. If moreover every vertex of
  // the new elements is a vertex of the old region or a new vertex, then near any vertex w
  // of the new region only the elements holding w cover points, before and after, so w's
  // star covers its neighbourhood as often after as before: once (a new vertex: as often
  // as the old region covered its point, once). Then the material windings need not be
  // computed. (The boundary must be the same facets at the same positions: `certified`.)
  //
  // The same certificate gives the topology of the touched stars. The new elements then
  // cover the region exactly once (the same covering as before, every element positive):
  // their interiors are disjoint and tile it. A facet of a new element inside the region
  // is covered on both sides, so it is no facet of the region's boundary (unchanged, and
  // covered on one side only): it is held by an even number of new elements, hence by
  // exactly two, on its two sides; and near any point of a new edge or vertex only the
  // elements holding it cover (an element holding the point inside a facet or an edge
  // of its own would, with its neighbours across, cover a whole neighbourhood of it
  // twice). So the new elements form a triangulation of the same region with the same
  // boundary facets, glued to the rest of the mesh through them as before: every star
  // stays connected, every edge keeps one fan, the mesh boundary does not change. Then
  // only the world windings of the touched stars are computed (`topology_known`).
  //
  // The region before need not lie in one star: it is enough that the region after does
  // and is embedded. If the region after is the star of a vertex c inside it (a
  // contraction whose kept vertex moves, an insertion; see new_star_centre) and that star
  // winds once around c (computed: one star instead of every touched one), it is embedded
  // (every ray from c crosses one element). The region before, all positive (material
  // space was valid), has the same boundary, so it covers every point as often: at most
  // once, and it is embedded too. The argument above then goes on unchanged.
  CheckOptions local_opt = opt;
  bool topology_known = false, world_known = false;
  CommonVertices<D> common;  // of the region before
  VId centre = kNone;        // of the region after (new_star_centre), if it is a star
  if (opt.material_valid_before && certified && !r.has(Invariant::I1_material)) {
    thread_local std::vector<VId> known;  // the vertices of the region before (removed, survivors)
    known.clear();
    for (const auto& s : before_simplices) known.insert(known.end(), s.begin(), s.end());
    known.insert(known.end(), fp.new_vertices.begin(), fp.new_vertices.end());
    std::sort(known.begin(), known.end());
    bool own_vertices = true;
    for (const auto& s : fp.added)
      for (VId v : s)
        own_vertices = own_vertices && std::binary_search(known.begin(), known.end(), v);
    common = common_vertices<D>(before_simplices);
    if (own_vertices) {
      centre = new_star_centre<D>(m, after_ids, after_simplices, on_boundary);
      topology_known =
          !common.empty() || (centre != kNone && wound_once(m, centre, Space::material));
    }
  }
  if (topology_known) {
    local_opt.material = false;
    auto before_positive = [&] {
      return std::all_of(before_simplices.begin(), before_simplices.end(), [&](const auto& s) {
        return pred::orient<D>(before_corners(s, Space::world).data()) > 0;
      });
    };
    world_known = world_certified(m, opt, r, world_positive_after, common, centre, on_boundary,
                                  before_positive);
  }
  auto without_orientation = [&](const CheckReport& local) {
    CheckReport kept;
    for (const auto& v : local.violations)
      if (v.invariant != Invariant::I1_material && v.invariant != Invariant::I2_world)
        kept.add(v, opt.max_examples);
    return kept;
  };
  const CheckReport kept = without_orientation(
      check_region_impl(m, after_ids, changed, moved, local_opt, topology_known, world_known,
                        /*orientation_judged=*/true));
  if (g_certificate_audit && topology_known) {
    const CheckReport full = without_orientation(
        check_region_impl(m, after_ids, changed, moved, opt, false, false, true));
    if (kept.ok() && !full.ok())
      throw std::logic_error("check_operation: a certified check missed " +
                             full.violations.front().kind + ": " + full.violations.front().message);
  }
  if (world_known) {
    // The memo for the mesh after, as certified: a touched star inside the region winds
    // once; one on its boundary as before; a vertex that died is forgotten.
    for (const std::vector<VId>* list : {&changed, &moved})
      for (VId v : *list)
        if (!m.vertex_alive(v))
          opt.world_memo->set(v, false);
        else if (!std::binary_search(on_boundary.begin(), on_boundary.end(), v))
          opt.world_memo->set(v, true);
  }
  r.merge(kept, opt.max_examples);
  return r;
}

template <int D>
pred::ExactMeasure total_measure(const Mesh<D>& m, Space s) {
  pred::ExactMeasure sum;
  for (EId e = 0; e < m.element_slots(); ++e)
    if (m.element_alive(e)) sum.add_simplex<D>(m.corners(s, e).data());
  return sum;
}

#define REVMESH_INSTANTIATE(D)                                                           \
  template CheckReport check_mesh<D>(const Mesh<D>&, const CheckOptions&);               \
  template CheckReport check_region<D>(const Mesh<D>&, const std::vector<EId>&,          \
                                       const std::vector<VId>&, const std::vector<VId>&, \
                                       const CheckOptions&);                             \
  template CheckReport check_local<D>(const Mesh<D>&, const std::vector<EId>&,           \
                                      const CheckOptions&);                              \
  template CheckReport check_operation<D>(const Mesh<D>&, const Footprint<D>&,           \
                                          const CheckOptions&);                          \
  template pred::ExactMeasure total_measure<D>(const Mesh<D>&, Space);                   \
  template bool exactly_flat<D>(const std::vector<const double*>&);                      \
  template bool on_flat_pieces<D>(const std::vector<const double*>&);                    \
  template bool star_winding<D>(const Mesh<D>&, VId, std::span<const EId>, Space, int&); \
  template bool star_winding_of_positive<D>(const Mesh<D>&, VId, std::span<const EId>, Space, int&);
REVMESH_INSTANTIATE(2)
REVMESH_INSTANTIATE(3)

}  // namespace revmesh
