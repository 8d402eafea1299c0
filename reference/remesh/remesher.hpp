// The remesher: local operations, the accept-or-roll-back rule, and the passes of the
// thesis's Algorithms 1-9.
//
// Every operation is one small unit in its own file (ops/op_*.cpp; 3D: ops/op3_*.cpp): a const
// query can_<op>() that says why not (a typed Reason), and the operation itself, which mutates
// the mesh only through the journaled primitives inside attempt(). attempt() then judges
// the change from its footprint alone:
//   - every new or changed element is positive in material space (the control mesh),
//   - every new element is positive in world space, and no changed element becomes
//     non-positive (inverted elements left by a deformation may only disappear),
//   - the worst world goodness of the changed region strictly improves,
//   - no touched interior vertex's star, all positive, wraps around it more than once;
// otherwise the transaction rolls back. Nobody writes inverse code.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "invariants/checker.hpp"
#include "reference/mesh/footprint.hpp"
#include "reference/mesh/mesh.hpp"
#include "reference/mesh/quality.hpp"

namespace revmesh {

enum class VerifyMode { off, local, full };

// Why an operation was not applied.
enum class Reason : std::uint8_t {
  ok,
  no_such_edge,           // the edge / element does not exist
  boundary_edge,          // a flip of an edge with only one element
  boundary_face,          // a flip of a face with only one element
  boundary_vertex,        // a boundary vertex may not move or disappear here
  boundary_not_straight,  // contraction along a boundary that is not exactly straight
  link_condition,         // contraction would glue the mesh onto itself
  not_convex,             // the new elements would not all be positive (world)
  inverted_material,      // a new or changed element is not positive in material space
  inverted_world,         // a new element is not positive in world space
  not_injective,          // all elements positive, but a vertex star folds over itself
  outside_star,           // a smoothing target outside the vertex's star
  degenerate,             // the construction degenerates (e.g. empty cavity)
  not_star_shaped,        // insertion: no star grown from the bad tet is star-shaped
  ring_too_large,         // edge removal of a ring larger than the configured maximum
  boundary_not_flat,      // a boundary vertex whose boundary is not exactly flat around it
  no_improvement,         // valid, but the worst world goodness did not strictly improve
  count
};
const char* reason_name(Reason r);

// The operations, by their trace names (op_name).
enum class Op : std::uint8_t {
  flip,  // 2D
  flip23,
  flip32,
  edge_removal,
  multi_face_removal,
  flip22,
  flip44,
  contraction,
  insertion,
  smoothing,
  boundary_smoothing,    // traced as smoothing
  boundary_contraction,  // traced as contraction
  edge_split,            // traced as insertion (the boundary refinement pass)
  count
};
// The name reports and summary.json use (boundary variants named as such).
const char* op_name(Op op);
// The name in traces: the boundary variants are their operation's (`smoothing`, ...).
const char* op_trace_name(Op op);

enum class Pass : std::uint8_t { topological, contraction, insertion, smoothing, count };
const char* pass_name(Pass p);

struct RemeshConfig {
  double threshold = 0.5;    // q_min for quality, d_max for energy
  int iterations = 3;        // N of Algorithm 9
  bool control_mesh = true;  // require material validity (off: thesis 5.2.4)
  VerifyMode verify = VerifyMode::local;
  int max_ring = 7;                // edge removal: largest ring tried
  int max_topological_rounds = 8;  // bound on "while TopologicalPass changes the mesh"
  // Do not try again an operation rejected on a neighbourhood that has not changed since
  // (in the same step). Changes nothing but the work done; off only to test that claim.
  bool remember_rejections = true;
  // Tests: never skip; instead try every remembered rejection again and throw
  // std::logic_error if the verdict differs from the one remembered.
  bool check_rejection_memory = false;
};

// Counters of one kind of operation or pass.
struct Counter {
  std::int64_t applied = 0, rejected = 0;
  // Not tried again: rejected before on the same, unchanged neighbourhood, so rejected
  // again for the same reason without the work (counted neither in `rejected` nor in
  // `reasons`).
  std::int64_t skipped = 0;
  std::array<std::int64_t, static_cast<int>(Reason::count)> reasons{};  // rejected, by reason
  bool used() const { return applied || rejected || skipped; }
};

struct RemeshStats {
  std::array<Counter, static_cast<int>(Op::count)> ops;       // by operation
  std::array<Counter, static_cast<int>(Pass::count)> passes;  // applied = ops kept in the pass
  Counter& of(Op op) { return ops[static_cast<int>(op)]; }
  const Counter& of(Op op) const { return ops[static_cast<int>(op)]; }
  Counter& of(Pass p) { return passes[static_cast<int>(p)]; }
  const Counter& of(Pass p) const { return passes[static_cast<int>(p)]; }
  std::int64_t applied() const;
  std::int64_t rejected() const;
  std::int64_t skipped() const;
};

// A non-owning reference to a callable (the operation body attempt() runs): unlike
// std::function it never allocates.
template <class Signature>
class FunctionRef;
template <class R, class... Args>
class FunctionRef<R(Args...)> {
 public:
  template <class F, class = std::enable_if_t<!std::is_same_v<std::decay_t<F>, FunctionRef>>>
  FunctionRef(F&& f)  // NOLINT: implicit, like std::function
      : object_(const_cast<void*>(static_cast<const void*>(std::addressof(f)))),
        call_([](void* o, Args... a) -> R {
          return (*static_cast<std::remove_reference_t<F>*>(o))(std::forward<Args>(a)...);
        }) {}
  R operator()(Args... a) const { return call_(object_, std::forward<Args>(a)...); }

 private:
  void* object_;
  R (*call_)(void*, Args...);
};

// Rejections remembered per neighbourhood. Every vertex carries the time its star last
// changed (an element containing it added, removed, or reshaped by a moved vertex); a
// rejection is stored with its time. An operation whose verdict depends only on the stars
// of its key vertices (listed by the operation) and that was rejected at time t is
// rejected again, for the same reason, as long as none of those stars changed after t.
class RejectionMemory {
 public:
  struct Key {
    Op op;
    std::array<VId, 3> v;  // the operation's key vertices, as the operation orders them
    bool operator==(const Key& o) const { return op == o.op && v == o.v; }
  };
  // The vertices whose stars a verdict depends on (kNone: unused); usually the key's.
  using Watch = std::array<VId, 4>;
  static Watch watch_of(const Key& k) { return {k.v[0], k.v[1], k.v[2], kNone}; }
  // The reason k was rejected for, if it was and nothing it depends on changed since.
  Reason recall(const Key& k) const;
  void remember(const Key& k, Reason r, const Watch& watch);
  // The star of v changed now.
  void touch(VId v);
  // A new step: forget every rejection (the deformation moved the world).
  void new_step() { forget_before_ = ++clock_; }
  // Committed change: advance the clock (stamps after this are "later").
  void tick() { ++clock_; }

 private:
  // 40 bytes (the key flattened, so that op and reason share one word's padding): the
  // table is the largest allocation of a run on a large mesh.
  struct Entry {
    std::uint64_t time = 0;  // 0: empty slot
    Watch watch{};
    std::array<VId, 3> v{};
    Op op{};
    Reason reason = Reason::ok;
    bool holds(const Key& k) const { return op == k.op && v == k.v; }
  };
  static std::size_t hash(const Key& k);
  void insert(const Entry& e);
  std::vector<std::uint64_t> changed_;  // per vertex slot
  std::vector<Entry> table_;            // open addressing, linear probing
  std::size_t used_ = 0;
  std::uint64_t clock_ = 1, forget_before_ = 1;
};

// The boundary neighbours u of v whose edge v-u is a crease (3D): its two boundary facets
// are not coplanar, in world or in material space (op_boundary_smooth.cpp). Boundary
// smoothing and contraction along a feature edge use it.
std::vector<VId> crease_neighbours(const Mesh<3>& m, VId v);

// An invariant violated inside revmesh: a bug (exit code 3).
class InvariantViolation : public std::runtime_error {
 public:
  InvariantViolation(const std::string& what, CheckReport r)
      : std::runtime_error(what), report(std::move(r)) {}
  CheckReport report;
};

template <int D>
class Remesher {
 public:
  // Tracing. A kept top-level operation is reported as one piece, or, if it asks for it
  // (attempt(..., true): the 3D insertion), in pieces, in order: its own changes and,
  // separately, each nested operation it kept (the smoothing and the flips after a 3D
  // insertion), so that every piece is one operation of one shape that leaves a valid
  // mesh. (A 3D contraction keeps its smoothing in its piece: the collapse alone may
  // leave a tet that only the smoothing makes positive.) describe(op, begin) is called
  // when a piece ends, for the journal range [begin, now), with the mesh as the piece
  // left it; the texts go to commit() in order when the top-level operation is kept, and
  // are dropped if it rolls back.
  struct Observer {
    std::function<std::string(const char* op, std::size_t begin)> describe;
    std::function<void(const std::vector<std::string>& pieces)> commit;
  };

  Remesher(Mesh<D>& m, Measure<D> measure, RemeshConfig cfg, Observer observer = {})
      : m_(m), measure_(measure), cfg_(cfg), observer_(std::move(observer)) {}

  // Algorithm 1: improve every bad element, worst first. Returns the number of bad
  // elements found at the start.
  std::size_t remesh_step();
  // The same, given the bad elements as (goodness, element), as bad_elements() finds them
  // (a caller that has just evaluated every element need not do it twice).
  using BadList = std::vector<std::pair<double, EId>>;
  std::size_t remesh_step(BadList bad);
  BadList bad_elements() const;
  // Algorithm 9.
  void improve_element(EId t);

  // ---- passes (each returns the surviving elements of A and the new ones) ----------
  bool topological_pass(std::vector<EId>& A);
  void contraction_pass(std::vector<EId>& A);
  void insertion_pass(std::vector<EId>& A);
  void smoothing_pass(std::vector<EId>& A);

  // ---- 2D operations (op_*.cpp) -------------------------------------------------------
  Reason can_flip_edge(VId a, VId b) const;
  Reason flip_edge(VId a, VId b);
  Reason can_contract_edge(VId keep, VId gone) const;
  // Whether the contraction could be kept at all (op_contract.cpp), before building it.
  Reason contraction_outlook(VId keep, VId gone) const;
  Reason contract_edge(VId keep, VId gone);
  Reason insert_vertex(EId t);
  Reason can_smooth_vertex(VId v) const;
  Reason smooth_vertex(VId v);
  // A boundary vertex within its flat boundary (op_boundary_smooth.cpp).
  Reason smooth_boundary_vertex(VId v);

  // ---- 3D operations (op3_*.cpp) ------------------------------------------------------
  // 2-3 flip of the face a-b-c shared by two tets: three tets around the new edge d-e.
  Reason can_flip23(VId a, VId b, VId c) const;
  Reason flip23(VId a, VId b, VId c);
  // Insertion into a galaxy of star-shaped cavities (op3_insert.cpp): the stars grown
  // from the seeds (bad tets, in that order), disjoint, each filled from its Chebyshev
  // centre, all as one operation (then each star alone if the galaxy is refused).
  struct Star {
    std::vector<EId> tets;
    std::vector<Simplex<3>> simplices;  // the tets as they were when the star grew
    std::vector<Facet<3>> rim;          // oriented so that (face, c) is positive
    Point<3> centre, material;          // the Chebyshev centre, in both spaces
  };
  Star grow_star(EId t, const std::vector<EId>& taken) const;
  Reason insert_stars(const std::vector<Star>& stars);
  Reason insert_galaxy(const std::vector<EId>& seeds);
  // Splits the edge a-b at its midpoint (op3_split.cpp; traced as an insertion): every tet
  // around it becomes two. Not an improvement but a refinement: kept if valid.
  Reason split_edge(VId a, VId b);
  // The boundary refinement pass (thesis section 5.2.2, fig. 5.5c): every boundary edge
  // split once, where its midpoint stays exactly on the boundary. Returns the splits kept.
  std::size_t refine_boundary();
  // The 2-2 flip of the boundary edge a-c in two tets, its boundary faces coplanar
  // (op3_flip22.cpp).
  Reason flip22(VId a, VId c);
  // Face removal of the interior face a-b-c (op3_face_removal.cpp): the best of the 2-3
  // flip and the multi-face removals that contain the face (Shewchuk's programme).
  Reason remove_face(VId a, VId b, VId c);
  // Edge removal of the interior edge a-b with n tets around it (3 <= n <= max_ring):
  // the 2n-4 tets of the best triangulation of its ring (a 3-2 flip when n = 3).
  Reason remove_edge(VId a, VId b);

  // ---- shared helpers -----------------------------------------------------------------
  // World goodness of the worst alive element of A (+inf if none).
  double worst_goodness(const std::vector<EId>& A) const;
  bool is_bad_goodness(double g) const;
  const RemeshStats& stats() const { return stats_; }
  // Puts back counts taken earlier: the run's step recovery, after undoing a step through
  // the journal, so that the counts describe the history that was kept.
  void restore_stats(const RemeshStats& s) { stats_ = s; }
  // Wall-clock seconds spent in each pass of Algorithm 9 (improve_element), nested work
  // counted in the pass that ran it; not part of the stats (time is not deterministic).
  const std::array<double, static_cast<int>(Pass::count)>& pass_seconds() const {
    return pass_seconds_;
  }
  const Measure<D>& measure() const { return measure_; }
  const RemeshConfig& config() const { return cfg_; }
  // Where the deformation puts vertex v if its material position were `material` (at the
  // current time): boundary smoothing moves a vertex in material space and its world
  // position follows. Without it, world follows through the star's piecewise-affine map.
  using DrivenWorld = std::function<Point<D>(VId v, const Point<D>& material)>;
  void set_driven_world(DrivenWorld f) { driven_world_ = std::move(f); }
  // Elements created or changed by the last committed operation.
  const std::vector<EId>& last_touched() const { return last_touched_; }

  // Runs mutate() in a transaction; keeps the change only if mutate() returns ok and
  // the footprint passes the acceptance rule (and the verification). Public for tests.
  // With nested_pieces, the nested operations it keeps are traced as pieces of their own.
  Reason attempt(Op op, FunctionRef<Reason()> mutate, bool nested_pieces = false);

  // A smoothing of v planned without touching the mesh (op_smooth.cpp), for v's star given
  // as simplices (as it is, or as an enclosing operation would leave it): ok and the
  // position it moves to, with the worst goodness of the star there; or why not.
  struct SmoothingPlan {
    Reason reason = Reason::degenerate;
    Point<D> world{}, material{};
    double worst = -std::numeric_limits<double>::infinity();
  };
  SmoothingPlan plan_smoothing(VId v, std::vector<Simplex<D>> star) const;
  SmoothingPlan plan_boundary_smoothing(VId v) const;
  // The elements of v's star, as simplices.
  std::vector<Simplex<D>> star_simplices(VId v) const;

  // Material position of a world point, by barycentric interpolation through the
  // element of `candidates` that contains it in world space (exact containment test).
  // Returns false if no candidate contains it.
  bool interpolate_material(const std::vector<EId>& candidates, const Point<D>& world,
                            Point<D>& material) const;

 private:
  // The acceptance rule; `windings`: also the stars' winding (else the caller checks it).
  Reason judge(const Footprint<D>& fp, bool windings = true);
  // The operation attempt() runs now asks for no strict improvement (a refinement).
  bool refining_ = false;
  void note(Op op, Reason r);
  void in_pass(Pass pass, Reason r);
  // The rejection memory, consulted and fed only at top level: inside an operation the
  // mesh holds changes that may yet be rolled back. recalled() counts a skip.
  bool recalled(const RejectionMemory::Key& k, Reason& r);
  Reason remembered(const RejectionMemory::Key& k, Reason r);
  Reason remembered(const RejectionMemory::Key& k, Reason r, const RejectionMemory::Watch& watch);
  // A kept top-level change: the stars of every vertex it touched changed now.
  void touch(const Footprint<D>& fp);
  void merge_touched(std::vector<EId>& A) const;
  // Where smooth_vertex() moves v: the average of its neighbours (2D) or the Chebyshev
  // centre of its star (3D), for the star given as simplices. False if there is none.
  bool smoothing_target(VId v, const std::vector<Simplex<D>>& star, Point<D>& target) const;

  Mesh<D>& m_;
  Measure<D> measure_;
  RemeshConfig cfg_;
  Observer observer_;
  DrivenWorld driven_world_;
  RemeshStats stats_;
  std::array<double, static_cast<int>(Pass::count)> pass_seconds_{};
  RejectionMemory memory_;
  bool remembering_ = false;
  struct RecallCheck {
    bool pending = false;
    RejectionMemory::Key key{};
    Reason reason = Reason::ok;
  } recall_check_;  // inside remesh_step(), where only the remesher mutates
  // The operations under way, outermost first, each with the journal mark from which its
  // changes are not yet described (see Observer), and the pieces described so far.
  struct Open {
    Op op;
    std::size_t unflushed;
    bool reported;  // a piece of its own (else part of an enclosing operation's piece)
    bool split;     // its nested operations are pieces of their own
  };
  void flush_piece(Open& o);
  // Inside an operation traced in pieces: what it changed so far becomes a piece.
  void end_piece() {
    if (!open_.empty() && open_.back().reported && open_.back().split) flush_piece(open_.back());
  }
  std::vector<Open> open_;
  std::vector<std::string> pending_;
  std::vector<EId> last_touched_;
};

}  // namespace revmesh

namespace revmesh {
// Operations whose geometry differs by dimension are specializations: 2D in op_*.cpp,
// 3D in op3_*.cpp. contract_edge() and smooth_vertex() are shared (op_contract.cpp,
// op_smooth.cpp) and differ only in their precondition and smoothing target.
template <>
Reason Remesher<2>::can_flip_edge(VId a, VId b) const;
template <>
Reason Remesher<2>::flip_edge(VId a, VId b);
template <>
Reason Remesher<2>::can_contract_edge(VId keep, VId gone) const;
template <>
Reason Remesher<3>::can_contract_edge(VId keep, VId gone) const;
template <>
Reason Remesher<2>::insert_vertex(EId t);
template <>
Reason Remesher<3>::insert_vertex(EId t);
template <>
Reason Remesher<3>::can_flip23(VId a, VId b, VId c) const;
template <>
Reason Remesher<3>::flip23(VId a, VId b, VId c);
template <>
Reason Remesher<3>::remove_edge(VId a, VId b);
template <>
Reason Remesher<3>::remove_face(VId a, VId b, VId c);
template <>
Reason Remesher<3>::flip22(VId a, VId c);
template <>
Reason Remesher<3>::split_edge(VId a, VId b);
template <>
std::size_t Remesher<3>::refine_boundary();
template <>
typename Remesher<3>::Star Remesher<3>::grow_star(EId t, const std::vector<EId>& taken) const;
template <>
Reason Remesher<3>::insert_stars(const std::vector<Star>& stars);
template <>
Reason Remesher<3>::insert_galaxy(const std::vector<EId>& seeds);
}  // namespace revmesh
