/// \file
/// The invariant checker (docs/oracle.md): I1 material validity, I2 world validity,
/// I3 manifoldness, I4 domain preservation. It stands apart from the operations: it only
/// reads a mesh (or a footprint of changes) and reports every violation with ids.
///
/// Every yes/no that depends on a sign uses the exact predicates. Nothing is assumed
/// about where the mesh came from: it works on meshes read from any tool.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "predicates/predicates.hpp"
#include "reference/mesh/footprint.hpp"
#include "reference/mesh/mesh.hpp"

namespace revmesh {

/// The invariants the checker judges (docs/oracle.md). I1 and I2: every element positively
/// oriented (exact orient) in material, resp. world space. I3: the mesh is a manifold
/// (each facet in at most two elements, with opposite orientations; a closed boundary;
/// every vertex star connected, in 3D every edge fan one fan; an interior star winds once
/// around its vertex). I4: an operation keeps the domain (exact measure and boundary).
/// I5: undo restores bit-for-bit (judged by the journal's users, e.g. replay's reverse).
/// data_structure: the mesh's stored incidence or adjacency disagrees with its elements.
enum class Invariant {
  I1_material,     // every element positively oriented in material space
  I2_world,        // every element positively oriented in world space
  I3_manifold,     // facets, boundary, vertex stars
  I4_domain,       // exact measure and boundary preserved by an operation
  I5_revert,       // undo restores bit-for-bit (checked by the journal's users)
  data_structure,  // the mesh's own adjacency / incidence disagree with its elements
};
/// The short name of an invariant: "I1".."I5", or "data" for data_structure.
const char* invariant_name(Invariant i);

/// One violation of an invariant, with the ids it concerns.
struct Violation {
  /// The invariant violated.
  Invariant invariant;
  /// What exactly is wrong, as a stable identifier (reports and tests match on it).
  std::string kind;                    // e.g. "inverted", "degenerate", "facet_in_3_elements"
  std::vector<std::int64_t> elements;  // element slots
  /// The vertex ids involved.
  std::vector<std::int64_t> vertices;
  /// One line for people.
  std::string message;  // decimals only; the exact values are in `exact`
  /// The facets the violation is about, as vertex ids (boundary_changed: the boundary
  /// facets the operation removed, then those it added).
  std::vector<std::vector<std::int64_t>> facets = {};
  /// Exact quantities behind the message, by name, as rationals "p/q" (measure_changed_*:
  /// "before", "after", "change").
  std::vector<std::pair<std::string, std::string>> exact = {};
};
/// \var Violation::elements
/// The element slots involved.

/// How many elements are positive, negative or degenerate (exact orientation) in a space.
struct OrientationCounts {
  /// Counts of exact orientation +1, -1 and 0.
  ///@{
  std::int64_t positive = 0, negative = 0, degenerate = 0;
  ///@}
};

/// What a caller knows about world windings across operations (see check_operation):
/// once[v] != 0 says that v is an interior vertex whose world star is all positive and
/// covers v's neighbourhood exactly once. check_operation reads it for the mesh before
/// the operation and leaves it right for the mesh after (for every vertex whose star the
/// operation changed). A caller that changes the mesh in any other way (a deformation)
/// must clear what it changed. Replay keeps one, and so does the run's remesher inside
/// each step.
struct WorldWindingMemo {
  std::vector<std::uint8_t> once;  ///< by vertex slot (missing: 0)
  /// once[v], or false beyond the array.
  bool known(VId v) const {
    return v >= 0 && static_cast<std::size_t>(v) < once.size() && once[v] != 0;
  }
  /// Sets once[v] (growing the array as needed).
  void set(VId v, bool on) {
    if (v < 0) return;
    if (static_cast<std::size_t>(v) >= once.size()) {
      if (!on) return;
      once.resize(static_cast<std::size_t>(v) + 1, 0);
    }
    once[static_cast<std::size_t>(v)] = on;
  }
  /// Forgets everything.
  void clear() { once.clear(); }
};

/// What a check looks at, and how it reports.
struct CheckOptions {
  /// Check I2 (and I3's star injectivity) in world space.
  bool world = true;              // check I2 (and I3's star injectivity) in world space
  bool material = true;           // check I1 (and star injectivity) in material space
  bool manifold = true;           // check I3
  std::size_t max_examples = 20;  // violations kept per kind (all are counted)
  /// check_operation only: the mesh satisfied I1 and I3 in material space before the
  /// operation (as it does after every checked operation of a run or a replay). Then the
  /// material winding of the stars an operation touches is certified without computing
  /// it when the operation's region keeps its boundary and lies in the star of one vertex,
  /// or becomes the star of one vertex, which winds once (see check_operation).
  bool material_valid_before = false;
  /// check_operation only: what is known about world windings before the operation; kept
  /// right for the mesh after (see WorldWindingMemo). With the material certificate it
  /// certifies the world windings too (see check_operation). Null: not used.
  WorldWindingMemo* world_memo = nullptr;
  /// How messages name element slot e (default: its number). `revmesh check` names an
  /// element as its file does, replay by its vertices as the trace does; with
  /// element_name_shows_vertices the name already lists the vertices, so messages do not
  /// add them again.
  std::function<std::string(EId)> element_name = {};
  /// element_name's names already list the element's vertices (see element_name).
  bool element_name_shows_vertices = false;
};
/// \var CheckOptions::material
/// Check I1 (and star injectivity) in material space.

/// \var CheckOptions::manifold
/// Check I3.

/// \var CheckOptions::max_examples
/// Violations kept per kind (all are counted in CheckReport::counts).

/// The outcome of a check: the violations found (a few examples per kind, every one
/// counted) and the orientation counts of the elements looked at.
class CheckReport {
 public:
  /// The violations kept, in the order found.
  std::vector<Violation> violations;                         // at most max_examples per kind
  std::vector<std::pair<std::string, std::int64_t>> counts;  // kind -> total, first-seen order
  /// Orientation counts of the checked elements in world and material space.
  ///@{
  OrientationCounts world, material;
  ///@}
  /// True iff no violation was found.
  bool ok() const { return violations.empty(); }
  /// True iff a violation of invariant inv was found.
  bool has(Invariant inv) const;
  /// True iff a violation of this kind was found.
  bool has(const std::string& kind) const;
  /// How many violations of this kind were found (kept or not).
  std::int64_t count(const std::string& kind) const;
  /// Counts v, and keeps it if fewer than max_examples of its kind are kept.
  void add(Violation v, std::size_t max_examples);
  /// Adds other's counts and violations (keeping at most max_examples per kind).
  void merge(const CheckReport& other, std::size_t max_examples);
  /// One line per violation kind: "I3 facet_in_3_elements (2): facet 3 5 7 lies in ..."
  std::string summary() const;
};
/// \var CheckReport::counts
/// Every violation counted by kind (including those not kept).

/// Whole-mesh check: I1 and I2 (exact orientation of every alive element, as the options
/// ask), I3 (each facet in at most two elements with opposite orientations, closed
/// boundary, connected stars, 3D edge fans, star winding) and the mesh's own incidence and
/// adjacency (data_structure). Assumes nothing about where the mesh came from; only reads
/// it. Throws std::domain_error on a non-finite coordinate.
template <int D>
CheckReport check_mesh(const Mesh<D>& m, const CheckOptions& opt = {});

/// Check of a neighbourhood: the given elements, and the stars of their vertices (the
/// same tests as check_mesh, restricted to them).
template <int D>
CheckReport check_local(const Mesh<D>& m, const std::vector<EId>& elements,
                        const CheckOptions& opt = {});

/// Check of a region given explicitly: `elements` (orientation; each facet in at most two
/// elements, adjacency, opposite orientations), the stars of `stars_changed` in full
/// (boundary closedness through the vertex, connectivity, edge fans, winding) and, for
/// `stars_moved` (stars whose elements are the same, some of their vertices moved), the
/// winding only. check_local is the case where every vertex of `elements` has changed.
/// touched_since() gives the three lists for a journal range.
template <int D>
CheckReport check_region(const Mesh<D>& m, const std::vector<EId>& elements,
                         const std::vector<VId>& stars_changed, const std::vector<VId>& stars_moved,
                         const CheckOptions& opt = {});

/// Check of one operation, given its footprint on the mesh as it is now (after):
/// new and changed elements positive (I1 always; I2 for new elements, and no changed
/// element newly non-positive), exact measure of the changed region equal before and
/// after in both spaces, boundary vertices not moved, boundary facets re-tessellated
/// only within one exact line / plane (I4), and a local I3 check around the change.
/// Everything that depends on a sign is exact. This is the check attempt() runs under
/// --verify local, and the check replay runs on every trace line.
template <int D>
CheckReport check_operation(const Mesh<D>& m, const Footprint<D>& fp, const CheckOptions& opt = {});

/// For tests: while on, every check that check_operation certifies instead of computing
/// (the material winding; with it the topology of the touched stars; the world windings
/// with a WorldWindingMemo) is computed as well, and a certified verdict that the computation
/// contradicts throws std::logic_error. Off by default; the property tests and the trace corpus
/// turn it on.
void set_certificate_audit(bool on);

/// Gives back the memory the checks keep between calls on this thread (the exact
/// orientations they remember, an array as long as the largest mesh checked); the next
/// check grows it again. A run calls it before writing its final mesh.
void release_check_memory();

/// True iff all the points lie on one line (D = 2) or one plane (D = 3), decided exactly
/// (true for at most D points, or when all coincide).
template <int D>
bool exactly_flat(const std::vector<const double*>& pts);

/// True iff the facets given as consecutive groups of D points lie on one exact line (2D),
/// or on at most two exact planes (3D), each facet on one of them: where the boundary may be
/// re-tessellated without changing it as a point set (two planes bound no volume).
template <int D>
bool on_flat_pieces(const std::vector<const double*>& pts);

/// Winding number of the link of v around v in space sp, computed exactly: false if a
/// star element is not positive there (that is reported as I1 / I2 on its own). 1 for a locally
/// injective interior vertex. `star` is v's star (Mesh::incident(v)); on true, `winding`
/// holds the number.
template <int D>
bool star_winding(const Mesh<D>& m, VId v, std::span<const EId> star, Space sp, int& winding);
/// star_winding() for a star whose elements the caller has already found positive in sp
/// (the per-step check orients every element first): the same answer, without orienting
/// them again. Its answer means nothing if one of them is not positive.
template <int D>
bool star_winding_of_positive(const Mesh<D>& m, VId v, std::span<const EId> star, Space sp,
                              int& winding);

/// Exact sum of the signed measures of all alive elements in one space (the quantity I4
/// keeps).
template <int D>
pred::ExactMeasure total_measure(const Mesh<D>& m, Space s);

}  // namespace revmesh
