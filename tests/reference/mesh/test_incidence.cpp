// Incidence: the vertices' sorted element lists in one pool. Random inserts and erases
// against a plain model, equality by contents only, copies, and the pool's garbage kept
// bounded by compaction.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <vector>

#include "reference/mesh/incidence.hpp"

using namespace revmesh;

namespace {
bool same_as(const Incidence& inc, const std::vector<std::set<EId>>& model) {
  if (inc.size() != model.size()) return false;
  for (std::size_t v = 0; v < model.size(); ++v)
    if (!std::ranges::equal(inc[static_cast<VId>(v)], model[v])) return false;
  return true;
}
}  // namespace

// Every list stays sorted and equal to the model's set through inserts, erases (repeats
// included), releases, new and dropped slots; copies are equal and independent.
TEST(Incidence, FollowsAModelThroughRandomChanges) {
  std::mt19937_64 rng(20261217);
  Incidence inc;
  std::vector<std::set<EId>> model;
  std::vector<std::int32_t> count(50, 0);
  inc.build(count);
  model.resize(50);
  for (int step = 0; step < 200000; ++step) {
    const auto n = static_cast<VId>(model.size());
    const VId v = static_cast<VId>(rng() % n);
    const EId e = static_cast<EId>(rng() % 400);
    const int kind = static_cast<int>(rng() % 100);
    if (kind < 55) {
      inc.insert(v, e);
      model[v].insert(e);
    } else if (kind < 97) {
      inc.erase(v, e);
      model[v].erase(e);
    } else if (kind == 97) {
      for (EId x : model[v]) inc.erase(v, x);
      model[v].clear();
      inc.release(v);
    } else if (kind == 98) {
      inc.push_slot();
      model.emplace_back();
    } else if (n > 1 && model.back().empty()) {
      inc.pop_slot();
      model.pop_back();
    }
    if (step % 997 == 0) {
      ASSERT_TRUE(same_as(inc, model)) << "step " << step;
      const Incidence copy = inc;
      ASSERT_TRUE(copy == inc);
      ASSERT_TRUE(same_as(copy, model));
    }
  }
  EXPECT_TRUE(same_as(inc, model));
}

// Equality compares contents, not where the lists lie: the same lists reached by
// different histories are equal, and one id more or less is not.
TEST(Incidence, EqualityIsByContents) {
  Incidence a, b;
  a.build({2, 2});
  a.append(0, 1);
  a.append(0, 5);
  a.append(1, 5);
  b.build({0, 0});
  for (EId e : {9, 5, 7, 1}) b.insert(0, e);  // b's list 0 moves and grows
  b.erase(0, 9);
  b.erase(0, 7);
  b.insert(1, 5);
  EXPECT_TRUE(a == b);
  b.insert(1, 6);
  EXPECT_FALSE(a == b);
  b.erase(1, 6);
  EXPECT_TRUE(a == b);
  b.push_slot();
  EXPECT_FALSE(a == b);
}

// Lists that keep outgrowing their room move to the end of the pool; the stretches they
// leave are compacted away, so the pool stays within an eighth of what the lists hold.
TEST(Incidence, CompactionKeepsThePoolNearItsLists) {
  const int n = 2000;
  Incidence inc;
  inc.build(std::vector<std::int32_t>(n, 0));
  for (EId e = 0; e < 200; ++e)
    for (VId v = 0; v < n; ++v) inc.insert(v, e);  // every list moves again and again
  std::size_t held = 0;
  for (VId v = 0; v < n; ++v) {
    ASSERT_EQ(inc[v].size(), 200u);
    ASSERT_EQ(inc[v].front(), 0);
    ASSERT_EQ(inc[v].back(), 199);
    held += inc[v].size();
  }
  EXPECT_LE(inc.pool_garbage(), std::max<std::size_t>(1023, inc.pool_used() / 8));
  // (Each list's own room is at most an eighth, or 4 ids, above what it holds.)
  EXPECT_LE(inc.pool_used(), held + held / 4 + 4 * n + 1024);
}

// The lists' offsets are 32-bit: a pool of 2^32 ids or more (a mesh of about a billion
// tets) is refused with an error before anything is allocated, where the offsets would
// otherwise wrap around and lists would overlap. The refused Incidence has no slots.
TEST(Incidence, RefusesAPoolBeyondItsOffsets) {
  constexpr std::int32_t kBig = std::numeric_limits<std::int32_t>::max();
  Incidence inc;
  inc.build({1, 2});
  EXPECT_THROW(inc.build({kBig, kBig, 2}), std::length_error);  // 2^32 ids
  EXPECT_EQ(inc.size(), 0u);
  inc.build({3});  // usable again
  EXPECT_EQ(inc.size(), 1u);
}
