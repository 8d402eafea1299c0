/// \file
/// A simplicial mesh living in two spaces: material (rest) and world (deformed).
///
/// One connectivity, two coordinate arrays. Elements are triangles (D = 2) or tetrahedra
/// (D = 3) stored as D+1 vertex ids in positive orientation. Derived structures — the
/// sorted list of incident elements of every vertex and the element adjacency through
/// facets — are pure functions of the element array, so restoring the elements and the
/// free lists restores them too.
///
/// All mutation goes through six primitive mutators (add/remove element, add/remove
/// vertex, set world/material position). Each one appends to the journal what it
/// overwrote; undo_to(mark) replays those records backwards. Operations never write
/// inverse code: they open a Transaction (journal.hpp) which commits or rolls back.
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "reference/mesh/incidence.hpp"
#include "reference/mesh/journal.hpp"
#include "reference/mesh/types.hpp"

namespace revmesh {

template <int E>
struct MeshTestAccess;

/// A triangle (D = 2) or tetrahedral (D = 3) mesh in two spaces, material and world, with
/// its journal. See the file comment.
///
/// Ids are slots: removing a vertex or element frees its slot, and the next add reuses
/// the most recently freed one. Accessors taking an id do not check it: the caller passes
/// a valid slot (alive, unless stated otherwise). The mesh itself checks no invariant: it
/// holds whatever it is given (the checker, invariants/checker.hpp, judges it), and only
/// keeps its derived structures (incidence, adjacency) consistent with its elements.
template <int D>
class Mesh {
 public:
  static_assert(D == 2 || D == 3, "triangle or tetrahedral meshes only");
  static constexpr int kDim = D;        ///< the dimension D
  static constexpr int kVerts = D + 1;  ///< vertices per element

  Mesh() = default;  ///< An empty mesh with an empty journal.

  /// Builds a mesh from a soup. Nothing is assumed about validity: a facet shared by
  /// three or more elements simply gets no adjacency (the checker reports it).
  /// Element ids and vertex ids are the soup's indices; every vertex id must be in
  /// [0, world.size()). The journal starts empty. Throws std::invalid_argument if world
  /// and material differ in size.
  static Mesh from_soup(std::vector<Point<D>> world, std::vector<Point<D>> material,
                        std::vector<Simplex<D>> elements);

  // ---- sizes and liveness -------------------------------------------------------------
  /// Number of vertex slots, alive or free: vertex ids are below it.
  int vertex_slots() const { return static_cast<int>(world_.size()); }
  /// Number of element slots, alive or free: element ids are below it.
  int element_slots() const { return static_cast<int>(elements_.size()); }
  /// Number of alive vertices.
  int num_vertices() const { return vertex_slots() - static_cast<int>(free_vertices_.size()); }
  /// Number of alive elements.
  int num_elements() const { return element_slots() - static_cast<int>(free_elements_.size()); }
  /// True iff v is a slot in range and alive (any v may be asked).
  bool vertex_alive(VId v) const { return v >= 0 && v < vertex_slots() && vertex_alive_[v]; }
  /// True iff e is a slot in range and alive (any e may be asked).
  bool element_alive(EId e) const {
    return e >= 0 && e < element_slots() && elements_[e][0] != kNone;
  }

  // ---- geometry -----------------------------------------------------------------------
  /// World (deformed) position of vertex v.
  const Point<D>& world(VId v) const { return world_[v]; }
  /// Material (rest) position of vertex v.
  const Point<D>& material(VId v) const { return material_[v]; }
  /// Position of vertex v in space s.
  const Point<D>& position(Space s, VId v) const {
    return s == Space::world ? world_[v] : material_[v];
  }
  /// D+1 coordinate pointers of element e in space s (for the predicates): valid until
  /// the mesh next gains a vertex slot.
  std::array<const double*, D + 1> corners(Space s, EId e) const {
    std::array<const double*, D + 1> p;
    for (int i = 0; i < kVerts; ++i) p[i] = position(s, elements_[e][i]).data();
    return p;
  }

  // ---- topology -----------------------------------------------------------------------
  /// The D+1 vertex ids of element e, in its stored (positive, if valid) order.
  const Simplex<D>& element(EId e) const { return elements_[e]; }
  /// Element across the facet opposite local vertex i of e, or kNone (boundary, or a
  /// facet shared by more than two elements in a broken input).
  EId neighbor(EId e, int i) const { return adjacency_[e][i]; }
  /// Elements containing v (its star), sorted by id. Valid until the mesh next changes
  /// (any mutator may move the lists: copy it first to keep it across a change).
  std::span<const EId> incident(VId v) const { return incident_[v]; }
  /// Local index of vertex v in element e, or -1.
  int local_index(EId e, VId v) const {
    for (int i = 0; i < kVerts; ++i)
      if (elements_[e][i] == v) return i;
    return -1;
  }
  /// Local index of the vertex of e that is not in facet f (f must be a facet of e).
  int local_opposite(EId e, const Facet<D>& f) const;
  /// Facet of e opposite local vertex i, ordered so that (facet..., opposite) keeps e's
  /// orientation parity: facet(e,i) followed by element(e)[i] is an even permutation.
  Facet<D> facet(EId e, int i) const;
  /// True iff the facet of e opposite local vertex i has no neighbour (see neighbor()).
  bool is_boundary_facet(EId e, int i) const { return adjacency_[e][i] == kNone; }
  /// True iff v lies on a boundary facet.
  bool is_boundary_vertex(VId v) const;
  /// The same for every vertex slot at once (1 on the boundary), in one pass over the
  /// elements' facets.
  std::vector<std::uint8_t> boundary_vertex_flags() const;
  /// Elements containing all of the n given vertices (sorted by id): the two elements of a
  /// facet, the ring of an edge, the star of a vertex.
  std::vector<EId> elements_containing(const VId* vs, int n) const;
  /// The same without allocating: writes the first `cap` of them to out and returns how
  /// many there are in all (out may be null when cap is 0).
  int elements_containing(const VId* vs, int n, EId* out, int cap) const;
  /// Whether any element contains all of the given vertices (an edge or facet exists).
  bool any_element_containing(const VId* vs, int n) const {
    return elements_containing(vs, n, nullptr, 0) > 0;
  }
  /// The elements containing the edge a-b (its ring), sorted by id.
  std::vector<EId> elements_around_edge(VId a, VId b) const {
    VId vs[2] = {a, b};
    return elements_containing(vs, 2);
  }
  /// The vertices adjacent to v (sorted).
  std::vector<VId> vertex_neighbors(VId v) const;
  /// Alive element with exactly this vertex set (any order), or kNone.
  EId find_element(const Simplex<D>& s) const;

  // ---- the journaled primitive mutators ----------------------------------------
  // Each appends one record to the journal (undo_to() reverts it) and keeps incidence and
  // adjacency up to date. None judges validity: orientation, manifoldness and the rest are
  // the caller's (the remesher's acceptance rule, the checker).

  /// Adds the element s (D+1 alive, distinct vertex ids; positive orientation expected but
  /// not checked) in the most recently freed slot, or a new one. Returns its id.
  EId add_element(const Simplex<D>& s);
  /// Removes the alive element e; its slot becomes free. Its vertices stay.
  void remove_element(EId e);
  /// Adds a vertex at the given world and material positions in the most recently freed
  /// slot, or a new one. Returns its id.
  VId add_vertex(const Point<D>& world, const Point<D>& material);
  /// A vertex with a chosen id: a dead slot, or the next new slot (for replaying traces
  /// of other implementations). Throws std::invalid_argument for an alive or far id.
  VId add_vertex_at(VId id, const Point<D>& world, const Point<D>& material);
  /// Removes the alive vertex v, which must have no incident element (else throws
  /// std::logic_error); its slot becomes free.
  void remove_vertex(VId v);
  /// Moves vertex v in world space to p.
  void set_world(VId v, const Point<D>& p);
  /// Moves vertex v in material space to p.
  void set_material(VId v, const Point<D>& p);
  /// Moves vertex v in space s to p (set_world or set_material).
  void set_position(Space s, VId v, const Point<D>& p) {
    s == Space::world ? set_world(v, p) : set_material(v, p);
  }

  // ---- journal ------------------------------------------------------------------------
  /// The journal's length now: a point to come back to with undo_to().
  std::size_t mark() const { return journal_.size(); }
  /// Undoes every record after mark, newest first, and drops them. Postcondition: the mesh
  /// is identical() to what it was when mark() returned `mark` (invariant I5: bit-for-bit,
  /// free lists, incidence and adjacency included). mark must not exceed mark().
  void undo_to(std::size_t mark);
  /// The records so far (read-only): what footprint_since() and touched_since() read.
  const Journal<D>& journal() const { return journal_; }
  /// Drops records (the mesh keeps its state): used when history is not wanted. Marks
  /// taken before can no longer be undone to.
  void clear_journal() { journal_.clear(); }
  /// The same, and the journal's memory is given back (its room stays otherwise: a run
  /// that clears it every step reuses it).
  void release_journal() { journal_.release(); }
  /// Gives back the facet adjacency and the incidence lists, for a mesh that from now on
  /// is only read and then destroyed (the end of a run that will not undo, before its
  /// final mesh is copied out). Afterwards only the elements, the positions, which slots
  /// are alive and the counts may be read, and the mesh assigned or destroyed: every
  /// query or change that uses adjacency or incidence is invalid.
  void release_topology() {
    adjacency_ = {};
    incident_ = Incidence();
  }

  /// Bit-for-bit equality of everything, free lists, adjacency and incidence included
  /// (the journal is not compared). Doubles are compared by their bits (so -0.0 != 0.0,
  /// and NaNs compare by payload).
  bool identical(const Mesh& other) const;
  /// Human-readable first difference, for test failures ("" if identical).
  std::string first_difference(const Mesh& other) const;

 private:
  // Tests reach the derived structures through this (tests/invariants/test_checker.cpp:
  // corrupting them on purpose shows that the checker notices).
  template <int E>
  friend struct MeshTestAccess;
  void link(EId e);    // sets adjacency of e and its neighbours, adds e to incidence
  void unlink(EId e);  // the reverse
  VId fewest_incident(const Facet<D>& f) const;
  void grow_vertex_arrays();  // room for one more vertex slot (detail::make_room)

  std::vector<Point<D>> world_, material_;
  std::vector<std::uint8_t> vertex_alive_;
  std::vector<Simplex<D>> elements_;  // [0] == kNone marks a free slot
  std::vector<std::array<EId, D + 1>> adjacency_;
  Incidence incident_;
  std::vector<VId> free_vertices_;
  std::vector<EId> free_elements_;
  Journal<D> journal_;
};

}  // namespace revmesh

#include "reference/mesh/mesh_impl.hpp"
