/// \file
/// The remesher: local operations, the accept-or-roll-back rule, and the passes of the
/// thesis's Algorithms 1-9.
///
/// Every operation is one small unit in its own file (ops/op_*.cpp; 3D: ops/op3_*.cpp): a const
/// query `can_<op>()` that says why not (a typed Reason), and the operation itself, which mutates
/// the mesh only through the journaled primitives inside attempt(). attempt() then judges
/// the change from its footprint alone:
///   - every new or changed element is positive in material space (the control mesh),
///   - every new element is positive in world space, and no changed element becomes
///     non-positive (inverted elements left by a deformation may only disappear),
///   - the worst world goodness of the changed region strictly improves,
///   - no touched interior vertex's star, all positive, wraps around it more than once;
/// otherwise the transaction rolls back. Nobody writes inverse code.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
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

/// How much checking attempt() adds to its acceptance rule for every kept top-level
/// operation (a violation found throws InvariantViolation).
enum class VerifyMode {
  off,    ///< none: the acceptance rule only
  local,  ///< check_operation() on the operation's footprint (the default)
  full    ///< check_operation() and the whole-mesh check_mesh()
};

/// Why an operation was not applied (ok: it was).
enum class Reason : std::uint8_t {
  ok,                     ///< applied
  no_such_edge,           ///< the edge / element does not exist
  boundary_edge,          ///< a flip of an edge with only one element
  boundary_face,          ///< a flip of a face with only one element
  boundary_vertex,        ///< a boundary vertex may not move or disappear here
  boundary_not_straight,  ///< contraction along a boundary that is not exactly straight
  link_condition,         ///< contraction would glue the mesh onto itself
  not_convex,             ///< the new elements would not all be positive (world)
  inverted_material,      ///< a new or changed element is not positive in material space
  inverted_world,         ///< a new element is not positive in world space
  not_injective,          ///< all elements positive, but a vertex star folds over itself
  outside_star,           ///< a smoothing target outside the vertex's star
  degenerate,             ///< the construction degenerates (e.g. empty cavity)
  not_star_shaped,        ///< insertion: no star grown from the bad tet is star-shaped
  ring_too_large,         ///< edge removal of a ring larger than the configured maximum
  boundary_not_flat,      ///< a boundary vertex whose boundary is not exactly flat around it
  no_improvement,         ///< valid, but the worst world goodness did not strictly improve
  count                   ///< the number of reasons (not a reason)
};
/// The reason's name in reports and stats ("ok", "boundary_edge", ...).
const char* reason_name(Reason r);

/// The operations, by their trace names (op_name).
enum class Op : std::uint8_t {
  flip,                  ///< 2D: edge flip
  flip23,                ///< 3D: 2-3 flip of an interior face
  flip32,                ///< 3D: 3-2 flip (edge removal of a ring of 3)
  edge_removal,          ///< 3D: edge removal of a ring of 4 or more
  multi_face_removal,    ///< 3D: multi-face removal (Shewchuk 2002)
  flip22,                ///< 3D: 2-2 flip of a boundary edge on coplanar faces
  flip44,                ///< 3D: 4-4 flip (a ring of 4 with a coplanar diagonal)
  contraction,           ///< edge contraction (half-edge collapse)
  insertion,             ///< vertex insertion (3D: a galaxy of stars)
  smoothing,             ///< vertex smoothing
  boundary_smoothing,    ///< traced as smoothing
  boundary_contraction,  ///< traced as contraction
  edge_split,            ///< traced as insertion (the boundary refinement pass)
  count                  ///< the number of operations (not an operation)
};
/// The name reports and summary.json use (boundary variants named as such).
const char* op_name(Op op);
/// The name in traces: the boundary variants are their operation's (`smoothing`, ...).
const char* op_trace_name(Op op);

/// The passes of Algorithm 9 (improve_element()), in the order it runs them.
enum class Pass : std::uint8_t {
  topological,  ///< flips (2D) / edge and face removals, 2-2 flips (3D)
  contraction,  ///< edge contractions
  insertion,    ///< vertex insertions (3D: galaxies)
  smoothing,    ///< vertex smoothing
  count         ///< the number of passes (not a pass)
};
/// The pass's name in reports and stats ("topological", ...).
const char* pass_name(Pass p);

/// What the remesher does and how much it checks (the run's --threshold, --iterations,
/// --no-control-mesh, --verify).
struct RemeshConfig {
  double threshold = 0.5;  ///< q_min for quality, d_max for energy
  int iterations = 3;      ///< N of Algorithm 9
  /// 3D smoothing: after the line search towards the Chebyshev centre, a few steps of
  /// steepest ascent of the star's worst goodness (on by default; off: the thesis's
  /// smoothing, run --no-smoothing-ascent).
  bool smoothing_ascent = true;
  /// 3D: after Algorithm 1, the closing sweep looks once more at the elements bad at the
  /// end of the step (on by default; off: the thesis's Algorithm 1, run
  /// --no-closing-sweep). See Remesher::closing_sweep().
  bool closing_sweep = true;
  bool control_mesh = true;               ///< require material validity (off: thesis 5.2.4)
  VerifyMode verify = VerifyMode::local;  ///< the checking added to the acceptance rule
  int max_ring = 7;                       ///< edge removal: largest ring tried
  int max_topological_rounds = 8;         ///< bound on "while TopologicalPass changes the mesh"
  /// Do not try again an operation rejected on a neighbourhood that has not changed since
  /// (in the same step). Changes nothing but the work done; off only to test that claim.
  bool remember_rejections = true;
  /// Tests: never skip; instead try every remembered rejection again and throw
  /// std::logic_error if the verdict differs from the one remembered.
  bool check_rejection_memory = false;
};

/// Counters of one kind of operation or pass.
struct Counter {
  /// Attempts kept, and attempts refused (for any reason but ok).
  ///@{
  std::int64_t applied = 0, rejected = 0;
  ///@}
  /// Not tried again: rejected before on the same, unchanged neighbourhood, so rejected
  /// again for the same reason without the work (counted neither in `rejected` nor in
  /// `reasons`).
  std::int64_t skipped = 0;
  std::array<std::int64_t, static_cast<int>(Reason::count)> reasons{};  ///< rejected, by reason
  /// True iff anything was counted.
  bool used() const { return applied || rejected || skipped; }
};

/// The remesher's counts, by operation and by pass (deterministic: the same run gives the
/// same counts).
struct RemeshStats {
  std::array<Counter, static_cast<int>(Op::count)> ops;       ///< by operation
  std::array<Counter, static_cast<int>(Pass::count)> passes;  ///< applied = ops kept in the pass
  /// The closing sweep's elements: made bad during their step (given Algorithm 9), and
  /// still bad after their turn (given a smoothing pass); [1] counts those it repaired
  /// (their working set ends good), [0] the others.
  ///@{
  std::array<std::int64_t, 2> swept_newly_bad{}, swept_still_bad{};
  ///@}
  Counter& of(Op op) { return ops[static_cast<int>(op)]; }                 ///< ops[op]
  const Counter& of(Op op) const { return ops[static_cast<int>(op)]; }     ///< ops[op]
  Counter& of(Pass p) { return passes[static_cast<int>(p)]; }              ///< passes[p]
  const Counter& of(Pass p) const { return passes[static_cast<int>(p)]; }  ///< passes[p]
  std::int64_t applied() const;   ///< Operations kept, summed over all operations.
  std::int64_t rejected() const;  ///< Operations refused, summed over all operations.
  std::int64_t skipped() const;   ///< Operations skipped, summed over all operations.
};

/// A non-owning reference to a callable (the operation body attempt() runs): unlike
/// std::function it never allocates. The callable must outlive the reference.
template <class Signature>
class FunctionRef;
/// FunctionRef for a callable of signature R(Args...).
template <class R, class... Args>
class FunctionRef<R(Args...)> {
 public:
  /// Refers to f (not copied).
  template <class F, class = std::enable_if_t<!std::is_same_v<std::decay_t<F>, FunctionRef>>>
  FunctionRef(F&& f)  // NOLINT: implicit, like std::function
      : object_(const_cast<void*>(static_cast<const void*>(std::addressof(f)))),
        call_([](void* o, Args... a) -> R {
          return (*static_cast<std::remove_reference_t<F>*>(o))(std::forward<Args>(a)...);
        }) {}
  /// Calls the callable.
  R operator()(Args... a) const { return call_(object_, std::forward<Args>(a)...); }

 private:
  void* object_;
  R (*call_)(void*, Args...);
};

/// Rejections remembered per neighbourhood. Every vertex carries the time its star last
/// changed (an element containing it added, removed, or reshaped by a moved vertex); a
/// rejection is stored with its time. An operation whose verdict depends only on the stars
/// of its key vertices (listed by the operation) and that was rejected at time t is
/// rejected again, for the same reason, as long as none of those stars changed after t.
/// An optimisation only: with or without it the remesher keeps the same operations
/// (RemeshConfig::check_rejection_memory tests that).
class RejectionMemory {
 public:
  /// Which attempt: an operation and its key vertices.
  struct Key {
    Op op;                 ///< the operation
    std::array<VId, 3> v;  ///< the operation's key vertices, as the operation orders them
    /// Same operation and same key vertices in the same order.
    bool operator==(const Key& o) const { return op == o.op && v == o.v; }
  };
  /// The vertices whose stars a verdict depends on (kNone: unused); usually the key's.
  using Watch = std::array<VId, 4>;
  /// The key's own vertices as its watch.
  static Watch watch_of(const Key& k) { return {k.v[0], k.v[1], k.v[2], kNone}; }
  /// The reason k was rejected for, if it was and nothing it depends on changed since;
  /// else Reason::ok (try it). The verdict depends on the stars of the key's own vertices.
  Reason recall(const Key& k) const { return recall(k, watch_of(k)); }
  /// The same for a verdict that depends on the stars of `watch`, which the operation
  /// names again at each attempt (so the memory need not store them): vertices it finds
  /// from the key, such as the two apexes of a face. If they are not the ones it found
  /// when it was rejected, one of their stars changed since (a new apex is in a new
  /// element on the face), and the rejection is not recalled.
  Reason recall(const Key& k, const Watch& watch) const;
  /// Remembers that k was rejected for r now, a verdict on the stars of `watch`.
  void remember(const Key& k, Reason r, const Watch& watch);
  /// The same for a verdict on the stars of the key's own vertices.
  void remember(const Key& k, Reason r) { remember(k, r, watch_of(k)); }
  /// The star of v changed now.
  void touch(VId v);
  /// A new step: forget every rejection (the deformation moved the world).
  void new_step() {
    tick();
    forget_before_ = clock_;
  }
  /// Forgets every rejection and gives the table's memory back (it grows again if used).
  void release() {
    table_ = {};
    changed_ = {};
    used_ = 0;
  }
  /// Committed change: advance the clock (stamps after this are "later"). The clock is 32
  /// bits (a run commits far fewer changes); at its end it stops, and with it the memory:
  /// every star touched from then on is "changed", and nothing more is remembered.
  void tick() {
    if (clock_ != kLastTime) ++clock_;
  }
  /// The clock's last time (see tick()).
  static constexpr std::uint32_t kLastTime = 0xffffffffu;
  /// The table's size in entries (at most kMaxSlots).
  std::size_t slots() const { return table_.size(); }
  /// The table's largest size in entries (655 KB). A rejection forgotten for want of room
  /// is only tried again, and rejected again: the work grows a little, the result stays
  /// the same. (Without a cap the table grew with the step's rejections: 10 MB, a third
  /// of the heap, on a 144,000-tet bar.)
  static constexpr std::size_t kMaxSlots = std::size_t{1} << 15;

 private:
  // 20 bytes (the key flattened, a 32-bit time, and no watch, which the caller names at
  // each recall): the table is the largest allocation of a run on a large mesh.
  struct Entry {
    std::uint32_t time = 0;  ///< 0: empty slot
    std::array<VId, 3> v{};
    Op op{};
    Reason reason = Reason::ok;
    bool watches_key = true;  ///< the verdict watched the key's own vertices
    bool holds(const Key& k) const { return op == k.op && v == k.v; }
  };

  static std::size_t hash(const Key& k);
  bool recallable(const Entry& e, const Watch& watch) const;
  void insert(const Entry& e);
  void rebuild();
  std::vector<std::uint32_t> changed_;  ///< per vertex slot
  std::vector<Entry> table_;            ///< open addressing, linear probing
  std::size_t used_ = 0;
  std::uint32_t clock_ = 1, forget_before_ = 1;
};

/// The boundary neighbours u of v whose edge v-u is a crease (3D): its two boundary facets
/// are not coplanar, in world or in material space (op_boundary_smooth.cpp). Boundary
/// smoothing and contraction along a feature edge use it. Decided exactly. Into out.
void crease_neighbours(const Mesh<3>& m, VId v, std::vector<VId>& out);

/// An invariant violated inside revmesh: a bug (exit code 3). Thrown by attempt() when the
/// verification (RemeshConfig::verify) finds a violation after an operation the acceptance
/// rule kept.
class InvariantViolation : public std::runtime_error {
 public:
  /// `what` says where; r holds the violations.
  InvariantViolation(const std::string& what, CheckReport r)
      : std::runtime_error(what), report(std::move(r)) {}
  CheckReport report;  ///< The checker's report of the violations.
};

/// The remesher of one Mesh: the operations, the acceptance rule, and the passes of the
/// thesis's Algorithms 1-9 (see the file comment).
///
/// It holds a reference to the mesh and changes it only through the journaled primitives:
/// every kept operation can be undone with Mesh::undo_to(). Every public operation
/// returns Reason::ok if it was kept, else why not, and then leaves the mesh exactly as it
/// was. Vertex and element arguments must be valid ids; an edge or face that does not
/// exist gives no_such_edge. The operations of one dimension only exist in it (calling
/// one for the other dimension does not link).
template <int D>
class Remesher {
 public:
  /// Tracing. A kept top-level operation is reported as one piece, or, if it asks for it
  /// (attempt(..., true): the 3D insertion), in pieces, in order: its own changes and,
  /// separately, each nested operation it kept (the smoothing and the flips after a 3D
  /// insertion), so that every piece is one operation of one shape that leaves a valid
  /// mesh. (A 3D contraction keeps its smoothing in its piece: the collapse alone may
  /// leave a tet that only the smoothing makes positive.) describe(op, begin) is called
  /// when a piece ends, for the journal range [begin, now), with the mesh as the piece
  /// left it; the texts go to commit() in order when the top-level operation is kept, and
  /// are dropped if it rolls back.
  struct Observer {
    /// Describes one piece (the trace writer: trace_line() of its footprint); may be empty.
    std::function<std::string(const char* op, std::size_t begin)> describe;
    /// Receives the pieces of a kept top-level operation, in order; may be empty.
    std::function<void(const std::vector<std::string>& pieces)> commit;
  };

  /// A remesher of m (which must outlive it) with the given measure and configuration.
  Remesher(Mesh<D>& m, Measure<D> measure, RemeshConfig cfg, Observer observer = {})
      : m_(m), measure_(measure), cfg_(cfg), observer_(std::move(observer)) {}

  /// Algorithm 1: improve every bad element, worst first (improve_element() on each one
  /// still bad when its turn comes), then in 3D the closing sweep. Returns the number of
  /// bad elements found at the start. Throws InvariantViolation if verification finds a
  /// bug.
  std::size_t remesh_step();
  /// The bad elements as (goodness, element) pairs.
  using BadList = std::vector<std::pair<double, EId>>;
  /// The same, given the bad elements as (goodness, element), as bad_elements() finds them
  /// (a caller that has just evaluated every element need not do it twice).
  std::size_t remesh_step(BadList bad);
  /// Every alive element whose world goodness is bad (RemeshConfig::threshold), in slot
  /// order.
  BadList bad_elements() const;
  /// Algorithm 9: on the working set A = {t}, up to RemeshConfig::iterations times, the
  /// topological pass until it stops changing the mesh, then the contraction, insertion
  /// and smoothing passes; returns as soon as the worst element of A is no longer bad.
  /// Returns A as it ends: every element that a kept operation created or changed and
  /// that is still alive (and t, if it is).
  std::vector<EId> improve_element(EId t);
  /// The closing sweep (3D; not in the thesis). Algorithm 1 gives each element bad after
  /// the deformation one turn. An operation is kept when it betters the worst of what it
  /// changes, so it can leave a bad element in its region, or make bad an element
  /// whose turn is over; Algorithm 1 does not look at them again. The sweep takes the
  /// elements bad now among `changed` (what the step's kept operations changed) and the
  /// step's bad elements `before` (as they were then), worst first: one made bad during
  /// the step gets Algorithm 9 like any bad element; one still bad after its own turn
  /// gets one smoothing pass over its vertices, whose stars have changed since.
  void closing_sweep(std::vector<Simplex<D>> before, std::vector<EId> changed);

  // ---- passes (each returns the surviving elements of A and the new ones) ----------
  /// The topological pass. 2D (Algorithm 2): flip every edge of A. 3D (Algorithm 4): per
  /// tet of A, remove one of its edges (a boundary edge: its 2-2 flip), else one of its
  /// faces (the better of a 2-3 flip and a multi-face removal). A becomes its surviving
  /// elements and the new ones. Returns true iff some operation was kept.
  bool topological_pass(std::vector<EId>& A);
  /// Contracts every edge of A that still exists, in whichever direction is kept first.
  void contraction_pass(std::vector<EId>& A);
  /// Algorithm 3: inserts a vertex into every element of A that is still bad (3D: the bad
  /// tets seed one galaxy, worst first; Algorithms 6 and 7).
  void insertion_pass(std::vector<EId>& A);
  /// Algorithm 8: smooths every vertex of A (a boundary vertex by boundary smoothing); a
  /// kept move adds the vertex's star to A.
  void smoothing_pass(std::vector<EId>& A);

  // ---- 2D operations (op_*.cpp) -------------------------------------------------------
  /// Whether the edge a-b can be flipped (2D): an interior edge whose two triangles form a
  /// strictly convex quadrilateral in world space (and in material space with the control
  /// mesh), decided exactly, and whose other diagonal c-d is not an edge yet. Does not
  /// judge improvement.
  Reason can_flip_edge(VId a, VId b) const;
  /// Edge flip (2D): the two triangles on a-b become the two on the other diagonal c-d,
  /// if can_flip_edge() and the acceptance rule allow it.
  Reason flip_edge(VId a, VId b);
  /// Whether `gone` may be merged into `keep` (2D and 3D): contraction_allowed() and
  /// link_condition().
  Reason can_contract_edge(VId keep, VId gone) const {
    const Reason r = contraction_allowed(keep, gone);
    return r == Reason::ok ? link_condition(keep, gone) : r;
  }
  /// can_contract_edge() but the link condition: keep-gone is an edge, and a boundary
  /// `gone` lies exactly on a straight boundary line (2D) or flat boundary piece / feature
  /// edge (3D), with keep along it.
  Reason contraction_allowed(VId keep, VId gone) const;
  /// The link condition of the edge keep-gone (which must be one): merging them keeps the
  /// mesh a manifold (3D: with a ghost vertex at the boundary).
  Reason link_condition(VId keep, VId gone) const;
  struct SmoothingPlan;
  /// Whether the contraction could be kept at all (op_contract.cpp), before building it:
  /// what attempt() would refuse of its end states (orientation in both spaces, goodness).
  /// If it is ok because keep's smoothing would be kept, `planned` is that smoothing (the
  /// plan smooth_vertex() will make once the contraction is built); else its reason is
  /// not ok.
  Reason contraction_outlook(VId keep, VId gone, SmoothingPlan& planned) const;
  /// Edge contraction as a half-edge collapse: `gone` is merged into `keep` (which stays
  /// where it is), the elements on the edge disappear, then `keep` is smoothed; all one
  /// operation, judged by the acceptance rule.
  Reason contract_edge(VId keep, VId gone);
  /// Vertex insertion into the bad element t. 2D: a Bowyer-Watson cavity (exact incircle
  /// tests) around t's world centroid, refilled as a fan, then the new vertex smoothed.
  /// 3D: insertion into the galaxy grown from t. t must be positive in world space.
  Reason insert_vertex(EId t);
  /// Whether v may be smoothed: an interior vertex (boundary vertices: see
  /// smooth_boundary_vertex()).
  Reason can_smooth_vertex(VId v) const;
  /// Vertex smoothing: the interior vertex v moves towards its target (2D: the average of
  /// its neighbours; 3D: the Chebyshev centre of its star), the best of four steps along
  /// the way; its material position follows by barycentric interpolation through its old
  /// star. Judged by the acceptance rule.
  Reason smooth_vertex(VId v);
  /// smooth_vertex() as `plan` says (planned for v's star as it is now), inside an
  /// enclosing operation (no rejection memory).
  Reason smooth_vertex_as_planned(VId v, const SmoothingPlan& plan);
  /// Boundary smoothing: a boundary vertex moves within its flat boundary, on one exact
  /// line (2D) or plane (3D) in both spaces, or along a feature edge (3D); corners never
  /// move (op_boundary_smooth.cpp). Its world position follows the deformation
  /// (set_driven_world()). Refused (boundary_not_flat) unless it stays exactly flat.
  Reason smooth_boundary_vertex(VId v);

  // ---- 3D operations (op3_*.cpp) ------------------------------------------------------
  /// Whether the face a-b-c can be 2-3 flipped: it is shared by two tets, with apexes d and
  /// e, and the edge d-e does not exist yet. Does not judge orientation or improvement.
  Reason can_flip23(VId a, VId b, VId c) const;
  /// 2-3 flip of the face a-b-c shared by two tets: three tets around the new edge d-e,
  /// kept if every new tet is positive in both spaces and the worst one is better.
  Reason flip23(VId a, VId b, VId c);
  /// A star of the 3D insertion (op3_insert.cpp): a cavity of tets grown from a bad tet,
  /// star-shaped about its Chebyshev centre in both spaces. Insertion fills a galaxy of
  /// such stars: the stars grown from the seeds (bad tets, in that order), disjoint, each
  /// filled from its Chebyshev centre, all as one operation (then each star alone if the
  /// galaxy is refused).
  struct Star {
    std::vector<EId> tets;              ///< the star's tets (empty: no star-shaped star grew)
    std::vector<Simplex<3>> simplices;  ///< the tets as they were when the star grew
    std::vector<Facet<3>> rim;          ///< oriented so that (face, c) is positive
    /// The Chebyshev centre, in world and material space.
    ///@{
    Point<3> centre, material;
    ///@}
  };
  /// Grows the star of the bad tet t (Algorithm 6), avoiding the tets in `taken` (those of
  /// the stars grown before): tet by tet across its rim, nearest face to the Chebyshev
  /// centre first (eq. 4.1), while it stays star-shaped in both spaces (decided exactly on
  /// the rounded centre). Does not touch the mesh.
  Star grow_star(EId t, const std::vector<EId>& taken) const;
  /// Fills the given disjoint stars (Algorithm 7): each star's tets are replaced by its
  /// rim faces coned to its centre, then each new vertex is smoothed and a topological
  /// pass runs on its new tets; all one operation, judged by the acceptance rule.
  Reason insert_stars(const std::vector<Star>& stars);
  /// 3D insertion into a galaxy: grows a star from each seed (bad tets, in that order) not
  /// yet in a star, and fills them all as one operation with insert_stars(); if the galaxy
  /// is refused, each of its stars is tried on its own.
  Reason insert_galaxy(const std::vector<EId>& seeds);
  /// Splits the edge a-b at its midpoint (op3_split.cpp; traced as an insertion): every tet
  /// around it becomes two. Not an improvement but a refinement: kept if valid.
  Reason split_edge(VId a, VId b);
  /// The boundary refinement pass (thesis section 5.2.2, fig. 5.5c): every boundary edge
  /// split once, where its midpoint stays exactly on the boundary. Returns the splits kept.
  std::size_t refine_boundary();
  /// The 2-2 flip of the boundary edge a-c in two tets, its boundary faces coplanar
  /// (op3_flip22.cpp): the boundary stays the same point set.
  Reason flip22(VId a, VId c);
  /// Face removal of the interior face a-b-c (op3_face_removal.cpp): the best of the 2-3
  /// flip and the multi-face removals that contain the face (Shewchuk's programme).
  Reason remove_face(VId a, VId b, VId c);
  /// Edge removal of the interior edge a-b with n tets around it (3 <= n <= max_ring):
  /// the 2n-4 tets of the best triangulation of its ring (a 3-2 flip when n = 3; Klincsek's
  /// dynamic programme maximizes the worst new tet). A boundary edge gives boundary_edge.
  Reason remove_edge(VId a, VId b);

  // ---- shared helpers -----------------------------------------------------------------
  /// World goodness of the worst alive element of A (+inf if none).
  double worst_goodness(const std::vector<EId>& A) const;
  /// True iff goodness g is bad under the configured threshold.
  bool is_bad_goodness(double g) const;
  const RemeshStats& stats() const { return stats_; }  ///< The counts so far.
  /// Gives back the memory of the rejection memory (which then remembers nothing): a run
  /// calls it before writing its final mesh. The remesher stays usable.
  void release_memory() {
    memory_.release();
    world_memo_ = {};
  }
  /// Puts back counts taken earlier: the run's step recovery, after undoing a step through
  /// the journal, so that the counts describe the history that was kept.
  void restore_stats(const RemeshStats& s) { stats_ = s; }
  /// Wall-clock seconds spent in each pass of Algorithm 9 (improve_element), nested work
  /// counted in the pass that ran it; not part of the stats (time is not deterministic).
  const std::array<double, static_cast<int>(Pass::count)>& pass_seconds() const {
    return pass_seconds_;
  }
  const Measure<D>& measure() const { return measure_; }  ///< The measure.
  const RemeshConfig& config() const { return cfg_; }     ///< The configuration.
  /// Where the deformation puts vertex v if its material position were `material` (at the
  /// current time): boundary smoothing moves a vertex in material space and its world
  /// position follows. Without it, world follows through the star's piecewise-affine map.
  using DrivenWorld = std::function<Point<D>(VId v, const Point<D>& material)>;
  /// Sets the DrivenWorld (the run sets it to its deformation at the step's time).
  void set_driven_world(DrivenWorld f) { driven_world_ = std::move(f); }
  /// Elements created or changed by the last committed operation.
  const std::vector<EId>& last_touched() const { return last_touched_; }

  /// Runs mutate() in a transaction; keeps the change only if mutate() returns ok and
  /// the footprint passes the acceptance rule (and the verification). Public for tests.
  /// With nested_pieces, the nested operations it keeps are traced as pieces of their own.
  ///
  /// The acceptance rule: every new or changed element positive in material space (with
  /// the control mesh); every new element positive in world space and no changed element
  /// newly non-positive; the worst world goodness of the changed region strictly better;
  /// no touched interior star winding around its vertex other than once. All signs exact.
  /// On refusal the mesh is exactly as before and the reason is returned; a violation
  /// found by the verification (RemeshConfig::verify) throws InvariantViolation.
  Reason attempt(Op op, FunctionRef<Reason()> mutate, bool nested_pieces = false);

  /// A smoothing of v planned without touching the mesh (op_smooth.cpp), for v's star given
  /// as simplices (as it is, or as an enclosing operation would leave it): ok and the
  /// position it moves to, with the worst goodness of the star there; or why not.
  struct SmoothingPlan {
    Reason reason = Reason::degenerate;  ///< ok, or why there is no move
    /// The position v moves to, in world and material space.
    ///@{
    Point<D> world{}, material{};
    ///@}
    /// The worst goodness of the star with v there.
    double worst = -std::numeric_limits<double>::infinity();
  };
  /// Plans smooth_vertex() for v with the star given as simplices (see SmoothingPlan).
  SmoothingPlan plan_smoothing(VId v, const std::vector<Simplex<D>>& star) const;
  /// Plans smooth_boundary_vertex() for v, its star as it is.
  SmoothingPlan plan_boundary_smoothing(VId v) const;
  /// The elements of v's star, as simplices.
  std::vector<Simplex<D>> star_simplices(VId v) const;

  /// Material position of a world point, by barycentric interpolation through the
  /// element of `candidates` that contains it in world space (exact containment test).
  /// Returns false if no candidate contains it.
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
  // A verdict on the stars of the key's own vertices, or (with `watch`) on those of the
  // vertices named (RejectionMemory::recall).
  bool recalled(const RejectionMemory::Key& k, Reason& r);
  bool recalled(const RejectionMemory::Key& k, const RejectionMemory::Watch& watch, Reason& r);
  Reason remembered(const RejectionMemory::Key& k, Reason r);
  Reason remembered(const RejectionMemory::Key& k, Reason r, const RejectionMemory::Watch& watch);
  // A kept top-level change: the stars of every vertex it touched changed now.
  void touch(const Footprint<D>& fp);
  void merge_touched(std::vector<EId>& A) const;
  // Calls f(e, s) for each element e of `bad` (sorted here, worst first) that is still the
  // simplex s it was when listed and still bad when its turn comes (passes.cpp). Returns
  // the simplices as listed.
  template <class F>
  std::vector<Simplex<D>> visit_still_bad(BadList& bad, F&& f);
  // Algorithm 9's goal for a working set: empty, or its worst element no longer bad.
  bool settled(const std::vector<EId>& A) const {
    return A.empty() || !is_bad_goodness(worst_goodness(A));
  }
  // Runs pass() and adds its wall-clock time to pass_seconds_[p] (thesis 5.2.1).
  template <class F>
  void timed(Pass p, F&& pass) {
    const auto t0 = std::chrono::steady_clock::now();
    pass();
    pass_seconds_[static_cast<int>(p)] +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  // Where smooth_vertex() moves v: the average of its neighbours (2D) or the Chebyshev
  // centre of its star (3D), for the star given as simplices. False if there is none.
  bool smoothing_target(VId v, const std::vector<Simplex<D>>& star, Point<D>& target) const;
  // The steepest ascent of RemeshConfig::smoothing_ascent, from world position p of v:
  // each position tried goes to consider(position), which updates plan if it is better.
  // If plan_worst_element is given, it tracks the star's index of the element whose
  // goodness is plan.worst, and the climb need not evaluate the star at plan.world again.
  template <class Consider>
  void climb_worst(VId v, const std::vector<Simplex<D>>& star, Point<D> p, Consider&& consider,
                   SmoothingPlan& plan, const std::size_t* plan_worst_element) const;
  // The ascent's direction dir bent along the elements of the star whose measure a step of
  // length `shortest` would at least halve (op_smooth.cpp). False if that is no use.
  bool bend_along_blocking(VId v, const std::vector<Simplex<D>>& star, const Point<D>& p,
                           double shortest, Point<D>& dir) const;

  Mesh<D>& m_;
  Measure<D> measure_;
  RemeshConfig cfg_;
  Observer observer_;
  DrivenWorld driven_world_;
  RemeshStats stats_;
  std::array<double, static_cast<int>(Pass::count)> pass_seconds_{};
  RejectionMemory memory_;
  // Inside remesh_step(), where only the remesher changes the mesh: the world windings
  // that the checks of kept operations found, so that a later operation whose region
  // they cover is certified (check_operation) instead of winding the same stars again.
  // Cleared at each step (the deformation moved the world).
  WorldWindingMemo world_memo_;
  bool in_step_ = false;  // inside remesh_step(): both memories are valid
  // The rejection memory is used inside a step unless --retry-rejected turned it off.
  bool remembering() const { return in_step_ && cfg_.remember_rejections; }
  struct RecallCheck {
    bool pending = false;
    RejectionMemory::Key key{};
    Reason reason = Reason::ok;
  } recall_check_;  ///< inside remesh_step(), where only the remesher mutates
  // The operations under way, outermost first, each with the journal mark from which its
  // changes are not yet described (see Observer), and the pieces described so far.
  struct Open {
    Op op;
    std::size_t unflushed;
    bool reported;  ///< a piece of its own (else part of an enclosing operation's piece)
    bool split;     ///< its nested operations are pieces of their own
  };
  void flush_piece(Open& o);
  // Inside an operation traced in pieces: what it changed so far becomes a piece.
  void end_piece() {
    if (!open_.empty() && open_.back().reported && open_.back().split) flush_piece(open_.back());
  }
  std::vector<Open> open_;
  // attempt()'s footprint of the change, one per depth of open operations (a nested
  // operation's is built while its enclosing one's is not yet): rebuilt for every
  // candidate built, into the same room. A deque, so that a deeper one added leaves the
  // references to the others valid.
  std::deque<Footprint<D>> footprints_;
  std::vector<std::string> pending_;
  std::vector<EId> last_touched_;
};

}  // namespace revmesh

namespace revmesh {
// Operations whose geometry differs by dimension are specializations: 2D in op_*.cpp,
// 3D in op3_*.cpp. contract_edge() and smooth_vertex() are shared (op_contract.cpp,
// op_smooth.cpp) and differ only in their precondition and smoothing target.
// (Hidden from the API docs: the contract of each is that of the member it specializes.)
/// \cond
template <>
Reason Remesher<2>::can_flip_edge(VId a, VId b) const;
template <>
Reason Remesher<2>::flip_edge(VId a, VId b);
template <>
Reason Remesher<2>::contraction_allowed(VId keep, VId gone) const;
template <>
Reason Remesher<3>::contraction_allowed(VId keep, VId gone) const;
template <>
Reason Remesher<2>::link_condition(VId keep, VId gone) const;
template <>
Reason Remesher<3>::link_condition(VId keep, VId gone) const;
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
/// \endcond
}  // namespace revmesh
