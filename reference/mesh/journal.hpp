/// \file
/// The journal: the single undo mechanism of revmesh.
///
/// Each primitive mutator of Mesh appends one Record saying what it overwrote. Undoing a
/// record restores exactly that. Records are compact (a kind, a flag, an id and an offset
/// into a shared payload of doubles) because a long run journals every deformation step.
///
/// Transaction is the scope an operation opens: it remembers the journal length at its
/// start, and unless commit() is called its destructor undoes everything after it.
/// Transactions nest: an inner rollback undoes only the inner part, and an inner commit
/// can still be undone by the outer scope.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "reference/mesh/types.hpp"

namespace revmesh {

/// What a journal record undoes: one primitive mutation of Mesh.
enum class RecordKind : std::uint8_t {
  add_element,     ///< id = new element; flag = appended (else popped from the free list)
  remove_element,  ///< id = element; payload = its D+1 vertex ids
  add_vertex,      ///< id = new vertex; flag = appended
  revive_vertex,   ///< id = vertex taken out of the free list; payload = its index there
  remove_vertex,   ///< id = vertex; payload = world then material position
  set_world,       ///< id = vertex; payload = previous world position
  set_material,    ///< id = vertex; payload = previous material position
};

/// One journal record: what one primitive mutator overwrote (see RecordKind).
struct Record {
  RecordKind kind;        ///< which mutation
  bool appended;          ///< the new slot was appended (else taken from the free list)
  std::int32_t id;        ///< the vertex or element id it concerns
  std::uint32_t payload;  ///< offset into Journal::payload
};

/// The undo log of one Mesh: records, oldest first, and their shared payload of doubles.
/// Only Mesh writes it (its primitive mutators push, Mesh::undo_to() pops); everyone else
/// reads it, through Mesh::journal().
template <int D>
class Journal {
 public:
  std::size_t size() const { return records_.size(); }  ///< Number of records.
  bool empty() const { return records_.empty(); }       ///< True iff there are no records.
  /// Record i (0 = oldest; i < size()).
  const Record& operator[](std::size_t i) const { return records_[i]; }
  /// The payload of record r (ids stored as doubles, or positions), as many doubles as its
  /// kind says.
  const double* payload(const Record& r) const { return payload_.data() + r.payload; }

  /// Appends a record without payload.
  void push(RecordKind kind, std::int32_t id, bool appended = false) {
    records_.push_back({kind, appended, id, static_cast<std::uint32_t>(payload_.size())});
  }
  /// Appends a record with the n doubles at data as its payload.
  void push(RecordKind kind, std::int32_t id, const double* data, int n) {
    push(kind, id);
    payload_.insert(payload_.end(), data, data + n);
  }
  /// Drops the newest record and its payload (size() > 0).
  void pop() {
    payload_.resize(records_.back().payload);
    records_.pop_back();
  }
  /// Drops every record (keeping the room they took, for the next ones).
  void clear() {
    records_.clear();
    payload_.clear();
  }
  /// Drops every record and gives their room back.
  void release() {
    records_ = {};
    payload_ = {};
  }

 private:
  std::vector<Record> records_;
  std::vector<double> payload_;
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
