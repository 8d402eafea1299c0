/// \file
/// The vertices' stars: for every vertex slot, the ids of the elements that contain it,
/// sorted by id (Mesh::incident()).
///
/// All the lists share one pool of ids. A list owns a stretch of it (its room); when it
/// outgrows that, it moves to the end of the pool with an eighth more room, and the
/// stretch it left is garbage until the pool is compacted, which happens in place once the
/// garbage is an eighth of the pool. Per vertex this costs 12 bytes beside the ids
/// themselves, where a std::vector per vertex cost its 24-byte header, its allocation's
/// header and the allocator's rounding: on a 144,000-tet bar about 0.6 MB at the peak of a
/// run. The pool is one malloc'd block grown with realloc: a large block lives in a
/// mapping of its own, which the kernel moves and grows without copying, and the room not
/// yet written is not resident.
///
/// Only the contents count: two Incidences are equal when every vertex has the same list,
/// wherever the lists lie in their pools (so undoing restores an identical mesh).
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>
#include <span>
#include <stdexcept>
#include <vector>

#include "reference/mesh/types.hpp"

namespace revmesh {

/// The sorted incidence lists of a mesh's vertex slots, in one pool. See the file comment.
/// Every span it hands out is valid until the next insert(), erase(), release() or
/// copy: any of them may move the pool. The pool holds at most 2^32 - 1 ids (its offsets
/// are 32-bit; about a billion tets): more throws std::length_error.
class Incidence {
 public:
  Incidence() = default;  ///< No vertex slots.
  /// A copy with the same lists, laid out compactly (each with room for just its ids).
  Incidence(const Incidence& o) { copy_from(o); }
  /// Takes o's pool; o is left with no slots.
  Incidence(Incidence&& o) noexcept { steal(o); }
  /// The same as the copy constructor, in place of what was here.
  Incidence& operator=(const Incidence& o) {
    if (this != &o) {
      free_pool();
      copy_from(o);
    }
    return *this;
  }
  /// The same as the move constructor, in place of what was here.
  Incidence& operator=(Incidence&& o) noexcept {
    if (this != &o) {
      free_pool();
      steal(o);
    }
    return *this;
  }
  ~Incidence() { free_pool(); }  ///< Frees the pool.

  /// Number of vertex slots.
  std::size_t size() const { return lists_.size(); }
  /// The list of vertex slot v (sorted by element id).
  std::span<const EId> operator[](VId v) const {
    const List& l = lists_[v];
    if (l.size == 0) return {};  // (the pool may not exist yet)
    return {pool_ + l.offset, l.size};
  }

  /// Room for n vertex slots without reallocating the per-slot table (grows it by an
  /// eighth, like the mesh's other per-vertex arrays).
  void make_room(std::size_t n) { detail::make_room(lists_, n); }
  /// A new last vertex slot with an empty list.
  void push_slot() { lists_.push_back({}); }
  /// Drops the last vertex slot (its list must be empty).
  void pop_slot() {
    release(static_cast<VId>(lists_.size() - 1));
    lists_.pop_back();
  }
  /// n vertex slots, slot v with room for exactly count[v] ids, all lists empty; whatever
  /// was there before is dropped. Fill them with append() in increasing element order.
  void build(const std::vector<std::int32_t>& count) {
    free_pool();
    std::size_t total = 0;
    for (std::int32_t c : count) total += static_cast<std::size_t>(c);
    reserve(total);  // first: it refuses a pool too large for the 32-bit offsets
    lists_.resize(count.size());
    std::size_t at = 0;
    for (std::size_t v = 0; v < count.size(); ++v) {
      lists_[v] = {static_cast<std::uint32_t>(at), 0, static_cast<std::uint32_t>(count[v])};
      at += static_cast<std::size_t>(count[v]);
    }
    used_ = at;
  }
  /// Appends e to v's list, which build() gave room for; e must exceed every id in it.
  void append(VId v, EId e) {
    List& l = lists_[v];
    pool_[l.offset + l.size++] = e;
  }
  /// The id e enters v's list (nothing happens if it is there).
  void insert(VId v, EId e) {
    std::span<const EId> list = (*this)[v];
    const auto at =
        static_cast<std::uint32_t>(std::lower_bound(list.begin(), list.end(), e) - list.begin());
    if (at < list.size() && list[at] == e) return;
    // A full list grows by a few entries, not by doubling: most lists are built to their
    // exact size, and one more element would double each of them.
    if (lists_[v].size == lists_[v].room)
      grow(v, lists_[v].size + std::max<std::uint32_t>(4, lists_[v].size / 8));
    List& l = lists_[v];
    EId* p = pool_ + l.offset;
    std::memmove(p + at + 1, p + at, (l.size - at) * sizeof(EId));
    p[at] = e;
    ++l.size;
  }
  /// The id e leaves v's list (nothing happens if it is not there).
  void erase(VId v, EId e) {
    List& l = lists_[v];
    EId* p = pool_ + l.offset;
    EId* it = std::lower_bound(p, p + l.size, e);
    if (it == p + l.size || *it != e) return;
    std::memmove(it, it + 1, static_cast<std::size_t>(p + l.size - it - 1) * sizeof(EId));
    --l.size;
    // A list that shrank to a quarter of its room gives the rest back (a contraction
    // grows the kept vertex's list, later operations shrink it again).
    if (l.room >= 32 && 4 * l.size <= l.room) {
      garbage_ += l.room - l.size;
      l.room = l.size;
      compact_if_worth_it();
    }
  }
  /// Gives back the room of v's list, which must be empty (a dead vertex holds none).
  void release(VId v) {
    List& l = lists_[v];
    garbage_ += l.room;
    l = {};
    compact_if_worth_it();
  }

  /// Ids of the pool handed out: every list's room, and the garbage.
  std::size_t pool_used() const { return used_; }
  /// Ids of pool_used() that no list owns (below an eighth of it, or under 1,024).
  std::size_t pool_garbage() const { return garbage_; }

  /// True iff both have the same slots and every slot the same list.
  bool operator==(const Incidence& o) const {
    if (lists_.size() != o.lists_.size()) return false;
    for (std::size_t v = 0; v < lists_.size(); ++v) {
      const auto a = (*this)[static_cast<VId>(v)], b = o[static_cast<VId>(v)];
      if (!std::equal(a.begin(), a.end(), b.begin(), b.end())) return false;
    }
    return true;
  }

 private:
  struct List {
    std::uint32_t offset = 0;  // where its room starts in the pool
    std::uint32_t size = 0;    // ids in it
    std::uint32_t room = 0;    // ids it may hold before it moves
  };

  // v's list moves to the end of the pool with room for `room` ids (unless it is the last
  // stretch of the pool already: then it just grows there).
  void grow(VId v, std::uint32_t room) {
    // Compacting first keeps the pool's garbage below an eighth of it; the list's offset
    // is read after, since compaction moves lists.
    compact_if_worth_it();
    List& l = lists_[v];
    if (l.room > 0 && l.offset + l.room == used_) {
      reserve(used_ + (room - l.room));
      used_ += room - l.room;
      l.room = room;
      return;
    }
    reserve(used_ + room);
    std::memcpy(pool_ + used_, pool_ + l.offset, l.size * sizeof(EId));
    garbage_ += l.room;
    l.offset = static_cast<std::uint32_t>(used_);
    l.room = room;
    used_ += room;
  }

  // The pool holds at least n ids. The realloc of a large block is a mremap: no copy,
  // and the new room is not resident until written.
  void reserve(std::size_t n) {
    if (n <= capacity_) return;
    // The lists' offsets are 32-bit (12 bytes per vertex, not 24): a pool beyond them
    // would wrap around silently. About a billion tets; refused before anything changes.
    if (n > static_cast<std::size_t>(kMaxIncidences))
      throw std::length_error("mesh too large: more than 2^32 - 1 vertex-element incidences");
    const std::size_t cap = std::max(n, capacity_ + capacity_ / 2 + 64);
    void* p = std::realloc(pool_, cap * sizeof(EId));
    if (p == nullptr) throw std::bad_alloc();
    pool_ = static_cast<EId*>(p);
    capacity_ = cap;
  }

  void compact_if_worth_it() {
    if (garbage_ >= 1024 && 8 * garbage_ > used_) compact();
  }

  // Slides every list down over the garbage, in the order they lie in the pool (so each
  // move goes to a lower address and overwrites nothing still to be moved), then gives
  // back the pool's tail beyond an eighth of room.
  void compact() {
    std::vector<VId> order;
    order.reserve(lists_.size());
    for (std::size_t v = 0; v < lists_.size(); ++v)
      if (lists_[v].room > 0) order.push_back(static_cast<VId>(v));
    std::sort(order.begin(), order.end(),
              [&](VId a, VId b) { return lists_[a].offset < lists_[b].offset; });
    std::size_t at = 0;
    for (VId v : order) {
      List& l = lists_[v];
      std::memmove(pool_ + at, pool_ + l.offset, l.size * sizeof(EId));
      l.offset = static_cast<std::uint32_t>(at);
      at += l.room;
    }
    used_ = at;
    garbage_ = 0;
    const std::size_t keep = used_ + used_ / 8 + 64;
    if (capacity_ > keep) {
      void* p = std::realloc(pool_, keep * sizeof(EId));
      if (p != nullptr) {  // (a failed shrink keeps the larger block: nothing is lost)
        pool_ = static_cast<EId*>(p);
        capacity_ = keep;
      }
    }
  }

  // A copy is compact: every list with room for exactly its ids, in slot order.
  void copy_from(const Incidence& o) {
    lists_.reserve(o.lists_.capacity());
    lists_.resize(o.lists_.size());
    std::size_t at = 0;
    for (std::size_t v = 0; v < o.lists_.size(); ++v) {
      lists_[v] = {static_cast<std::uint32_t>(at), o.lists_[v].size, o.lists_[v].size};
      at += o.lists_[v].size;
    }
    reserve(at);
    for (std::size_t v = 0; v < o.lists_.size(); ++v)
      if (o.lists_[v].size > 0)
        std::memcpy(pool_ + lists_[v].offset, o.pool_ + o.lists_[v].offset,
                    o.lists_[v].size * sizeof(EId));
    used_ = at;
  }
  void steal(Incidence& o) noexcept {
    lists_ = std::move(o.lists_);
    pool_ = o.pool_;
    used_ = o.used_;
    capacity_ = o.capacity_;
    garbage_ = o.garbage_;
    o.lists_.clear();
    o.pool_ = nullptr;
    o.used_ = o.capacity_ = o.garbage_ = 0;
  }
  void free_pool() {
    std::free(pool_);
    pool_ = nullptr;
    used_ = capacity_ = garbage_ = 0;
    lists_.clear();
  }

  std::vector<List> lists_;
  EId* pool_ = nullptr;
  std::size_t used_ = 0;      // ids of the pool handed out: lists' room and garbage
  std::size_t capacity_ = 0;  // ids the pool can hold
  std::size_t garbage_ = 0;   // ids of used_ that no list owns
};

}  // namespace revmesh
