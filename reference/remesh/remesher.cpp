// The accept-or-roll-back rule (attempt / judge) and the bookkeeping shared by all
// operations. The passes are in passes.cpp, the operations in ops/.
#include "reference/remesh/remesher.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "predicates/predicates.hpp"
#include "reference/mesh/barycentric.hpp"
#include "reference/mesh/footprint.hpp"

namespace revmesh {

const char* reason_name(Reason r) {
  switch (r) {
    case Reason::ok:
      return "ok";
    case Reason::no_such_edge:
      return "no_such_edge";
    case Reason::boundary_edge:
      return "boundary_edge";
    case Reason::boundary_face:
      return "boundary_face";
    case Reason::boundary_vertex:
      return "boundary_vertex";
    case Reason::boundary_not_straight:
      return "boundary_not_straight";
    case Reason::link_condition:
      return "link_condition";
    case Reason::not_convex:
      return "not_convex";
    case Reason::inverted_material:
      return "inverted_material";
    case Reason::not_injective:
      return "not_injective";
    case Reason::inverted_world:
      return "inverted_world";
    case Reason::outside_star:
      return "outside_star";
    case Reason::degenerate:
      return "degenerate";
    case Reason::not_star_shaped:
      return "not_star_shaped";
    case Reason::ring_too_large:
      return "ring_too_large";
    case Reason::boundary_not_flat:
      return "boundary_not_flat";
    case Reason::no_improvement:
      return "no_improvement";
    case Reason::count:
      break;
  }
  return "?";
}

const char* op_name(Op op) {
  switch (op) {
    case Op::flip:
      return "flip";
    case Op::flip23:
      return "flip23";
    case Op::flip32:
      return "flip32";
    case Op::edge_removal:
      return "edge_removal";
    case Op::multi_face_removal:
      return "multi_face_removal";
    case Op::flip22:
      return "flip22";
    case Op::flip44:
      return "flip44";
    case Op::contraction:
      return "contraction";
    case Op::insertion:
      return "insertion";
    case Op::smoothing:
      return "smoothing";
    case Op::boundary_smoothing:
      return "boundary_smoothing";
    case Op::boundary_contraction:
      return "boundary_contraction";
    case Op::edge_split:
      return "edge_split";
    case Op::count:
      break;
  }
  return "?";
}

const char* op_trace_name(Op op) {
  switch (op) {
    case Op::boundary_smoothing:
      return op_name(Op::smoothing);
    case Op::boundary_contraction:
      return op_name(Op::contraction);
    case Op::edge_split:
      return op_name(Op::insertion);
    default:
      return op_name(op);
  }
}

const char* pass_name(Pass p) {
  switch (p) {
    case Pass::topological:
      return "topological";
    case Pass::contraction:
      return "contraction";
    case Pass::insertion:
      return "insertion";
    case Pass::smoothing:
      return "smoothing";
    case Pass::count:
      break;
  }
  return "?";
}

std::int64_t RemeshStats::applied() const {
  std::int64_t n = 0;
  for (const auto& c : ops) n += c.applied;
  return n;
}
std::int64_t RemeshStats::rejected() const {
  std::int64_t n = 0;
  for (const auto& c : ops) n += c.rejected;
  return n;
}
std::int64_t RemeshStats::skipped() const {
  std::int64_t n = 0;
  for (const auto& c : ops) n += c.skipped;
  return n;
}

// ---- rejection memory ---------------------------------------------------------------

std::size_t RejectionMemory::hash(const Key& k) {
  std::uint64_t h = static_cast<std::uint64_t>(k.op) + 0x9e3779b97f4a7c15ull;
  for (VId v : k.v) {
    h ^= static_cast<std::uint32_t>(v);
    h *= 0xbf58476d1ce4e5b9ull;
    h ^= h >> 31;
  }
  return static_cast<std::size_t>(h);
}

bool RejectionMemory::recallable(const Entry& e, const Watch& watch) const {
  if (e.time < forget_before_) return false;
  for (VId v : watch)
    if (v != kNone && static_cast<std::size_t>(v) < changed_.size() && changed_[v] >= e.time)
      return false;
  return true;
}

Reason RejectionMemory::recall(const Key& k, const Watch& watch) const {
  if (table_.empty()) return Reason::ok;
  const std::size_t mask = table_.size() - 1;
  for (std::size_t i = hash(k) & mask;; i = (i + 1) & mask) {
    const Entry& e = table_[i];
    if (e.time == 0) return Reason::ok;
    if (!e.holds(k)) continue;
    return recallable(e, watch) ? e.reason : Reason::ok;
  }
}

void RejectionMemory::insert(const Entry& entry) {
  static_assert(sizeof(Entry) == 20);
  const Key key{entry.op, entry.v};
  const std::size_t mask = table_.size() - 1;
  for (std::size_t i = hash(key) & mask;; i = (i + 1) & mask) {
    Entry& e = table_[i];
    if (e.time != 0 && !e.holds(key)) continue;
    if (e.time == 0) ++used_;
    e = entry;
    return;
  }
}

void RejectionMemory::rebuild() {
  std::vector<Entry> old;
  old.swap(table_);
  // Only what can still be recalled is kept: entries of an earlier step, or whose key's
  // stars changed since, never answer again. An entry that watched other vertices (a face
  // removal's apexes, which the table does not store) stays until the step ends.
  auto live_entry = [&](const Entry& e) {
    if (e.time == 0) return false;
    if (!e.watches_key) return e.time >= forget_before_;
    return recallable(e, watch_of(Key{e.op, e.v}));
  };
  std::size_t live = 0;
  for (const Entry& e : old) live += live_entry(e);
  // At the cap, the newest quarter of the cap is kept (by time; entries of the same time
  // go together, so perhaps fewer).
  std::uint32_t keep_after = 0;
  if (2 * (live + 1) > kMaxSlots) {
    std::vector<std::uint32_t> times;
    times.reserve(live);
    for (const Entry& e : old)
      if (live_entry(e)) times.push_back(e.time);
    const std::size_t keep = kMaxSlots / 4;
    std::nth_element(times.begin(), times.begin() + static_cast<std::ptrdiff_t>(keep), times.end(),
                     std::greater<>());
    keep_after = times[keep];
    live = keep;
  }
  std::size_t size = 64;
  while (size < 2 * (live + 1)) size *= 2;
  table_.assign(size, Entry{});
  used_ = 0;
  for (const Entry& e : old)
    if (e.time > keep_after && live_entry(e)) insert(e);
}

void RejectionMemory::remember(const Key& k, Reason r, const Watch& watch) {
  if (clock_ == kLastTime) return;  // the clock has stopped (tick())
  // Three quarters full: rebuild, to a table at most half full. (Linear probing stays
  // short at that load.)
  if (4 * (used_ + 1) > 3 * table_.size()) rebuild();
  Entry e;
  e.time = clock_;
  e.v = k.v;
  e.op = k.op;
  e.reason = r;
  e.watches_key = watch == watch_of(k);
  insert(e);
}

void RejectionMemory::touch(VId v) {
  const auto n = static_cast<std::size_t>(v) + 1;
  if (n > changed_.size()) {
    detail::make_room(changed_, n);  // by an eighth: resize() alone would double the room
    changed_.resize(n, 0);
  }
  changed_[v] = clock_;
}

template <int D>
double Remesher<D>::worst_goodness(const std::vector<EId>& A) const {
  double worst = std::numeric_limits<double>::infinity();
  for (EId e : A)
    if (m_.element_alive(e)) worst = std::min(worst, measure_.goodness(m_, e));
  return worst;
}

template <int D>
bool Remesher<D>::is_bad_goodness(double g) const {
  // goodness is q (bad below the threshold) or -E (bad above the threshold).
  return measure_.is_energy() ? !(-g <= cfg_.threshold) : g < cfg_.threshold;
}

template <int D>
void Remesher<D>::note(Op op, Reason r) {
  Counter& c = stats_.of(op);
  if (r == Reason::ok) {
    ++c.applied;
  } else {
    ++c.rejected;
    ++c.reasons[static_cast<int>(r)];
  }
}

template <int D>
void Remesher<D>::in_pass(Pass pass, Reason r) {
  Counter& c = stats_.of(pass);
  r == Reason::ok ? ++c.applied : ++c.rejected;
}

template <int D>
bool Remesher<D>::recalled(const RejectionMemory::Key& k, Reason& r) {
  return recalled(k, RejectionMemory::watch_of(k), r);
}

template <int D>
bool Remesher<D>::recalled(const RejectionMemory::Key& k, const RejectionMemory::Watch& watch,
                           Reason& r) {
  if (!remembering() || !open_.empty()) return false;
  r = memory_.recall(k, watch);
  if (r == Reason::ok) return false;
  if (cfg_.check_rejection_memory) {
    // Try it anyway; remembered() then compares the verdict with the one recalled.
    recall_check_ = {true, k, r};
    return false;
  }
  ++stats_.of(k.op).skipped;
  return true;
}

// Which verdicts depend only on the stars of an operation's key vertices. The link
// condition (an edge or face elsewhere, between other vertices) and the winding of the
// touched vertices' stars (not_injective) look further, so they are never remembered.
template <int D>
Reason Remesher<D>::remembered(const RejectionMemory::Key& k, Reason r) {
  return remembered(k, r, RejectionMemory::watch_of(k));
}

template <int D>
Reason Remesher<D>::remembered(const RejectionMemory::Key& k, Reason r,
                               const RejectionMemory::Watch& watch) {
  if (recall_check_.pending && recall_check_.key == k) {
    recall_check_.pending = false;
    if (r != recall_check_.reason)
      throw std::logic_error(std::string("rejection memory: ") + op_name(k.op) + " at vertices " +
                             std::to_string(k.v[0]) + " " + std::to_string(k.v[1]) + " " +
                             std::to_string(k.v[2]) + " was remembered as " +
                             reason_name(recall_check_.reason) + " but is now " + reason_name(r));
  }
  if (remembering() && open_.empty() && r != Reason::ok && r != Reason::link_condition &&
      r != Reason::not_injective)
    memory_.remember(k, r, watch);
  return r;
}

template <int D>
void Remesher<D>::touch(const Footprint<D>& fp) {
  for (const auto& s : fp.removed)
    for (VId v : s) memory_.touch(v);
  for (const auto& s : fp.added)
    for (VId v : s) memory_.touch(v);
  for (VId v : fp.moved)
    for (EId e : m_.incident(v))
      for (VId w : m_.element(e)) memory_.touch(w);
  memory_.tick();
}

template <int D>
void Remesher<D>::flush_piece(Open& o) {
  if (observer_.describe && m_.mark() > o.unflushed)
    pending_.push_back(observer_.describe(op_trace_name(o.op), o.unflushed));
  o.unflushed = m_.mark();
}

template <int D>
Reason Remesher<D>::attempt(Op op, FunctionRef<Reason()> mutate, bool nested_pieces) {
  const std::size_t begin = m_.mark();
  const bool reported = open_.empty() || (open_.back().reported && open_.back().split);
  if (reported && !open_.empty()) flush_piece(open_.back());  // the enclosing piece so far
  open_.push_back({op, begin, reported, nested_pieces});
  Transaction<Mesh<D>> tx(m_);
  // Destroyed before tx: closes this operation; unless kept, forgets its pieces (tx then
  // rolls the journal back to `begin`, where the enclosing piece was flushed).
  struct Close {
    Remesher& r;
    std::size_t pending_before;
    bool kept = false;
    ~Close() {
      r.open_.pop_back();
      if (!kept) r.pending_.resize(pending_before);
    }
  } close{*this, pending_.size()};
  const bool top_level = open_.size() == 1;
  Reason r = mutate();
  if (r != Reason::ok) {
    note(op, r);
    return r;  // the transaction rolls back
  }
  // The change as plain data, judged and (in local mode) verified from the same copy.
  if (footprints_.size() < open_.size()) footprints_.resize(open_.size());
  Footprint<D>& fp = footprints_[open_.size() - 1];
  footprint_since(m_, begin, fp);
  // In local mode the verification of a top-level operation computes the winding of every
  // star the change touched anyway (check_operation), so the acceptance rule takes its
  // not_injective verdict from there instead of computing the same windings twice.
  const bool checker_winds = cfg_.verify == VerifyMode::local && top_level;
  r = judge(fp, !checker_winds);
  if (r != Reason::ok) {
    note(op, r);
    return r;
  }
  // A nested operation (the smoothing inside an insertion, say) sees its enclosing
  // operation half done; the enclosing one verifies the whole change when it ends.
  if (cfg_.verify != VerifyMode::off && top_level) {
    // Local mode: the operation's check (I1-I3 around the change, and I4). Full mode: the
    // whole-mesh check of I1-I3 and the operation's check too, for I4 (the domain and its
    // boundary), which no whole-mesh check of one state can see.
    CheckReport rep = check_operation(m_, fp, [&] {
      CheckOptions o;
      // With the control mesh, material space is valid at all times (every kept change
      // was checked).
      o.material_valid_before = cfg_.control_mesh;
      if (in_step_) o.world_memo = &world_memo_;
      return o;
    }());
    if (cfg_.verify == VerifyMode::full)
      for (const auto& v : check_mesh(m_, CheckOptions{true, true, true, 5}).violations)
        rep.add(v, 5);
    // In full mode world elements left inverted by the deformation are not this
    // operation's fault; only what it could have caused counts.
    CheckReport relevant;
    bool folds = false;  // a touched star winds other than once: a rejection, not a bug
    for (const auto& v : rep.violations) {
      if (cfg_.verify == VerifyMode::full && v.invariant == Invariant::I2_world) continue;
      if (cfg_.verify == VerifyMode::full && v.kind == "star_not_injective_world") continue;
      if (!cfg_.control_mesh &&
          (v.invariant == Invariant::I1_material || v.kind == "star_not_injective_material"))
        continue;
      if (checker_winds &&
          (v.kind == "star_not_injective_world" || v.kind == "star_not_injective_material")) {
        folds = true;
        continue;
      }
      relevant.add(v, 5);
    }
    if (!relevant.ok())
      throw InvariantViolation(
          std::string("operation ") + op_name(op) + " broke an invariant:\n" + relevant.summary(),
          relevant);
    if (folds) {
      // Rolled back: what the check just recorded about the touched stars was about the
      // change. (Rare: no run of the benchmark has one; forgetting everything is simplest.)
      world_memo_.clear();
      note(op, Reason::not_injective);
      return Reason::not_injective;
    }
  }
  note(op, Reason::ok);
  tx.commit();
  close.kept = true;
  if (top_level) touch(fp);
  if (!reported) return Reason::ok;  // part of the enclosing operation's piece
  flush_piece(open_.back());
  if (top_level) {
    if (observer_.commit && !pending_.empty()) observer_.commit(pending_);
    pending_.clear();
  } else {
    open_[open_.size() - 2].unflushed = m_.mark();
  }
  return Reason::ok;
}

// The acceptance rule, from the footprint of the change alone.
template <int D>
Reason Remesher<D>::judge(const Footprint<D>& fp, bool windings) {
  // Scratch whose room is reused (this judges every operation built; a nested operation's
  // judge returns before the enclosing one's begins).
  thread_local std::vector<EId> after;
  thread_local std::vector<VId> verts;
  after.clear();
  for (const auto& s : fp.added) after.push_back(m_.find_element(s));
  const std::size_t n_added = after.size();
  for (VId v : fp.moved)
    for (EId e : m_.incident(v))
      if (std::find(after.begin(), after.end(), e) == after.end()) after.push_back(e);
  auto before_value = [&](const Simplex<D>& s) {
    const double* w[D + 1];
    const double* mat[D + 1];
    for (int i = 0; i <= D; ++i) {
      w[i] = fp.position_before(m_, Space::world, s[i]).data();
      mat[i] = fp.position_before(m_, Space::material, s[i]).data();
    }
    return measure_.goodness_of(measure_.value_of(w, mat));
  };
  double worst_before = std::numeric_limits<double>::infinity();
  for (const auto& s : fp.removed) worst_before = std::min(worst_before, before_value(s));
  double worst_after = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < after.size(); ++k) {
    const EId e = after[k];
    if (e == kNone) return Reason::degenerate;
    const Simplex<D>& s = m_.element(e);
    if (k >= n_added) worst_before = std::min(worst_before, before_value(s));
    if (cfg_.control_mesh && pred::orient<D>(m_.corners(Space::material, e).data()) <= 0)
      return Reason::inverted_material;
    if (pred::orient<D>(m_.corners(Space::world, e).data()) <= 0) {
      // A changed element may stay non-positive only if it already was.
      if (k < n_added) return Reason::inverted_world;
      const double* w[D + 1];
      for (int i = 0; i <= D; ++i) w[i] = fp.position_before(m_, Space::world, s[i]).data();
      if (pred::orient<D>(w) > 0) return Reason::inverted_world;
    }
    worst_after = std::min(worst_after, measure_.goodness(m_, e));
  }
  if (!refining_ && !(worst_after > worst_before)) return Reason::no_improvement;
  last_touched_ = after;
  if (!windings) return Reason::ok;
  // Positive elements can still wrap twice around a vertex (when the deformation has
  // folded the world mesh): no star the change touches may end up doing that.
  verts.clear();
  for (EId e : after)
    for (VId v : m_.element(e)) verts.push_back(v);
  std::sort(verts.begin(), verts.end());
  verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
  for (VId v : verts) {
    if (m_.is_boundary_vertex(v)) continue;
    for (Space sp : {Space::world, Space::material}) {
      if (sp == Space::material && !cfg_.control_mesh) continue;
      int winding = 1;
      if (star_winding(m_, v, m_.incident(v), sp, winding) && winding != 1)
        return Reason::not_injective;
    }
  }
  return Reason::ok;
}

template <int D>
bool Remesher<D>::interpolate_material(const std::vector<EId>& candidates, const Point<D>& world,
                                       Point<D>& material) const {
  for (EId e : candidates)
    if (map_through<D>(m_.corners(Space::world, e).data(), m_.corners(Space::material, e).data(),
                       world.data(), material.data()))
      return true;
  return false;
}

// The passes (passes.cpp) instantiate the class; these are the members defined here.
#define REVMESH_REMESHER_MEMBERS(D)                                                               \
  template double Remesher<D>::worst_goodness(const std::vector<EId>&) const;                     \
  template bool Remesher<D>::is_bad_goodness(double) const;                                       \
  template void Remesher<D>::note(Op, Reason);                                                    \
  template void Remesher<D>::in_pass(Pass, Reason);                                               \
  template bool Remesher<D>::recalled(const RejectionMemory::Key&, Reason&);                      \
  template bool Remesher<D>::recalled(const RejectionMemory::Key&, const RejectionMemory::Watch&, \
                                      Reason&);                                                   \
  template Reason Remesher<D>::remembered(const RejectionMemory::Key&, Reason);                   \
  template Reason Remesher<D>::remembered(const RejectionMemory::Key&, Reason,                    \
                                          const RejectionMemory::Watch&);                         \
  template void Remesher<D>::touch(const Footprint<D>&);                                          \
  template void Remesher<D>::flush_piece(Open&);                                                  \
  template Reason Remesher<D>::attempt(Op, FunctionRef<Reason()>, bool);                          \
  template Reason Remesher<D>::judge(const Footprint<D>&, bool);                                  \
  template bool Remesher<D>::interpolate_material(const std::vector<EId>&, const Point<D>&,       \
                                                  Point<D>&) const;
REVMESH_REMESHER_MEMBERS(2)
REVMESH_REMESHER_MEMBERS(3)
#undef REVMESH_REMESHER_MEMBERS

}  // namespace revmesh
