/// \file
/// The journal: the single undo mechanism of revmesh.
///
/// Each primitive mutator of Mesh appends one Record saying what it overwrote. Undoing a
/// record restores exactly that. Records are compact (a kind, a flag, an id and an index
/// into the removed elements' vertex ids or into the positions overwritten) because a
/// long run journals every deformation step, and a busy step of a large mesh tens of
/// thousands of removed elements.
///
/// Transaction is the scope an operation opens: it remembers the journal length at its
/// start, and unless commit() is called its destructor undoes everything after it.
/// Transactions nest: an inner rollback undoes only the inner part, and an inner commit
/// can still be undone by the outer scope.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>

#include "reference/mesh/types.hpp"

namespace revmesh {

/// What a journal record undoes: one primitive mutation of Mesh.
enum class RecordKind : std::uint8_t {
  add_element,     ///< id = new element; flag = appended (else popped from the free list)
  remove_element,  ///< id = element; ids = its D+1 vertex ids
  add_vertex,      ///< id = new vertex; flag = appended
  revive_vertex,   ///< id = vertex taken out of the free list; payload = its index there
  remove_vertex,   ///< id = vertex; positions = world then material position
  set_world,       ///< id = vertex; positions = previous world position
  set_material,    ///< id = vertex; positions = previous material position
};
/// One journal record: what one primitive mutator overwrote (see RecordKind).
struct Record {
  RecordKind kind;  ///< which mutation
  bool appended;    ///< the new slot was appended (else taken from the free list)
  std::int32_t id;  ///< the vertex or element id it concerns
  /// Index into the journal's vertex ids or positions, or (revive_vertex) the free-list index
  std::uint32_t payload;
};

/// The undo log of one Mesh: records, oldest first, and their payloads. Each is a deque,
/// not a vector: a busy step of a large mesh journals tens of thousands of records, and a
/// vector that doubles holds its old and its new copy at once, at the moment the step
/// reaches its largest; a deque grows by blocks and gives them back when cleared.
/// Only Mesh writes it (its primitive mutators push, Mesh::undo_to() pops); everyone else
/// reads it, through Mesh::journal().
template <int D>
class Journal {
 public:
  std::size_t size() const { return records_.size(); }  ///< Number of records.
  bool empty() const { return records_.empty(); }       ///< True iff there are no records.
  /// Record i (0 = oldest; i < size()).
  const Record& operator[](std::size_t i) const { return records_[i]; }
  /// The vertex ids of a remove_element record.
  const Simplex<D>& simplex(const Record& r) const { return simplices_[r.payload]; }
  /// Position k of a vertex record: the previous position of a set_world or set_material
  /// record (k = 0), the world (k = 0) and material (k = 1) positions of a remove_vertex.
  const Point<D>& position(const Record& r, int k = 0) const {
    return points_[r.payload + static_cast<std::size_t>(k)];
  }
  /// The free-list index of a revive_vertex record.
  std::size_t free_index(const Record& r) const { return r.payload; }

  /// Appends a record without payload.
  void push(RecordKind kind, std::int32_t id, bool appended = false) {
    records_.push_back({kind, appended, id, 0});
  }
  /// Appends a record of a removed element, with its vertex ids.
  void push(RecordKind kind, std::int32_t id, const Simplex<D>& s) {
    records_.push_back({kind, false, id, static_cast<std::uint32_t>(simplices_.size())});
    simplices_.push_back(s);
  }
  /// Appends a vertex record with n positions.
  void push(RecordKind kind, std::int32_t id, const Point<D>* p, int n) {
    records_.push_back({kind, false, id, static_cast<std::uint32_t>(points_.size())});
    points_.insert(points_.end(), p, p + n);
  }
  /// Appends a revive_vertex record with the vertex's index in the free list.
  void push_index(RecordKind kind, std::int32_t id, std::uint32_t index) {
    records_.push_back({kind, false, id, index});
  }
  /// Drops the newest record and its payload (size() > 0).
  void pop() {
    const Record& r = records_.back();
    if (r.kind == RecordKind::remove_element) {
      simplices_.pop_back();
    } else if (r.kind == RecordKind::remove_vertex) {
      points_.resize(points_.size() - 2);
    } else if (r.kind == RecordKind::set_world || r.kind == RecordKind::set_material) {
      points_.pop_back();
    }
    records_.pop_back();
  }
  /// Drops every record.
  void clear() {
    records_.clear();
    simplices_.clear();
    points_.clear();
  }
  /// Drops every record and gives all their room back.
  void release() {
    records_ = {};
    simplices_ = {};
    points_ = {};
  }

 private:
  std::deque<Record> records_;
  std::deque<Simplex<D>> simplices_;
  std::deque<Point<D>> points_;
};

/// RAII scope of one operation. See the file comment.
///
/// Precondition: scopes on one mesh nest (an inner one ends before the outer), and nothing
/// undoes the mesh to before start() while the scope is open.
template <class MeshT>
class Transaction {
 public:
  /// Opens the scope at the mesh's current mark().
  explicit Transaction(MeshT& mesh) : mesh_(mesh), mark_(mesh.mark()) {}
  /// Unless commit() or rollback() was called: undoes everything since start().
  ~Transaction() {
    if (!done_) mesh_.undo_to(mark_);
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;

  /// Keeps the changes (an enclosing scope may still undo them).
  void commit() { done_ = true; }
  /// Undoes every change since start() now; the destructor then does nothing.
  void rollback() {
    mesh_.undo_to(mark_);
    done_ = true;
  }
  /// The journal mark at which the scope opened.
  std::size_t start() const { return mark_; }

 private:
  MeshT& mesh_;
  std::size_t mark_;
  bool done_ = false;
};

}  // namespace revmesh
