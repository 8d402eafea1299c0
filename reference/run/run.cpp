#include "reference/run/run.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "invariants/checker.hpp"
#include "predicates/predicates.hpp"
#include "reference/generate/generate.hpp"
#include "reference/io/convert.hpp"
#include "reference/io/io.hpp"
#include "reference/io/io_common.hpp"  // AtomicFile: the trace, written as it grows
#include "reference/mesh/footprint.hpp"
#include "reference/remesh/remesher.hpp"
#include "reference/replay/trace.hpp"
#include "reference/run/deform.hpp"
#include "reference/run/exit_codes.hpp"

namespace revmesh {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// SIGINT / SIGTERM during a run: the signal's number, read after each step. The handler
// only records it (and restores the default, so that a second one stops at once).
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) {
  g_stop_signal = sig;
  std::signal(sig, SIG_DFL);
}
// The handlers, installed for the lifetime of one run.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    int_ = std::signal(SIGINT, on_stop_signal);
    term_ = std::signal(SIGTERM, on_stop_signal);
  }
  ~StopSignals() {
    std::signal(SIGINT, int_ == SIG_ERR ? SIG_DFL : int_);
    std::signal(SIGTERM, term_ == SIG_ERR ? SIG_DFL : term_);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  void (*int_)(int) = SIG_DFL;
  void (*term_)(int) = SIG_DFL;
};

std::string duration_text(double s) {
  char buf[32];
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%d min %02d s", static_cast<int>(s) / 60,
                  static_cast<int>(s) % 60);
  else
    std::snprintf(buf, sizeof buf, "%d h %02d min", static_cast<int>(s) / 3600,
                  static_cast<int>(s) / 60 % 60);
  return buf;
}

// Thrown for bad usage or input discovered after parsing (exit 2).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

nlohmann::ordered_json counter_json(const Counter& c) {
  nlohmann::ordered_json j;
  j["applied"] = c.applied;
  j["rejected"] = c.rejected;
  j["skipped"] = c.skipped;
  std::map<std::string, std::int64_t> reasons;  // by name, as every report orders them
  for (int r = 0; r < static_cast<int>(Reason::count); ++r)
    if (c.reasons[r]) reasons[reason_name(static_cast<Reason>(r))] = c.reasons[r];
  j["rejected_by_reason"] = reasons;
  return j;
}

std::string number(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return io::format_double(x);
}

// Why the input mesh is refused, in one line: its first kind of violation, and how many
// more kinds `revmesh check` would list.
std::string invalid_input(const std::string& mesh, const CheckReport& r) {
  const std::string all = r.summary();
  std::string line = all.substr(0, all.find('\n'));
  if (const std::size_t more = r.counts.size() - 1; more > 0)
    line += " (and " + std::to_string(more) + " more kind" + (more > 1 ? "s" : "") +
            " of violation: revmesh check " + mesh + ")";
  return mesh + ": input mesh is not valid: " + line;
}

template <int D>
class Driver {
 public:
  Driver(const RunOptions& o, io::RawMesh raw)
      : o_(o),
        input_(std::move(raw)),
        m_(to_mesh<D>(input_)),
        measure_(measure_config()),
        remesher_(m_, measure_, remesh_config(), tracer()),
        phi_(o.deform, amount(), m_) {
    // The deformation drives the boundary (and, with --move all, every vertex): a vertex
    // that remeshing moves in material space is where the deformation puts it.
    remesher_.set_driven_world([this](VId v, const Point<D>& material) {
      return phi_.of_vertex(v, material, deformation_time(time_));
    });
    if (!o_.undo) input_ = io::RawMesh{};  // only --undo compares with the input
  }

  RunOutcome run();
  RunOutcome run_steps(RunOutcome out, Clock::time_point t_start);

  // A run step by step, for programs (RunSession): no files, the whole journal kept.
  std::string begin_session();
  bool session_step(bool& injective);
  void session_undo_to(int k);
  int steps_done() const { return static_cast<int>(steps_done_); }
  std::size_t step_mark(int k) const { return step_marks_.at(k); }
  io::RawMesh frame() const { return frame_mesh(); }

 private:
  MeasureConfig measure_config() const {
    MeasureConfig c;
    c.metric = o_.metric == "dirichlet" ? Metric::dirichlet : Metric::quality;
    c.reference =
        o_.dirichlet_reference == "rest" ? DirichletReference::rest : DirichletReference::regular;
    c.harmonic = o_.tet_harmonic == "plain" ? TetHarmonic::plain : TetHarmonic::inverse_square;
    c.form = o_.dirichlet_form == "thesis" ? DirichletForm::thesis : DirichletForm::squared;
    return c;
  }
  RemeshConfig remesh_config() const {
    RemeshConfig c;
    c.threshold = *o_.threshold;
    c.iterations = o_.iterations;
    c.smoothing_ascent = o_.smoothing_ascent;
    c.closing_sweep = o_.closing_sweep;
    c.control_mesh = !o_.no_control_mesh;
    c.remember_rejections = !o_.retry_rejected;
    c.check_rejection_memory = o_.check_rejection_memory;
    c.verify = o_.verify == "off"    ? VerifyMode::off
               : o_.verify == "full" ? VerifyMode::full
                                     : VerifyMode::local;
    return c;
  }
  double amount() const { return *o_.amount; }
  // The deformation's own time at run time t: t, or with --there-and-back forward over
  // the first half of the run and back over the second (thesis 5.2.5).
  double deformation_time(double t) const {
    return o_.there_and_back ? (t <= 0.5 ? 2 * t : 2 - 2 * t) : t;
  }

  // Trace lines: one per piece of each kept operation (Remesher::Observer).
  typename Remesher<D>::Observer tracer() {
    if (o_.trace.empty()) return {};
    return {[this](const char* op, std::size_t begin) {
              return trace_line<D>(op, footprint_since(m_, begin), m_);
            },
            [this](const std::vector<std::string>& pieces) {
              for (const auto& line : pieces) trace(line);
            }};
  }
  void trace(const std::string& line) {
    trace_->buf += line;
    trace_->buf += '\n';
    trace_->maybe_drain();
  }
  // What one step (or piece of a step) came to.
  struct StepEnd {
    QualitySummary deformed, remeshed;  // after its deformation, after its remeshing
    bool injective = true;
    int pieces = 0;  // the pieces the step was done in (1: no recovery)
  };
  void deform_to(double t);
  QualitySummary evaluate(typename Remesher<D>::BadList* bad) const;
  bool advance(int k, double t, StepEnd& end);
  bool step_piece(int k, double t0, double t1, int split, StepEnd& end);
  bool check_step(int k, std::size_t remesh_begin, bool& injective);
  void stats_row(int k, const char* phase, const QualitySummary& st, std::int64_t applied,
                 std::int64_t rejected, double seconds, int substeps);
  io::RawMesh frame_mesh() const;
  void write_frame(int k);
  void write_outputs(const RunOutcome& out, double wall, const char* status);
  void write_summary(const RunOutcome& out, double wall, const char* status);
  bool frame_wanted(int k) const;
  void progress(int k, const QualitySummary& st, double elapsed) const;

  RunOptions o_;
  // The input as read: all that --undo needs to compare with (the mesh built from it is a
  // pure function of it), at a fraction of a mesh's memory. Released at once without --undo.
  io::RawMesh input_;
  Mesh<D> m_;
  Measure<D> measure_;
  Remesher<D> remesher_;
  Deformation<D> phi_;
  pred::ExactMeasure material_measure_;
  // The trace, written to its file as it grows (a temporary one, renamed into place at the
  // end: an interrupted or failed run leaves no half-written trace); null without --trace.
  std::unique_ptr<io::detail::AtomicFile> trace_;
  std::ofstream stats_;  // out/stats.csv, appended and flushed after every step
  std::vector<std::pair<int, std::string>> frames_;
  QualitySummary initial_, final_;
  std::int64_t steps_done_ = 0;
  std::string error_;
  std::vector<std::uint8_t> boundary_;   // boundary vertex flags, for --move boundary
  double time_ = 0;                      // the deformation's time, in [0, 1]
  std::vector<std::size_t> step_marks_;  // journal mark at the end of step k (0: the start)
  double deform_seconds_ = 0, remesh_seconds_ = 0;  // this step's, all its pieces
  std::int64_t refined_ = 0;                        // edges split by the boundary refinement pass
};

// Gives the heap's free memory back to the system (glibc). A step frees much of what it
// allocated (its lists, the checks' scratch, the rejection memory's old tables), in
// pieces scattered through the heap; left resident, the next step's peak would come on top
// of them, and the run's peak would grow with the fragmentation rather than with what is
// live (docs/performance.md).
void give_back_free_memory() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

// Moves the driven vertices to the deformation at time t (journaled).
template <int D>
void Driver<D>::deform_to(double t) {
  time_ = t;
  const std::size_t begin = m_.mark();
  const bool boundary_only = o_.move == "boundary";
  if (boundary_only) boundary_ = m_.boundary_vertex_flags();
  for (VId v = 0; v < m_.vertex_slots(); ++v) {
    if (!m_.vertex_alive(v) || m_.incident(v).empty()) continue;
    if (boundary_only && !boundary_[v]) continue;
    const Point<D> w = phi_.of_vertex(v, m_.material(v), deformation_time(t));
    if (w != m_.world(v)) m_.set_world(v, w);
  }
  if (!o_.trace.empty() && m_.mark() > begin)
    trace(trace_line<D>("deform", footprint_since(m_, begin), m_));
}

// One pass over the elements: the step's quality figures and its bad elements.
template <int D>
QualitySummary Driver<D>::evaluate(typename Remesher<D>::BadList* bad) const {
  QualitySummary st;
  double worst_goodness = std::numeric_limits<double>::infinity(), sum = 0;
  std::int64_t finite = 0;
  for (EId e = 0; e < m_.element_slots(); ++e) {
    if (!m_.element_alive(e)) continue;
    ++st.elements;
    const double v = measure_.value(m_, e);
    const double g = measure_.goodness_of(v);
    if (g < worst_goodness) {
      worst_goodness = g;
      st.worst = v;
    }
    if (std::isfinite(v)) sum += v, ++finite;
    if (bad && remesher_.is_bad_goodness(g)) bad->emplace_back(g, e);
  }
  // Exact orientation, counted separately (a quality value's sign is exact already, but
  // an energy is +inf for degenerate and inverted alike).
  for (EId e = 0; e < m_.element_slots(); ++e)
    if (m_.element_alive(e) && pred::orient<D>(m_.corners(Space::world, e).data()) <= 0)
      ++st.nonpositive;
  st.vertices = m_.num_vertices();
  st.mean = finite ? sum / finite : 0.0;
  return st;
}

// The check after a step. Returns false on a revmesh bug (with error_ set); `injective`
// tells whether the world mesh is valid (I2 and world injectivity of interior stars).
//
// In full mode, and after the first and the last step, it is the whole-mesh check of
// I1-I3 and the exact material measure of the whole mesh (I4). After the other steps it
// checks everything that can have changed since the last full check, which passed:
// - the deformation moved world positions only: every element's world orientation, and
//   the world winding of every interior vertex's star;
// - remeshing changed some elements: the complete local check (I1-I3, both spaces) of
//   every element it touched and the stars of their vertices. Each kept operation was
//   already checked to keep the exact measure of its region (I4), so the domain's
//   measure is unchanged without summing it again.
template <int D>
bool Driver<D>::check_step(int k, std::size_t remesh_begin, bool& injective) {
  const bool whole = o_.verify == "full" || k == 1 || k == o_.steps;
  CheckReport r;
  if (whole) {
    r = check_mesh(m_);
  } else {
    for (EId e = 0; e < m_.element_slots(); ++e) {
      if (!m_.element_alive(e)) continue;
      const int o = pred::orient<D>(m_.corners(Space::world, e).data());
      if (o <= 0) {
        injective = false;
        break;
      }
    }
    if (injective) {
      const std::vector<std::uint8_t> boundary = m_.boundary_vertex_flags();
      for (VId v = 0; v < m_.vertex_slots() && injective; ++v) {
        if (!m_.vertex_alive(v) || boundary[v] || m_.incident(v).empty()) continue;
        int winding = 1;
        // (Every element was just found positive in world space.)
        if (star_winding_of_positive(m_, v, m_.incident(v), Space::world, winding) && winding != 1)
          injective = false;
      }
    }
    const Touched<D> t = touched_since(m_, remesh_begin);
    r = check_region(m_, t.elements, t.stars_changed, t.stars_moved);
  }
  CheckReport bugs;
  for (const auto& v : r.violations) {
    const bool world_validity =
        v.invariant == Invariant::I2_world || v.kind == "star_not_injective_world";
    const bool material_validity =
        v.invariant == Invariant::I1_material || v.kind == "star_not_injective_material";
    if (world_validity) {
      injective = false;
    } else if (!(material_validity && o_.no_control_mesh)) {
      bugs.add(v, 5);
    }
  }
  if (whole && !o_.no_control_mesh && total_measure(m_, Space::material) != material_measure_) {
    bugs.add({Invariant::I4_domain,
              "material_measure_changed",
              {},
              {},
              "the exact material measure of the mesh changed"},
             5);
  }
  if (!bugs.ok()) {
    error_ = "after step " + std::to_string(k) + ": invariant violated:\n" + bugs.summary();
    return false;
  }
  return true;
}

template <int D>
void Driver<D>::stats_row(int k, const char* phase, const QualitySummary& st, std::int64_t applied,
                          std::int64_t rejected, double seconds, int substeps) {
  char secs[32];
  std::snprintf(secs, sizeof secs, "%.6f", seconds);
  stats_ << k << "," << phase << "," << number(st.worst) << "," << number(st.mean) << ","
         << st.elements << "," << st.vertices << "," << st.nonpositive << "," << applied << ","
         << rejected << "," << substeps << "," << secs << "\n";
}

// Deforms to time t and remeshes (one step, or one piece of a step). False on a revmesh
// bug (error_ set).
template <int D>
bool Driver<D>::advance(int k, double t, StepEnd& end) {
  auto t0 = Clock::now();
  deform_to(t);
  typename Remesher<D>::BadList bad;
  end.deformed = evaluate(&bad);
  deform_seconds_ += seconds_since(t0);
  t0 = Clock::now();
  const std::size_t remesh_begin = m_.mark();
  try {
    if (!bad.empty()) remesher_.remesh_step(std::move(bad));
  } catch (const InvariantViolation& e) {
    error_ = "step " + std::to_string(k) + ": " + e.what();
    return false;
  }
  end.injective = true;
  if (!check_step(k, remesh_begin, end.injective)) return false;
  // Nothing changed if nothing was kept: the figures after the deformation stand.
  end.remeshed = m_.mark() == remesh_begin ? end.deformed : evaluate(nullptr);
  remesh_seconds_ += seconds_since(t0);
  return true;
}

// Step recovery. The piece of step k from time t0 to t1 (split: the number of pieces of
// this size in the step). If it ends with inverted world elements (or, with
// --substep-above, above the threshold), and halving stays within --max-substeps, it is
// undone through the journal (the mesh, the trace and the operation counts return to
// where the piece began) and done again as its two halves. The deformation is a function
// of time, so a half-step is well defined. `end` gets the last piece's figures and the
// number of pieces.
template <int D>
bool Driver<D>::step_piece(int k, double t0, double t1, int split, StepEnd& end) {
  const std::size_t mark = m_.mark();
  const std::uint64_t trace_before = trace_ ? trace_->size() : 0;
  const RemeshStats stats_before = remesher_.stats();
  StepEnd piece;
  if (!advance(k, t1, piece)) return false;
  if (split == 1) end.deformed = piece.deformed;  // the step as first done, for stats.csv
  const bool above =
      remesher_.is_bad_goodness(measure_.goodness_of(piece.remeshed.worst)) && o_.substep_above;
  if ((!piece.injective || above) && 2 * split <= o_.max_substeps) {
    m_.undo_to(mark);
    if (trace_) trace_->truncate(trace_before);  // drop the piece's trace lines
    remesher_.restore_stats(stats_before);
    time_ = t0;
    const double mid = t0 + (t1 - t0) / 2;
    return step_piece(k, t0, mid, 2 * split, end) && step_piece(k, mid, t1, 2 * split, end);
  }
  end.remeshed = piece.remeshed;
  end.injective = piece.injective;
  ++end.pieces;
  return true;
}

template <int D>
bool Driver<D>::frame_wanted(int k) const {
  if (o_.frames == "none") return false;
  if (o_.frames == "all") return true;
  const int every = std::stoi(o_.frames);
  return k % every == 0 || k == o_.steps;
}

// A frame: world positions, with point data `material`, `vertex_id` (the vertex's id in
// the trace: frames number their vertices densely, the trace by slot) and `displacement`
// (world - material: ParaView's Warp By Vector with scale -1 shows the rest shape), and
// cell data named for what it holds (`quality` or `dirichlet_energy`, and `goodness`,
// the order both share: q or -E).
template <int D>
io::RawMesh Driver<D>::frame_mesh() const {
  io::RawMesh raw = to_raw(m_, true);
  io::RawMesh::Field id{"vertex_id", 1, {}, true}, disp{"displacement", 3, {}};
  const auto nv = static_cast<std::size_t>(m_.num_vertices());
  const auto ne = static_cast<std::size_t>(m_.num_elements());
  id.values.reserve(nv);
  disp.values.reserve(3 * nv);
  for (VId v = 0; v < m_.vertex_slots(); ++v) {
    if (!m_.vertex_alive(v)) continue;
    id.values.push_back(v);
    for (int k = 0; k < 3; ++k)
      disp.values.push_back(k < D ? m_.world(v)[k] - m_.material(v)[k] : 0);
  }
  io::RawMesh::Field value{measure_.is_energy() ? "dirichlet_energy" : "quality", 1, {}},
      goodness{"goodness", 1, {}};
  value.values.reserve(ne);
  goodness.values.reserve(ne);
  for (EId e = 0; e < m_.element_slots(); ++e)
    if (m_.element_alive(e)) {
      value.values.push_back(measure_.value(m_, e));
      goodness.values.push_back(measure_.goodness_of(value.values.back()));
    }
  // Moved in one by one (a braced list would copy them).
  raw.point_fields.reserve(2);
  raw.point_fields.push_back(std::move(id));
  raw.point_fields.push_back(std::move(disp));
  raw.cell_fields.reserve(2);
  raw.cell_fields.push_back(std::move(value));
  raw.cell_fields.push_back(std::move(goodness));
  return raw;
}

template <int D>
void Driver<D>::write_frame(int k) {
  char name[64];
  std::snprintf(name, sizeof name, "frames/step_%05d.%s", k, o_.format.c_str());
  io::write_mesh(o_.out + "/" + name, frame_mesh());
  frames_.emplace_back(k, name);
}

template <int D>
RunOutcome Driver<D>::run() {
  const auto t_start = Clock::now();
  RunOutcome out;
  CheckOptions copt;
  const CheckReport input_report = check_mesh(m_, copt);
  if (!input_report.ok()) {
    print_error(invalid_input(o_.mesh, input_report));
    out.exit_code = kExitInvalid;
    return out;
  }
  // (No frames/ and no run.pvd when no frame is wanted.)
  std::filesystem::create_directories(o_.frames == "none" ? o_.out : o_.out + "/frames");
  // The trace starts with the header that names its start mesh (docs/trace-format.md):
  // the input, before any refinement (refinements are traced like any operation). Opened
  // now (it may be inside the output directory), so that an unwritable trace path fails
  // before any step is run.
  if (!o_.trace.empty()) {
    trace_ = std::make_unique<io::detail::AtomicFile>(o_.trace);
    trace(trace_header(trace_start(m_)));
  }
  if (o_.refine_boundary) {
    if constexpr (D == 3) {
      // The boundary refinement pass (thesis fig. 5.5c), journaled like any operation.
      try {
        refined_ = static_cast<std::int64_t>(remesher_.refine_boundary());
      } catch (const InvariantViolation& e) {
        print_error(std::string("boundary refinement: ") + e.what());
        out.exit_code = kExitBug;
        return out;
      }
    } else {
      print_error("--refine-boundary is for tetrahedral meshes");
      out.exit_code = kExitUsage;
      return out;
    }
  }
  material_measure_ = total_measure(m_, Space::material);
  // stats.csv grows a step at a time and summary.json says "running" until the end: a
  // run stopped by anything records what it did up to its last whole step.
  stats_.open(o_.out + "/stats.csv", std::ios::out | std::ios::trunc);
  if (!stats_) throw io::IoError(o_.out + "/stats.csv: cannot write");
  stats_ << "step,phase,worst,mean,elements,vertices,inverted,ops_applied,ops_rejected,substeps,"
            "seconds\n";
  stats_.flush();
  initial_ = final_ = summarize(m_, measure_);
  write_summary(out, seconds_since(t_start), "running");
  try {
    return run_steps(out, t_start);
  } catch (const std::exception& e) {
    // Not a silent "running": a run that stops on an error (a frame that cannot be
    // written, say) says so in its summary, then the error goes on to the command.
    error_ = e.what();
    out.exit_code = kExitUsage;
    try {
      write_summary(out, seconds_since(t_start), "error");
    } catch (const std::exception&) {
    }
    throw;
  }
}

// The steps, the final mesh, the undo and the outputs (run(), once the run has started).
template <int D>
RunOutcome Driver<D>::run_steps(RunOutcome out, Clock::time_point t_start) {
  if (frame_wanted(0)) write_frame(0);
  step_marks_.push_back(m_.mark());
  const StopSignals signals;
  auto last_progress = Clock::now();
  for (int k = 1; k <= o_.steps; ++k) {
    const auto applied0 = remesher_.stats().applied(), rejected0 = remesher_.stats().rejected();
    deform_seconds_ = remesh_seconds_ = 0;
    StepEnd end;
    const bool sound = step_piece(k, static_cast<double>(k - 1) / o_.steps,
                                  static_cast<double>(k) / o_.steps, 1, end);
    // One row per phase and step: the deformation as first done; the remeshed mesh at the
    // end of the step (after all its pieces, if it was recovered).
    stats_row(k, "deformed", end.deformed, 0, 0, deform_seconds_, end.pieces);
    stats_row(k, "remeshed", sound ? end.remeshed : end.deformed,
              remesher_.stats().applied() - applied0, remesher_.stats().rejected() - rejected0,
              remesh_seconds_, end.pieces);
    stats_.flush();
    if (!sound) {
      out.exit_code = kExitBug;
      break;
    }
    if (!end.injective) ++out.steps_with_inverted;
    if (end.injective && end.pieces > 1) ++out.steps_recovered;
    if (frame_wanted(k)) write_frame(k);
    steps_done_ = k;
    // Without --undo, --undo-to or a trace no history is wanted; step recovery needs only
    // the current step's.
    if (!o_.undo && !o_.undo_to && o_.trace.empty()) m_.clear_journal();
    step_marks_.push_back(m_.mark());
    give_back_free_memory();
    if (!o_.quiet && (seconds_since(last_progress) > 1.0 || g_stop_signal)) {
      progress(k, end.remeshed, seconds_since(t_start));
      last_progress = Clock::now();
    }
    if (g_stop_signal) {
      out.interrupted = true;
      break;
    }
  }
  final_ = summarize(m_, measure_);
  // The remeshing is over: its memory goes before the final mesh is copied out, so that
  // the copy does not set the run's peak (the history stays if undo will need it).
  remesher_.release_memory();
  release_check_memory();
  if (!o_.undo && !o_.undo_to) {
    m_.release_journal();
    m_.release_topology();  // the copy below reads only elements and positions
  }
  {
    const io::RawMesh final_mesh = frame_mesh();
    // Without undo the mesh is not needed any more: it goes before the file is written.
    if (!o_.undo && !o_.undo_to) m_ = Mesh<D>();
    give_back_free_memory();
    io::write_mesh(o_.out + "/final." + o_.format, final_mesh);
  }
  if (o_.undo && out.exit_code != kExitBug) {
    m_.undo_to(0);
    const Mesh<D> input = to_mesh<D>(input_);
    out.restored = m_.identical(input);
    io::write_mesh(o_.out + "/restored." + o_.format, to_raw(m_, true));
    if (o_.no_control_mesh)
      std::cerr << "revmesh: warning: without the control mesh revmesh cannot guarantee "
                   "restoration (material space was not kept valid); the journal undo "
                << (out.restored ? "did" : "did not") << " restore the input bit-for-bit\n";
    if (!out.restored) {
      error_ = "undo did not restore the input bit-for-bit: " + m_.first_difference(input);
      out.exit_code = kExitBug;
    }
  } else if (o_.undo_to && out.exit_code != kExitBug) {
    // Back to the end of step K, written as the frame of step K is.
    const int k = std::min<std::int64_t>(*o_.undo_to, steps_done_);
    m_.undo_to(step_marks_[k]);
    io::write_mesh(o_.out + "/restored." + o_.format, frame_mesh());
  }
  if (out.exit_code == kExitOk && out.steps_with_inverted > 0) out.exit_code = kExitInverted;
  if (out.exit_code == kExitOk && out.interrupted) out.exit_code = kExitInterrupted;
  const char* status = out.exit_code == kExitBug ? "error"
                       : out.interrupted         ? "interrupted"
                       : out.steps_with_inverted ? "failed_steps"
                                                 : "done";
  write_outputs(out, seconds_since(t_start), status);
  if (!error_.empty()) print_error(error_);
  if (out.interrupted)
    std::cerr << "revmesh run: interrupted by signal " << static_cast<int>(g_stop_signal)
              << " after step " << steps_done_ << "; outputs written\n";
  if (!o_.quiet || out.steps_with_inverted > 0)
    std::cerr << "revmesh run: " << steps_done_ << " of " << o_.steps << " steps, "
              << out.steps_with_inverted << " failed (ended with inverted elements), "
              << out.steps_recovered << " recovered by substeps; " << remesher_.stats().applied()
              << " operations kept, " << remesher_.stats().rejected() << " rejected; worst "
              << measure_.name() << " " << number(final_.worst)
              << (o_.undo ? (out.restored ? "; input restored bit-for-bit" : "; NOT restored") : "")
              << " -> " << o_.out << "\n";
  return out;
}

// The session: the input checked, the start's mark taken. Returns an error, or "".
template <int D>
std::string Driver<D>::begin_session() {
  const CheckReport input_report = check_mesh(m_, CheckOptions{});
  if (!input_report.ok()) return invalid_input(o_.mesh, input_report);
  material_measure_ = total_measure(m_, Space::material);
  step_marks_.assign(1, m_.mark());
  return "";
}

// The next step, with step recovery; false on a revmesh bug (error_ set).
template <int D>
bool Driver<D>::session_step(bool& injective) {
  const int k = static_cast<int>(steps_done_) + 1;
  StepEnd end;
  if (!step_piece(k, static_cast<double>(k - 1) / o_.steps, static_cast<double>(k) / o_.steps, 1,
                  end))
    return false;
  injective = end.injective;
  steps_done_ = k;
  step_marks_.push_back(m_.mark());
  return true;
}

// Back to the end of step k through the journal; the steps after it can be done again.
template <int D>
void Driver<D>::session_undo_to(int k) {
  m_.undo_to(step_marks_.at(k));
  step_marks_.resize(k + 1);
  steps_done_ = k;
  time_ = static_cast<double>(k) / o_.steps;
}

// The progress line: step k of N, the worst element, elapsed time and an estimate of the
// time left (the mean time per step so far, times the steps left).
template <int D>
void Driver<D>::progress(int k, const QualitySummary& st, double elapsed) const {
  std::cerr << "step " << k << "/" << o_.steps << ": worst " << number(st.worst) << ", "
            << st.elements << " elements, " << st.nonpositive << " inverted, "
            << remesher_.stats().applied() << " operations kept; elapsed " << duration_text(elapsed)
            << ", ETA " << duration_text(elapsed / k * (o_.steps - k)) << "\n";
}

template <int D>
void Driver<D>::write_outputs(const RunOutcome& out, double wall, const char* status) {
  stats_.close();
  if (trace_) trace_->commit();
  // ParaView time series.
  std::ostringstream pvd;
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n"
      << "  <Collection>\n";
  for (const auto& [k, name] : frames_)
    pvd << "    <DataSet timestep=\"" << k << "\" part=\"0\" file=\"" << name << "\"/>\n";
  pvd << "  </Collection>\n</VTKFile>\n";
  // A ParaView collection of .vtu frames (other formats have none).
  if (o_.format == "vtu" && o_.frames != "none")
    io::write_file_atomic(o_.out + "/run.pvd", pvd.str());
  write_summary(out, wall, status);
}

// summary.json, written (atomically) when the run starts, with status "running", and at
// its end: "done", "failed_steps" (exit 4), "interrupted" (exit 130) or "error" (exit 3).
template <int D>
void Driver<D>::write_summary(const RunOutcome& out, double wall, const char* status) {
  nlohmann::ordered_json j;
  j["status"] = status;
  j["version"] = revmesh_version();
  j["commit"] = revmesh_commit();
  j["input"] = o_.mesh;
  j["dimension"] = D;
  j["deformation"] = {{"kind", o_.deform},
                      {"amount", *o_.amount},
                      {"steps", o_.steps},
                      {"move", o_.move},
                      {"there_and_back", o_.there_and_back}};
  j["metric"] = measure_.name();
  j["threshold"] = *o_.threshold;
  j["iterations"] = o_.iterations;
  j["smoothing_ascent"] = o_.smoothing_ascent;
  j["closing_sweep"] = o_.closing_sweep;
  j["verify"] = o_.verify;
  j["control_mesh"] = !o_.no_control_mesh;
  j["seed"] = o_.seed;
  if (o_.refine_boundary) j["boundary_refinement"] = {{"edges_split", refined_}};
  j["steps_completed"] = steps_done_;
  j["step_recovery"] = {{"max_substeps", o_.max_substeps},
                        {"above_threshold", o_.substep_above},
                        {"steps_recovered", out.steps_recovered},
                        {"steps_failed", out.steps_with_inverted}};
  auto phase_json = [](const QualitySummary& s) {
    nlohmann::ordered_json p;
    p["elements"] = s.elements;
    p["vertices"] = s.vertices;
    p["worst"] = std::isfinite(s.worst) ? nlohmann::ordered_json(s.worst) : "inf";
    p["mean"] = s.mean;
    p["inverted"] = s.nonpositive;
    return p;
  };
  j["initial"] = phase_json(initial_);
  j["final"] = phase_json(final_);
  const RemeshStats& rs = remesher_.stats();
  j["totals"] = {{"ops_applied", rs.applied()},
                 {"ops_rejected", rs.rejected()},
                 {"ops_skipped", rs.skipped()}};
  std::map<std::string, const Counter*> ops, passes;  // by name
  for (int op = 0; op < static_cast<int>(Op::count); ++op)
    if (rs.ops[op].used()) ops[op_name(static_cast<Op>(op))] = &rs.ops[op];
  for (int p = 0; p < static_cast<int>(Pass::count); ++p)
    if (rs.passes[p].used()) passes[pass_name(static_cast<Pass>(p))] = &rs.passes[p];
  for (const auto& [name, c] : ops) j["operations"][name] = counter_json(*c);
  for (int p = 0; p < static_cast<int>(Pass::count); ++p) {
    const char* name = pass_name(static_cast<Pass>(p));
    if (!passes.count(name)) continue;
    j["passes"][name] = {{"kept", passes[name]->applied},
                         {"rejected", passes[name]->rejected},
                         {"seconds", remesher_.pass_seconds()[p]}};
  }
  if (D == 3 && o_.closing_sweep)
    j["closing_sweep_elements"] = {{"newly_bad", rs.swept_newly_bad[0] + rs.swept_newly_bad[1]},
                                   {"newly_bad_repaired", rs.swept_newly_bad[1]},
                                   {"still_bad", rs.swept_still_bad[0] + rs.swept_still_bad[1]},
                                   {"still_bad_repaired", rs.swept_still_bad[1]}};
  j["all_steps_injective"] = out.steps_with_inverted == 0 && out.exit_code != kExitBug;
  j["steps_with_inverted"] = out.steps_with_inverted;
  j["restored"] = o_.undo ? nlohmann::ordered_json(out.restored) : nlohmann::ordered_json();
  if (o_.undo_to) j["restored_to_step"] = std::min<std::int64_t>(*o_.undo_to, steps_done_);
  j["restoration_guaranteed"] = !o_.no_control_mesh;
  j["exit_code"] = out.exit_code;
  if (!error_.empty()) j["error"] = error_;
  j["wall_seconds"] = wall;
  io::write_file_atomic(o_.out + "/summary.json", j.dump(2) + "\n");
}

template <int D>
RunOutcome run_dim(const RunOptions& o, io::RawMesh raw) {
  Driver<D> driver(o, std::move(raw));
  return driver.run();
}

}  // namespace

io::RawMesh run_input_mesh(const std::string& mesh) {
  if (mesh.empty() || mesh == "builtin:bar")
    return generate_box(BoxOptions{});  // the thesis's bar, 1 x 1 x 3, h 0.25
  if (mesh == "builtin:rect") return generate_rect(RectOptions{});  // 2 x 1, h 0.2
  return io::read_mesh(mesh);
}

namespace {
// The options a run takes when they are not given, which depend on the dimension; throws
// std::invalid_argument on a threshold that is not finite.
RunOptions with_defaults(RunOptions o, int D) {
  if (o.deform.empty()) o.deform = D == 2 ? "stretch" : "twist";
  if (o.metric.empty()) o.metric = D == 2 ? "quality" : "dirichlet";
  if (!o.threshold) o.threshold = o.metric == "dirichlet" ? 45.0 : 0.5;
  // (NaN would make every element bad at every step, and the run never settle.)
  if (!std::isfinite(*o.threshold)) throw std::invalid_argument("--threshold must be finite");
  if (!o.amount) {
    o.amount = o.deform == "stretch"    ? 1.5
               : o.deform == "compress" ? 0.66
               : o.deform == "twist"    ? 180.0
               : o.deform == "bend"     ? 90.0
                                        : 1.0;
  }
  if (o.move.empty()) o.move = "boundary";  // the thesis drives the boundary in 2D and 3D
  return o;
}
}  // namespace

// RunSession: one Driver<2> or Driver<3> behind a small interface.
struct RunSession::Impl {
  virtual ~Impl() = default;
  virtual std::string begin() = 0;
  virtual bool step(bool& injective, std::string& error) = 0;
  virtual void undo_to(int k) = 0;
  virtual int steps_done() const = 0;
  virtual std::size_t mark(int k) const = 0;
  virtual io::RawMesh mesh() const = 0;
};

namespace {
template <int D>
struct SessionOf : RunSession::Impl {
  SessionOf(const RunOptions& o, io::RawMesh raw) : driver(o, std::move(raw)) {}
  std::string begin() override { return driver.begin_session(); }
  bool step(bool& injective, std::string& error) override {
    try {
      if (driver.session_step(injective)) return true;
      error = "a step broke an invariant (a revmesh bug)";
    } catch (const std::exception& e) {
      error = e.what();
    }
    return false;
  }
  void undo_to(int k) override { driver.session_undo_to(k); }
  int steps_done() const override { return driver.steps_done(); }
  std::size_t mark(int k) const override { return driver.step_mark(k); }
  io::RawMesh mesh() const override { return driver.frame(); }
  Driver<D> driver;
};
}  // namespace

RunSession::RunSession(const RunOptions& in) {
  RunOptions o = in;
  if (o.mesh.empty()) o.mesh = "builtin:bar";
  io::RawMesh raw = run_input_mesh(o.mesh);
  o = with_defaults(o, raw.dim);
  o.trace.clear();  // a session writes nothing
  steps_ = o.steps;
  if (raw.dim == 2)
    impl_ = std::make_unique<SessionOf<2>>(o, std::move(raw));
  else
    impl_ = std::make_unique<SessionOf<3>>(o, std::move(raw));
  const std::string error = impl_->begin();
  if (!error.empty()) throw std::invalid_argument(error);
}
RunSession::~RunSession() = default;
int RunSession::steps_done() const {
  return impl_->steps_done();
}
bool RunSession::step() {
  if (steps_done() >= steps_) return false;
  std::string error;
  if (!impl_->step(last_injective_, error)) throw std::runtime_error(error);
  return true;
}
void RunSession::undo_to_step(int k) {
  if (k < 0 || k > steps_done())
    throw std::invalid_argument("undo_to_step: step " + std::to_string(k) + " is not done");
  impl_->undo_to(k);
}
std::size_t RunSession::step_mark(int k) const {
  if (k < 0 || k > steps_done())
    throw std::invalid_argument("step_mark: step " + std::to_string(k) + " is not done");
  return impl_->mark(k);
}
io::RawMesh RunSession::mesh() const {
  return impl_->mesh();
}

RunOutcome run_driver(const RunOptions& in) {
  RunOptions o = in;
  if (o.mesh.empty()) o.mesh = "builtin:bar";  // the name summary.json and errors show
  io::RawMesh raw = run_input_mesh(o.mesh);
  const int D = raw.dim;
  o = with_defaults(o, D);
  return D == 2 ? run_dim<2>(o, std::move(raw)) : run_dim<3>(o, std::move(raw));
}

int cmd_run(RunOptions o) {
  if (o.steps < 1) {
    print_error("--steps must be at least 1");
    return kExitUsage;
  }
  if (o.max_substeps < 1 || (o.max_substeps & (o.max_substeps - 1)) != 0) {
    print_error("--max-substeps takes a power of two: 1 (no step recovery), 2, 4, 8, ...");
    return kExitUsage;
  }
  if (o.undo_to && (*o.undo_to < 0 || *o.undo_to > o.steps)) {
    print_error("--undo-to takes a step from 0 to --steps (" + std::to_string(o.steps) + ")");
    return kExitUsage;
  }
  if (o.undo_to && o.undo) {
    print_error("--undo and --undo-to exclude each other (--undo-to 0 is the input)");
    return kExitUsage;
  }
  if (o.format != "vtu" && o.format != "msh" && o.format != "mesh") {
    print_error("--format takes vtu, msh or mesh");
    return kExitUsage;
  }
  if (o.frames != "all" && o.frames != "none") {
    try {
      if (std::stoi(o.frames) < 1) throw std::invalid_argument("");
    } catch (...) {
      print_error("--frames takes all, none or a positive integer K");
      return kExitUsage;
    }
  }
  try {
    return run_driver(o).exit_code;
  } catch (const io::IoError& e) {
    print_error(e.what());
  } catch (const UsageError& e) {
    print_error(e.what());
  } catch (const std::invalid_argument& e) {
    print_error(e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    print_error(o.out + ": cannot write the output directory: " + e.code().message());
  }
  return kExitUsage;
}

}  // namespace revmesh
