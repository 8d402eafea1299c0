// Property-based tests (RapidCheck): the proof that the invariants hold.
//
// Each property states one clause of the invariants I1-I5 (docs/oracle.md) over random meshes,
// deformations and settings (generators.hpp). The default test run executes them with a fixed seed
// (RC_PARAMS set by CTest); `scripts/test.sh --fuzz` runs the long campaign.
#include <gmpxx.h>
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fuzz/generators.hpp"
#include "invariants/checker.hpp"
#include "reference/io/io.hpp"
#include "reference/mesh/footprint.hpp"
#include "reference/remesh/remesher.hpp"
#include "reference/replay/replay.hpp"
#include "reference/replay/trace.hpp"
#include "reference/run/run.hpp"

using namespace revmesh;
using namespace revmesh::fuzz;

namespace {

// Every certificate of the checker is audited in every property: a certified verdict that
// the full computation contradicts throws (invariants/checker.hpp).
const bool audit_certificates = (set_certificate_audit(true), true);

// The checker's verdict on the mesh with world validity ignored (the deformation may
// have inverted elements; operations must only not make things worse).
template <int D>
bool material_and_manifold_ok(const Mesh<D>& m, std::string& why, bool material = true) {
  const CheckReport r = check_mesh(m);
  for (const auto& v : r.violations) {
    if (v.invariant == Invariant::I2_world || v.kind == "star_not_injective_world") continue;
    if (!material &&
        (v.invariant == Invariant::I1_material || v.kind == "star_not_injective_material"))
      continue;
    why = v.message;
    return false;
  }
  return true;
}

template <int D>
int count_world_nonpositive(const Mesh<D>& m) {
  int n = 0;
  for (EId e = 0; e < m.element_slots(); ++e)
    if (m.element_alive(e) && pred::orient<D>(m.corners(Space::world, e).data()) <= 0) ++n;
  return n;
}

// Operation kinds: 0 flip (2D) / edge removal (3D), 1 contraction (interior or boundary),
// 2 insertion, 3 smoothing, 4 boundary smoothing; 3D only: 5 2-3 flip, 6 face removal (the
// better of a 2-3 flip and a multi-face removal), 7 2-2 flip, 8 edge split.

// Operation `kind` at a random element of `pool` and a random vertex / edge / face of it.
template <int D>
Reason operation_at(Remesher<D>& r, const Mesh<D>& m, int kind, const std::vector<EId>& pool) {
  const EId e = pool[pick<std::size_t>(0, pool.size())];
  const auto s = m.element(e);
  int i = pick(0, D + 1);
  int j = (i + 1 + pick(0, D)) % (D + 1);
  if (kind == 3 || kind == 4)  // (boundary) smoothing: prefer an interior / boundary vertex
    for (int k = 0; k <= D; ++k)
      if (m.is_boundary_vertex(s[(i + k) % (D + 1)]) == (kind == 4)) {
        i = (i + k) % (D + 1);
        break;
      }
  if (kind == 7)  // a boundary edge of e, if it has one
    for (int a = 0; a <= D; ++a)
      for (int b = a + 1; b <= D; ++b)
        if (m.is_boundary_vertex(s[a]) && m.is_boundary_vertex(s[b])) i = a, j = b;
  switch (kind) {
    case 0:
      if constexpr (D == 2)
        return r.flip_edge(s[i], s[j]);
      else
        return r.remove_edge(s[i], s[j]);
    case 1:
      return r.contract_edge(s[i], s[j]);
    case 2:
      return r.insert_vertex(e);
    case 3:
      return r.smooth_vertex(s[i]);
    case 4:
      return r.smooth_boundary_vertex(s[i]);
    default:
      if constexpr (D == 3) {
        const Facet<3> f = m.facet(e, i);
        if (kind == 5) return r.flip23(f[0], f[1], f[2]);
        if (kind == 6) return r.remove_face(f[0], f[1], f[2]);
        if (kind == 7) return r.flip22(s[i], s[j]);
        return r.split_edge(s[i], s[j]);
      }
      return Reason::ok;
  }
}

// One random operation at a random place; returns its reason and sets `kind`.
//
// The kind is drawn by weight, more often for the kinds that are refused most (the 2-3 and
// 2-2 flips, edge removal, the boundary kinds). Half of the time the operation is tried
// at up to 16 places until one is kept, so that even the rarest kind is kept often
// enough to be tested; each refusal on the way must leave the mesh bit-identical to
// `snapshot`. docs/testing.md has the resulting counts. Every pick is independent of
// RapidCheck's size (pick(), gen::weightedElement).
template <int D>
Reason random_operation(Remesher<D>& r, const Mesh<D>& m, int& kind, const Mesh<D>& snapshot) {
  if constexpr (D == 2)
    kind = *rc::gen::weightedElement<int>({{2, 0}, {2, 1}, {1, 2}, {1, 3}, {2, 4}});
  else
    kind = *rc::gen::weightedElement<int>(
        {{3, 0}, {2, 1}, {1, 2}, {1, 3}, {2, 4}, {4, 5}, {2, 6}, {3, 7}, {1, 8}});
  std::vector<EId> alive;
  for (EId e = 0; e < m.element_slots(); ++e)
    if (m.element_alive(e)) alive.push_back(e);
  // The place: for the boundary kinds an element on the boundary. A third of the time
  // any element, a third the worst one (where the passes act first), a third one of the
  // eight worst (where they act next).
  const bool boundary_kind = kind == 4 || kind == 7;
  std::vector<EId> pool;
  for (EId f : alive) {
    bool on_boundary = false;
    for (VId v : m.element(f)) on_boundary = on_boundary || m.is_boundary_vertex(v);
    if (!boundary_kind || on_boundary) pool.push_back(f);
  }
  if (pool.empty()) pool = alive;
  const int where = pick(0, 3);
  if (where > 0) {
    std::vector<std::pair<double, EId>> ranked;
    for (EId f : pool) ranked.push_back({r.measure().goodness(m, f), f});
    const std::size_t keep = std::min<std::size_t>(where == 1 ? 1 : 8, ranked.size());
    std::partial_sort(ranked.begin(), ranked.begin() + keep, ranked.end());
    pool.clear();
    for (std::size_t k = 0; k < keep; ++k) pool.push_back(ranked[k].second);
  }
  const int tries = *rc::gen::element(1, 16);
  Reason why = Reason::ok;
  for (int t = 0; t < tries; ++t) {
    why = operation_at(r, m, kind, pool);
    if (why == Reason::ok) break;
    RC_ASSERT(m.first_difference(snapshot) == std::string());
  }
  return why;
}

const char* kind_name(int dim, int k) {
  static const char* names[] = {
      "flip",   "contraction",  "insertion", "smoothing", "boundary_smoothing",
      "flip23", "face_removal", "flip22",    "edge_split"};
  return dim == 3 && k == 0 ? "edge_removal" : names[k];
}

// The trace of what a Remesher keeps, written as the run driver writes it
// (reference/run/run.cpp): one line per piece of every kept operation, and a deform line
// for each world motion.
template <int D>
struct TraceRecorder {
  Mesh<D>& m;
  std::string text;
  typename Remesher<D>::Observer observer() {
    return {[this](const char* op, std::size_t begin) {
              return trace_line<D>(op, footprint_since(m, begin), m);
            },
            [this](const std::vector<std::string>& pieces) {
              for (const auto& line : pieces) text += line + "\n";
            }};
  }
  void deform_since(std::size_t begin) {
    if (m.mark() > begin) text += trace_line<D>("deform", footprint_since(m, begin), m) + "\n";
  }
};

// "" if a and b have the same alive vertices at the same positions (bit for bit) and the
// same elements (as vertex arrays), else the first difference. Replay may number element
// slots differently; vertex ids are the trace's.
template <int D>
std::string same_vertices_and_elements(const Mesh<D>& a, const Mesh<D>& b) {
  for (VId v = 0; v < std::max(a.vertex_slots(), b.vertex_slots()); ++v) {
    if (a.vertex_alive(v) != b.vertex_alive(v)) return "vertex " + std::to_string(v) + " alive";
    if (a.vertex_alive(v) &&
        (std::memcmp(a.world(v).data(), b.world(v).data(), sizeof(Point<D>)) ||
         std::memcmp(a.material(v).data(), b.material(v).data(), sizeof(Point<D>))))
      return "vertex " + std::to_string(v) + " position";
  }
  auto elements = [](const Mesh<D>& m) {
    std::vector<Simplex<D>> out;
    for (EId e = 0; e < m.element_slots(); ++e)
      if (m.element_alive(e)) out.push_back(m.element(e));
    std::sort(out.begin(), out.end());
    return out;
  };
  return elements(a) == elements(b) ? "" : "elements";
}

// A property run's own trace replays (the oracle, which shares no code with the
// remesher's operations): forward from the start to the mesh the run ended with, every
// line valid, and backward to the start bit for bit.
template <int D>
void trace_replays(const Mesh<D>& start, const std::string& trace, const Mesh<D>& end) {
  for (bool reverse : {false, true}) {
    Mesh<D> m = start;
    std::istringstream in(trace);
    ReplayOptions opt;
    opt.reverse = reverse;
    const ReplayReport r = replay<D>(m, in, opt);
    if (r.failure()) {
      RC_LOG() << medit_text(start) << "\n" << trace;
      const ReplayLine& f = *r.failure();
      RC_FAIL("replay of the run's trace, line " + std::to_string(f.line) + " (" + f.op +
              "): " + f.invariant + " " + f.kind + ": " + f.message);
    }
    if (reverse) {
      RC_ASSERT(r.restored);
      RC_ASSERT(m.first_difference(start) == std::string());
    } else {
      RC_ASSERT(same_vertices_and_elements(m, end) == std::string());
    }
  }
}

template <int D>
Measure<D> random_measure() {
  MeasureConfig c;
  if (D == 3 && *rc::gen::arbitrary<bool>()) c.metric = Metric::dirichlet;
  return Measure<D>(c);
}

template <int D>
double random_threshold(const Measure<D>& q) {
  return q.is_energy() ? *rc::gen::element(8.0, 20.0, 45.0) : *rc::gen::element(0.3, 0.5, 0.8, 1.0);
}

}  // namespace

// Every single operation, applied anywhere its precondition allows, keeps I1–I4 (the
// checker in full mode runs inside attempt()), and its undo restores the snapshot.
template <int D>
void keep_invariants_and_undo() {
  // Two cases in five on a generated mesh of up to about 10 cells a side.
  Mesh<D> m = random_mesh<D>(5, D == 2 ? 256 : 1024, 2);
  RC_ASSERT(check_mesh(m).ok());
  random_world_motion(m, *rc::gen::element(0.0, 0.2, 0.5));
  m.clear_journal();
  const Mesh<D> snapshot = m;
  const int inverted_before = count_world_nonpositive(m);
  RemeshConfig cfg;
  cfg.verify = VerifyMode::full;
  // Without the control mesh only world space guards an operation, so the topological
  // preconditions (link conditions) are all that keeps a folded world mesh manifold.
  cfg.control_mesh = *rc::gen::arbitrary<bool>();
  const Measure<D> q = random_measure<D>();
  cfg.threshold = random_threshold(q);
  TraceRecorder<D> trace{m, {}};
  Remesher<D> r(m, q, cfg, trace.observer());
  int kind = 0;
  Reason why = Reason::ok;
  try {
    why = random_operation(r, m, kind, snapshot);
  } catch (const InvariantViolation& v) {
    RC_LOG() << medit_text(snapshot);
    RC_FAIL(std::string(kind_name(D, kind)) + ": " + v.what());
  }
  // A kept contraction of a boundary vertex is tagged apart: it is the rarer variant.
  const bool boundary_kept = r.stats().of(Op::boundary_contraction).applied > 0;
  RC_TAG(D, boundary_kept ? "boundary_contraction" : kind_name(D, kind), reason_name(why));
  std::string problem;
  if (!material_and_manifold_ok(m, problem, cfg.control_mesh)) {
    RC_LOG() << medit_text(snapshot);
    RC_FAIL(std::string(kind_name(D, kind)) + " left: " + problem);
  }
  RC_ASSERT(count_world_nonpositive(m) <= inverted_before);
  RC_ASSERT(total_measure(m, Space::material) == total_measure(snapshot, Space::material));
  if (why != Reason::ok) RC_ASSERT(m.first_difference(snapshot) == std::string());
  // With the control mesh every kept piece is valid in material space too, as replay
  // requires (without it, material elements may invert: not a valid trace).
  if (cfg.control_mesh) trace_replays(snapshot, trace.text, m);
  m.undo_to(0);
  RC_ASSERT(m.first_difference(snapshot) == std::string());
}

// Every single operation, applied anywhere its precondition allows, keeps I1–I4 (the
// checker in full mode runs inside attempt()), and its undo restores the snapshot.
RC_GTEST_PROP(Operations, KeepInvariantsAndUndoToSnapshot, ()) {
  if (*rc::gen::arbitrary<bool>())
    keep_invariants_and_undo<3>();
  else
    keep_invariants_and_undo<2>();
}

template <int D>
void full_undo_restores_the_input() {
  Mesh<D> m = random_mesh<D>(D == 2 ? 4 : 3, D == 2 ? 128 : 64);
  const Mesh<D> input = m;
  RemeshConfig cfg;
  cfg.verify = *rc::gen::element(VerifyMode::off, VerifyMode::local);
  const Measure<D> q = random_measure<D>();
  cfg.threshold =
      q.is_energy() ? *rc::gen::element(8.0, 20.0, 45.0) : *rc::gen::element(0.2, 0.5, 0.7);
  cfg.iterations = pick(1, 4);
  cfg.check_rejection_memory = true;  // every remembered rejection is tried again
  TraceRecorder<D> trace{m, {}};
  Remesher<D> r(m, q, cfg, trace.observer());
  const int steps = pick(1, 6);
  for (int k = 0; k < steps; ++k) {
    const std::size_t motion = m.mark();
    random_world_motion(m, *rc::gen::element(0.1, 0.3, 0.6));
    trace.deform_since(motion);
    try {
      r.remesh_step();
    } catch (const InvariantViolation& v) {
      RC_LOG() << medit_text(input);
      RC_FAIL(std::string("step ") + std::to_string(k) + ": " + v.what());
    }
    std::string problem;
    RC_ASSERT(material_and_manifold_ok(m, problem));
    RC_ASSERT(total_measure(m, Space::material) == total_measure(input, Space::material));
  }
  RC_TAG(D, steps, r.stats().applied() > 0 ? "operations kept" : "nothing kept");
  trace_replays(input, trace.text, m);
  m.undo_to(0);
  const std::string diff = m.first_difference(input);
  if (!diff.empty()) RC_LOG() << medit_text(input);
  RC_ASSERT(diff == std::string());
}

// A whole run — random mesh, a sequence of random deformations, remeshing after each —
// followed by a full undo restores connectivity, ids and both spaces bit-for-bit (I5).
RC_GTEST_PROP(Runs, FullUndoRestoresTheInput, ()) {
  if (*rc::gen::arbitrary<bool>())
    full_undo_restores_the_input<3>();
  else
    full_undo_restores_the_input<2>();
}

template <int D>
void improve_their_region() {
  Mesh<D> m = random_mesh<D>(D == 2 ? 4 : 3, D == 2 ? 128 : 64);
  random_world_motion(m, *rc::gen::element(0.2, 0.5));
  m.clear_journal();
  const Measure<D> q = random_measure<D>();
  RemeshConfig cfg;
  cfg.verify = VerifyMode::off;
  cfg.threshold = q.is_energy() ? *rc::gen::element(8.0, 20.0) : *rc::gen::element(0.5, 0.8);
  cfg.check_rejection_memory = true;
  int checked = 0;
  // Each kept top-level operation reaches commit() as its pieces; the first piece's
  // journal mark (passed through its text) is where the operation began.
  typename Remesher<D>::Observer each_operation;
  each_operation.describe = [](const char*, std::size_t begin) { return std::to_string(begin); };
  each_operation.commit = [&](const std::vector<std::string>& pieces) {
    const Footprint<D> fp = footprint_since(m, std::stoul(pieces.front()));
    double before = std::numeric_limits<double>::infinity(), after = before;
    auto value = [&](const Simplex<D>& s, bool old) {
      const double* w[D + 1];
      const double* mat[D + 1];
      for (int i = 0; i <= D; ++i) {
        w[i] = (old ? fp.position_before(m, Space::world, s[i]) : m.world(s[i])).data();
        mat[i] = (old ? fp.position_before(m, Space::material, s[i]) : m.material(s[i])).data();
      }
      return q.goodness_of(q.value_of(w, mat));
    };
    std::vector<Simplex<D>> region_after = fp.added;
    for (VId v : fp.moved)
      for (EId e : m.incident(v)) region_after.push_back(m.element(e));
    for (const auto& s : fp.removed) before = std::min(before, value(s, true));
    for (const auto& s : region_after) {
      const double* mat[D + 1];
      for (int i = 0; i <= D; ++i) mat[i] = m.material(s[i]).data();
      RC_ASSERT(pred::orient<D>(mat) > 0);
      after = std::min(after, value(s, false));
      if (std::find(fp.added.begin(), fp.added.end(), s) == fp.added.end())
        before = std::min(before, value(s, true));
    }
    RC_ASSERT(after > before);
    ++checked;
  };
  Remesher<D> r(m, q, cfg, each_operation);
  r.remesh_step();
  RC_TAG(D, checked > 0 ? "operations kept" : "nothing kept");
}

// The remesher never makes the worst world goodness of the touched region worse, and
// never creates an element that is not positive in material space: re-derived here from
// each operation's footprint, independently of the acceptance code.
RC_GTEST_PROP(Operations, ImproveTheirRegionAndKeepMaterialPositive, ()) {
  if (*rc::gen::arbitrary<bool>())
    improve_their_region<3>();
  else
    improve_their_region<2>();
}

// The checker against mutated meshes: each mutation is reported as the right violation.
RC_GTEST_PROP(Checker, ReportsEachMutation, ()) {
  const bool three_d = *rc::gen::arbitrary<bool>();
  auto run = [&](auto m) {
    using M = decltype(m);
    constexpr int D = M::kDim;
    RC_ASSERT(check_mesh(m).ok());
    std::vector<EId> alive;
    for (EId e = 0; e < m.element_slots(); ++e) alive.push_back(e);
    const EId e = alive[pick<std::size_t>(0, alive.size())];
    const int mutation = pick(0, 4);
    static const char* names[] = {"flip one element", "duplicate one element",
                                  "move a vertex beyond the mesh", "glue at a ridge"};
    RC_TAG(D, names[mutation]);
    const Simplex<D> s = m.element(e);
    CheckReport r;
    if (mutation == 0) {  // flip one element's orientation
      Simplex<D> t = s;
      std::swap(t[0], t[1]);
      m.remove_element(e);
      m.add_element(t);
      r = check_mesh(m);
      RC_ASSERT(r.has("inverted_world"));
      RC_ASSERT(r.has("inverted_material"));
    } else if (mutation == 1) {  // duplicate one element
      m.add_element(s);
      r = check_mesh(m);
      RC_ASSERT(r.has("facet_in_" + std::to_string(2 + 1) + "_elements") ||
                r.has("facet_orientation") || r.has("star_not_injective_world"));
      RC_ASSERT(!r.ok());
    } else if (mutation == 2) {  // move an interior vertex far across its link (world only)
      std::vector<VId> interior;
      for (VId w = 0; w < m.vertex_slots(); ++w)
        if (!m.is_boundary_vertex(w)) interior.push_back(w);
      RC_PRE(!interior.empty());
      const VId v = interior[pick<std::size_t>(0, interior.size())];
      // Beyond the whole mesh: its link no longer winds around it.
      double extent = 0;
      for (VId w = 0; w < m.vertex_slots(); ++w) extent = std::max(extent, std::abs(m.world(w)[0]));
      Point<D> p = m.world(v);
      p[0] += 10 * extent + 10;
      m.set_world(v, p);
      r = check_mesh(m);
      RC_ASSERT(r.has(Invariant::I2_world) || r.has("star_not_injective_world"));
      RC_ASSERT(!r.has(Invariant::I1_material));
    } else {  // glue a separate element onto one ridge of e (an edge in 3D, a vertex in 2D)
      Point<D> far;
      far.fill(500.0);
      std::vector<VId> fresh;
      for (int k = 0; k < 2; ++k) {
        Point<D> p = far;
        p[k] += 1.0;
        fresh.push_back(m.add_vertex(p, p));
      }
      Simplex<D> g;
      if constexpr (D == 2) {
        g = {s[0], fresh[0], fresh[1]};
      } else {
        Point<D> p = far;
        p[2] += 1.0;
        fresh.push_back(m.add_vertex(p, p));
        g = {s[0], s[1], fresh[0], fresh[1]};
      }
      const auto c = [&] {
        std::array<const double*, D + 1> pts;
        for (int i = 0; i <= D; ++i) pts[i] = m.world(g[i]).data();
        return pts;
      }();
      if (pred::orient<D>(c.data()) < 0) std::swap(g[D - 1], g[D]);
      m.add_element(g);
      r = check_mesh(m);
      RC_ASSERT(r.has("star_not_connected") || r.has("boundary_not_closed"));
    }
  };
  if (three_d)
    run(random_mesh<3>(2, 64));
  else
    run(random_mesh<2>(4, 128));
}

// Determinism: the same input, flags and seed give byte-identical outputs.
RC_GTEST_PROP(Runs, SameSeedSameBytes, ()) {
  RunOptions o;
  o.mesh = "builtin:rect";
  o.deform = *rc::gen::element<std::string>("stretch", "compress", "bend");
  o.amount = o.deform == "stretch" ? 1.4 : o.deform == "compress" ? 0.7 : 45.0;
  o.steps = pick(2, 12);
  o.move = *rc::gen::element<std::string>("all", "boundary");
  o.threshold = *rc::gen::element(0.4, 0.6);
  o.frames = "none";
  o.quiet = true;
  std::string bytes[2];
  for (int k = 0; k < 2; ++k) {
    // Per process: a campaign and the default run may share the build directory.
    const auto dir = std::filesystem::path(REVMESH_BINARY_DIR) / "fuzz_det" /
                     std::to_string(::getpid()) / std::to_string(k);
    std::filesystem::remove_all(dir);
    o.out = dir.string();
    o.trace = (dir / "trace.jsonl").string();
    const int code = run_driver(o).exit_code;
    RC_ASSERT(code == 0 || code == 4);  // 4: a step ended with inverted elements
    for (const char* f : {"final.vtu", "trace.jsonl"}) {
      std::ifstream in(dir / f, std::ios::binary);
      std::stringstream ss;
      ss << in.rdbuf();
      bytes[k] += ss.str();
    }
  }
  RC_ASSERT(bytes[0] == bytes[1]);
  RC_TAG(o.deform, o.move);
}

// Revert to any step: --undo-to K ends with the mesh of the end of step K, written
// byte-identical to the frame of step K, for random runs and random K (0: the input).
RC_GTEST_PROP(Runs, UndoToStepKGivesTheFrameOfStepK, ()) {
  RunOptions o;
  const bool three = *rc::gen::arbitrary<bool>();
  o.mesh = three ? "builtin:bar" : "builtin:rect";
  o.deform = three ? *rc::gen::element<std::string>("twist", "stretch", "bend")
                   : *rc::gen::element<std::string>("stretch", "compress", "bend");
  o.amount = o.deform == "stretch"    ? 1.5
             : o.deform == "compress" ? 0.7
             : o.deform == "twist"    ? 180.0
                                      : 60.0;
  o.steps = pick(1, 16);
  o.undo_to = pick(0, o.steps + 1);
  o.move = *rc::gen::element<std::string>("all", "boundary");
  o.threshold = three ? *rc::gen::element(20.0, 45.0) : *rc::gen::element(0.4, 0.6);
  o.frames = "all";
  o.quiet = true;
  const auto dir =
      std::filesystem::path(REVMESH_BINARY_DIR) / "fuzz_undo_to" / std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  o.out = dir.string();
  const int code = run_driver(o).exit_code;
  RC_ASSERT(code == 0 || code == 4);
  auto bytes = [](const std::filesystem::path& f) {
    std::ifstream in(f, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  char frame[64];
  std::snprintf(frame, sizeof frame, "frames/step_%05d.vtu", *o.undo_to);
  const std::string restored = bytes(dir / "restored.vtu");
  RC_ASSERT(!restored.empty());
  RC_ASSERT(restored == bytes(dir / frame));
  RC_TAG(three ? 3 : 2, *o.undo_to == 0         ? "K = 0"
                        : *o.undo_to == o.steps ? "K = steps"
                                                : "0 < K < steps");
}

// ---- predicates ---------------------------------------------------------------------

namespace {
// Independent exact evaluation: the determinant of the difference vectors in GMP
// rationals (doubles convert exactly), expanded by the Leibniz formula.
template <int N>
int rational_det_sign(const std::array<std::array<double, N>, N + 1>& p) {
  std::array<std::array<mpq_class, N>, N> a;
  for (int i = 0; i < N; ++i)
    for (int k = 0; k < N; ++k) a[i][k] = mpq_class(p[i + 1][k]) - mpq_class(p[0][k]);
  std::array<int, N> perm;
  for (int i = 0; i < N; ++i) perm[i] = i;
  mpq_class det = 0;
  do {
    int inversions = 0;
    for (int i = 0; i < N; ++i)
      for (int j = i + 1; j < N; ++j) inversions += perm[i] > perm[j];
    mpq_class term = inversions % 2 ? -1 : 1;
    for (int i = 0; i < N; ++i) term *= a[i][perm[i]];
    det += term;
  } while (std::next_permutation(perm.begin(), perm.end()));
  return sgn(det);
}

// A random point: on a coarse integer grid (exact degeneracies are common), a tiny
// perturbation of one base point, or of huge / small magnitude.
template <int N>
std::array<double, N> adversarial_point(int style, const std::array<double, N>& base) {
  std::array<double, N> p;
  for (int k = 0; k < N; ++k) {
    switch (style) {
      case 0:
        p[k] = pick(-3, 4);
        break;
      case 1:
        p[k] = base[k] + std::ldexp(static_cast<double>(pick(-4, 5)), -52);
        break;
      case 2:
        p[k] = std::ldexp(pick(-1000, 1001) / 7.0, *rc::gen::element(-200, 0, 200));
        break;
      default:
        p[k] = pick(-1000000, 1000001) / 1048576.0;
        break;
    }
  }
  return p;
}

template <int N>
void check_orientation_against_rationals() {
  const int style = pick(0, 4);
  std::array<double, N> base;
  for (int k = 0; k < N; ++k) base[k] = pick(-8, 9) * 0.125 + 0.5;
  std::array<std::array<double, N>, N + 1> p;
  for (auto& q : p) q = adversarial_point<N>(style, base);
  // Tiny perturbations only matter near a degenerate configuration: put the last point
  // on the line / plane through the others, then perturb it.
  if (style == 1 && *rc::gen::arbitrary<bool>()) {
    for (int k = 0; k < N; ++k) p[N][k] = 2 * p[1][k] - p[0][k];
    p[N][0] += std::ldexp(static_cast<double>(pick(-2, 3)), -52);
  }
  const double* ptr[N + 1];
  for (int i = 0; i <= N; ++i) ptr[i] = p[i].data();
  const int exact = rational_det_sign<N>(p);
  RC_ASSERT(pred::orient<N>(ptr) == exact);
  // An odd permutation (swap of the first two points) flips the sign.
  std::swap(ptr[0], ptr[1]);
  RC_ASSERT(pred::orient<N>(ptr) == -exact);
  RC_TAG(exact == 0 ? "degenerate" : "generic");
}
}  // namespace

RC_GTEST_PROP(Predicates, Orient2dAgreesWithRationalsAndIsAntisymmetric, ()) {
  check_orientation_against_rationals<2>();
}

RC_GTEST_PROP(Predicates, Orient3dAgreesWithRationalsAndIsAntisymmetric, ()) {
  check_orientation_against_rationals<3>();
}
