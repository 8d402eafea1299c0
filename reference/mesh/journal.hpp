// The journal: the single undo mechanism of revmesh.
//
// Each primitive mutator of Mesh appends one Record saying what it overwrote. Undoing a
// record restores exactly that. Records are compact (a kind, a flag, an id and an offset
// into a shared payload of doubles) because a long run journals every deformation step.
//
// Transaction is the scope an operation opens: it remembers the journal length at its
// start, and unless commit() is called its destructor undoes everything after it.
// Transactions nest: an inner rollback undoes only the inner part, and an inner commit
// can still be undone by the outer scope.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "reference/mesh/types.hpp"

namespace revmesh {

enum class RecordKind : std::uint8_t {
  add_element,     // id = new element; flag = appended (else popped from the free list)
  remove_element,  // id = element; payload = its D+1 vertex ids
  add_vertex,      // id = new vertex; flag = appended
  revive_vertex,   // id = vertex taken out of the free list; payload = its index there
  remove_vertex,   // id = vertex; payload = world then material position
  set_world,       // id = vertex; payload = previous world position
  set_material,    // id = vertex; payload = previous material position
};

struct Record {
  RecordKind kind;
  bool appended;
  std::int32_t id;
  std::uint32_t payload;  // offset into Journal::payload
};

template <int D>
class Journal {
 public:
  std::size_t size() const { return records_.size(); }
  bool empty() const { return records_.empty(); }
  const Record& operator[](std::size_t i) const { return records_[i]; }
  const double* payload(const Record& r) const { return payload_.data() + r.payload; }

  void push(RecordKind kind, std::int32_t id, bool appended = false) {
    records_.push_back({kind, appended, id, static_cast<std::uint32_t>(payload_.size())});
  }
  void push(RecordKind kind, std::int32_t id, const double* data, int n) {
    push(kind, id);
    payload_.insert(payload_.end(), data, data + n);
  }
  void pop() {
    payload_.resize(records_.back().payload);
    records_.pop_back();
  }
  void clear() {
    records_.clear();
    payload_.clear();
  }

 private:
  std::vector<Record> records_;
  std::vector<double> payload_;
};

// RAII scope of one operation. See the file comment.
template <class MeshT>
class Transaction {
 public:
  explicit Transaction(MeshT& mesh) : mesh_(mesh), mark_(mesh.mark()) {}
  ~Transaction() {
    if (!done_) mesh_.undo_to(mark_);
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;

  void commit() { done_ = true; }
  void rollback() {
    mesh_.undo_to(mark_);
    done_ = true;
  }
  std::size_t start() const { return mark_; }

 private:
  MeshT& mesh_;
  std::size_t mark_;
  bool done_ = false;
};

}  // namespace revmesh
