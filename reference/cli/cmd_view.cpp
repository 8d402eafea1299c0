// revmesh view --mesh FILE --trace FILE -o view.html, and run --view (reference/cli/view.hpp).
//
// The page is written as head + data + tail: head and tail are the viewer page built from
// viewer/ (three.js, bundled by esbuild, embedded at build time); the data is one JSON
// object, described in docs/viewer.md. It is made while replay judges the trace: replay
// calls back after every line with the mesh as the line left it, and the footprint of
// the line (reference/mesh/footprint.hpp) says which element slots it removed and added and
// which vertices it created, moved or killed. Everything the page draws or says comes
// from here: positions, slots, adjacency, the quality and energy of each element (the
// project's Measure, exact in sign) and the verdict.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "reference/cli/commands.hpp"
#include "reference/cli/view.hpp"
#include "reference/generate/generate.hpp"
#include "reference/io/convert.hpp"
#include "reference/mesh/footprint.hpp"
#include "reference/mesh/quality.hpp"
#include "reference/replay/replay.hpp"

namespace revmesh {

namespace {

// ---- writing JSON ---------------------------------------------------------------------
// The arrays are large (a 100k-tet mesh has about a million numbers) and flat, so the
// data is written directly into one string; nlohmann::json only quotes strings.

std::string quoted(const std::string& s) {
  return nlohmann::json(s).dump();
}

void put_int(std::string& out, long long x) {
  char b[24];
  out.append(b, std::to_chars(b, b + sizeof b, x).ptr);
}
// A coordinate: the shortest form that reads back as the same double.
void put_double(std::string& out, double x) {
  out += io::format_double(x);
}
// A position as the page draws it: WebGL draws in single precision, so the nearest float
// (shortest form) is all the page can use, and half as long as the double. Beyond the
// float range (a trace may move a vertex to 1e308) it is the largest float of that sign:
// the page cannot draw there anyway, JSON has no infinity, and converting such a double
// to float is undefined behaviour.
void put_coordinate(std::string& out, double x) {
  constexpr double kMax = std::numeric_limits<float>::max();
  char b[32];
  out.append(b, std::to_chars(b, b + sizeof b, static_cast<float>(std::clamp(x, -kMax, kMax))).ptr);
}
// An element value, for colours and the page's text: 4 significant digits (the page
// shows no more; a page of a 100k-tet mesh is a third smaller than with round-trip
// digits), and null for a value that is not finite (an inverted element's energy is +inf).
void put_value(std::string& out, double x) {
  if (!std::isfinite(x)) {
    out += "null";
    return;
  }
  char b[32];
  out.append(b, std::to_chars(b, b + sizeof b, x, std::chars_format::general, 4).ptr);
}
template <class T, class F>
void put_array(std::string& out, const T& xs, F put) {
  out += '[';
  bool first = true;
  for (const auto& x : xs) {
    if (!first) out += ',';
    first = false;
    put(out, x);
  }
  out += ']';
}
void put_ints(std::string& out, const std::vector<long long>& xs) {
  put_array(out, xs, put_int);
}

// ---- the data ---------------------------------------------------------------------------

template <int D>
class Collector {
 public:
  Collector(const Mesh<D>& start, const ViewArgs& a)
      : quality_(config(a, false)), energy_(config(a, true)) {
    for (int k = 0; k < D; ++k) {
      lo_[0][k] = lo_[1][k] = std::numeric_limits<double>::infinity();
      hi_[0][k] = hi_[1][k] = -std::numeric_limits<double>::infinity();
    }
    for (VId v = 0; v < start.vertex_slots(); ++v) include(start, v);
    note_sizes(start);
  }

  // The start mesh: positions, elements, adjacency, values.
  std::string start_json(const Mesh<D>& m) const {
    std::string out = "{\"world\":";
    std::vector<double> w, mat;
    for (VId v = 0; v < m.vertex_slots(); ++v)
      for (int k = 0; k < D; ++k) w.push_back(m.world(v)[k]), mat.push_back(m.material(v)[k]);
    put_array(out, w, put_coordinate);
    out += ",\"material\":";
    put_array(out, mat, put_coordinate);
    std::vector<long long> el, adj;
    std::vector<double> q, e;
    for (EId i = 0; i < m.element_slots(); ++i) {
      for (int k = 0; k <= D; ++k) el.push_back(m.element(i)[k]), adj.push_back(m.neighbor(i, k));
      q.push_back(quality_.value(m, i));
      e.push_back(energy_.value(m, i));
    }
    out += ",\"elements\":";
    put_ints(out, el);
    out += ",\"adjacency\":";
    put_ints(out, adj);
    out += ",\"values\":[";
    put_array(out, q, put_value);
    out += ',';
    put_array(out, e, put_value);
    out += "]}";
    return out;
  }

  // Called by replay after each judged line (ReplayObserver).
  void operator()(const ReplayLine& r, const Mesh<D>& m, std::size_t mark) {
    const Footprint<D> fp = footprint_since(m, mark);
    if (r.op == "deform") ++step_;
    std::string& out = lines_;
    if (count_++) out += ',';
    out += "{\"line\":";
    put_int(out, static_cast<long long>(r.line));
    out += ",\"op\":" + quoted(r.op) + ",\"step\":";
    put_int(out, step_);
    out += r.ok ? ",\"ok\":true" : ",\"ok\":false";
    if (!r.invariant.empty()) out += ",\"invariant\":" + quoted(r.invariant);
    if (!r.kind.empty()) out += ",\"kind\":" + quoted(r.kind);
    if (!r.message.empty()) out += ",\"message\":" + quoted(r.message);
    if (!r.all.empty()) {
      out += ",\"violations\":";
      put_array(out, r.all, [](std::string& o, const std::string& s) { o += quoted(s); });
    }
    if (!r.elements.empty()) {
      out += ",\"elements\":";
      put_ints(out, {r.elements.begin(), r.elements.end()});
    }
    if (!r.vertices.empty()) {
      out += ",\"vertices\":";
      put_ints(out, {r.vertices.begin(), r.vertices.end()});
    }
    out += ",\"removed\":";
    put_ints(out, {fp.removed_ids.begin(), fp.removed_ids.end()});
    // Added elements as slot, then vertices.
    std::vector<long long> added;
    for (EId e : fp.added_ids) {
      added.push_back(e);
      for (VId v : m.element(e)) added.push_back(v);
    }
    out += ",\"added\":";
    put_ints(out, added);
    auto vertices = [&](const std::vector<VId>& ids) {
      std::string o = "[";
      for (std::size_t i = 0; i < ids.size(); ++i) {
        if (i) o += ',';
        put_int(o, ids[i]);
        for (int k = 0; k < D; ++k) o += ',', put_coordinate(o, m.world(ids[i])[k]);
        for (int k = 0; k < D; ++k) o += ',', put_coordinate(o, m.material(ids[i])[k]);
      }
      return o + "]";
    };
    out += ",\"new_vertices\":" + vertices(fp.new_vertices);
    out += ",\"moved\":" + vertices(fp.moved);
    std::vector<long long> died;
    for (VId v : fp.removed_vertices)
      if (!m.vertex_alive(v)) died.push_back(v);
    out += ",\"died\":";
    put_ints(out, died);

    // Adjacency: the rows of the added elements, and every entry of another element that
    // may have changed, as (slot, local index, neighbour): the entries across a facet of
    // a removed element (which pointed to it) and those across a facet of an added one.
    std::vector<long long> rows;
    const std::set<EId> added_set(fp.added_ids.begin(), fp.added_ids.end());
    for (EId e : fp.added_ids) {
      rows.push_back(e);
      for (int i = 0; i <= D; ++i) rows.push_back(m.neighbor(e, i));
    }
    std::set<std::pair<EId, int>> entries;
    auto entries_on = [&](const Simplex<D>& s) {
      for (int i = 0; i <= D; ++i) {
        Facet<D> f;
        for (int k = 0, j = 0; k <= D; ++k)
          if (k != i) f[j++] = s[k];
        for (EId e : m.elements_containing(f.data(), D))
          if (!added_set.count(e)) entries.insert({e, m.local_opposite(e, f)});
      }
    };
    for (const auto& s : fp.removed) entries_on(s);
    for (const auto& s : fp.added) entries_on(s);
    std::vector<long long> links;
    for (const auto& [e, i] : entries) {
      links.push_back(e);
      links.push_back(i);
      links.push_back(m.neighbor(e, i));
    }
    out += ",\"adjacency\":";
    put_ints(out, rows);
    out += ",\"links\":";
    put_ints(out, links);

    // Values that may have changed: the added elements and the stars of moved vertices.
    std::set<EId> changed(fp.added_ids.begin(), fp.added_ids.end());
    for (const auto* list : {&fp.moved, &fp.new_vertices})
      for (VId v : *list) changed.insert(m.incident(v).begin(), m.incident(v).end());
    out += ",\"values\":[";
    bool first = true;
    for (EId e : changed) {
      if (!first) out += ',';
      first = false;
      put_int(out, e);
      out += ',';
      put_value(out, quality_.value(m, e));
      out += ',';
      put_value(out, energy_.value(m, e));
    }
    out += "]}";
    for (const auto* list : {&fp.moved, &fp.new_vertices})
      for (VId v : *list) include(m, v);
    note_sizes(m);
  }

  const std::string& lines() const { return lines_; }
  int vertex_slots() const { return max_vertices_; }
  int element_slots() const { return max_elements_; }
  std::string bounds_json() const {
    std::string out = "{";
    for (int s = 0; s < 2; ++s) {
      out += s ? ",\"material\":[" : "\"world\":[";
      for (int k = 0; k < 2 * D; ++k) {
        if (k) out += ',';
        const double x = k < D ? lo_[s][k] : hi_[s][k - D];
        put_double(out, std::isfinite(x) ? x : 0.0);
      }
      out += ']';
    }
    return out + "}";
  }

 private:
  static MeasureConfig config(const ViewArgs& a, bool energy) {
    MeasureConfig c;
    c.metric = energy ? Metric::dirichlet : Metric::quality;
    c.reference =
        a.dirichlet_reference == "rest" ? DirichletReference::rest : DirichletReference::regular;
    c.harmonic = a.tet_harmonic == "plain" ? TetHarmonic::plain : TetHarmonic::inverse_square;
    return c;
  }
  void include(const Mesh<D>& m, VId v) {
    for (int s = 0; s < 2; ++s) {
      const Point<D>& p = s ? m.material(v) : m.world(v);
      for (int k = 0; k < D; ++k)
        lo_[s][k] = std::min(lo_[s][k], p[k]), hi_[s][k] = std::max(hi_[s][k], p[k]);
    }
  }
  void note_sizes(const Mesh<D>& m) {
    max_vertices_ = std::max(max_vertices_, m.vertex_slots());
    max_elements_ = std::max(max_elements_, m.element_slots());
  }

  Measure<D> quality_, energy_;
  std::string lines_;
  std::size_t count_ = 0;
  long long step_ = 0;
  int max_vertices_ = 0, max_elements_ = 0;
  double lo_[2][D], hi_[2][D];
};

// The two colourings; the threshold given (if any) is the initial one's.
std::string measures_json(int D, const ViewArgs& a, bool initial_is_energy) {
  const double qt = !initial_is_energy && a.threshold ? *a.threshold : 0.5;
  const double et = initial_is_energy && a.threshold ? *a.threshold : 45.0;
  std::string out = "[{\"name\":\"quality\",\"label\":" +
                    quoted(D == 2 ? "quality q (Freitag)" : "quality q (Wicke)") +
                    ",\"energy\":false,\"threshold\":";
  put_double(out, qt);
  out += "},{\"name\":\"energy\",\"label\":" +
         quoted(std::string("symmetric Dirichlet energy E") +
                (a.dirichlet_reference == "rest" ? " (rest reference)" : "")) +
         ",\"energy\":true,\"threshold\":";
  put_double(out, et);
  return out + "}]";
}

// Inside <script>, "</script>" would end the data: JSON allows "\u003c" for every "<"
// (which can only occur inside strings).
std::string script_safe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) c == '<' ? out += "\\u003c" : out += c;
  return out;
}

std::size_t non_blank_lines(const std::string& text) {
  std::size_t n = 0;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (l.find_first_not_of(" \t\r") != std::string::npos) ++n;
  return n;
}

template <int D>
ViewPage make_view_dim(const io::RawMesh& raw, const std::string& text, const ViewArgs& a,
                       const std::string& mesh_name, const std::string& trace_name, int steps) {
  ViewPage page;
  Mesh<D> m = to_mesh<D>(raw);
  const Mesh<D> start = m;
  Collector<D> collect(m, a);
  std::istringstream in(text);
  const ReplayReport rep = replay<D>(m, in, {}, std::ref(collect));
  page.replay_exit = rep.exit_code();
  const ReplayLine* f = rep.failure();
  if (rep.unreadable()) {
    page.error = trace_name + ":" + std::to_string(f->line) + ": unreadable: " + f->message;
    return page;
  }
  const bool energy = a.metric.empty() ? D == 3 : a.metric == "dirichlet";
  std::string data = "{\"revmesh_view\":1,\"mesh\":" + quoted(mesh_name) +
                     ",\"trace\":" + quoted(trace_name) + ",\"dimension\":";
  put_int(data, D);
  data += ",\"vertex_slots\":";
  put_int(data, collect.vertex_slots());
  data += ",\"element_slots\":";
  put_int(data, collect.element_slots());
  data += ",\"trace_lines\":";
  put_int(data, static_cast<long long>(non_blank_lines(text)));
  data += ",\"steps\":";
  put_int(data, steps);
  data += ",\"measures\":" + measures_json(D, a, energy);
  data += energy ? ",\"initial_measure\":1" : ",\"initial_measure\":0";
  data += ",\"bounds\":" + collect.bounds_json();
  data += ",\"start\":" + collect.start_json(start);
  data += ",\"lines\":[" + collect.lines() + "]";
  data += ",\"summary\":{\"valid\":";
  data += rep.ok() ? "true" : "false";
  data += ",\"exit_code\":";
  put_int(data, rep.exit_code());
  data += ",\"first_failure\":";
  if (f && !rep.start_invalid)
    put_int(data, static_cast<long long>(*rep.first_failure));
  else
    data += "null";
  data += rep.start_invalid ? ",\"start_invalid\":true,\"start_message\":" + quoted(f->message)
                            : ",\"start_invalid\":false";
  data += "}}";

  page.html.reserve(data.size() + viewer_page::head().size() + viewer_page::tail().size());
  page.html += viewer_page::head();
  page.html += script_safe(data);
  page.html += viewer_page::tail();
  if (rep.start_invalid)
    page.verdict = mesh_name + ": " + f->invariant + " " + f->kind + ": " + f->message;
  else if (f)
    page.verdict = trace_name + ":" + std::to_string(f->line) + ": " + f->invariant + " " +
                   f->kind + ": " + f->message;
  else
    page.verdict = trace_name + ": " + std::to_string(rep.verdicts) + " operations valid";
  return page;
}

std::string read_all(const std::string& path, bool& ok) {
  std::ifstream in(path, std::ios::binary);
  ok = static_cast<bool>(in);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes the page for mesh + trace file to out; returns the exit code.
int write_view(const io::RawMesh& raw, const std::string& mesh_name, const std::string& trace_path,
               const std::string& out, const ViewArgs& a, int steps) {
  if (!viewer_page::available()) {
    print_error("this revmesh was built without the viewer (configured with -DREVMESH_VIEWER=OFF)");
    return kExitUsage;
  }
  bool ok = false;
  const std::string text = read_all(trace_path, ok);
  if (!ok) {
    print_error(trace_path + ": cannot open the trace");
    return kExitUsage;
  }
  std::istringstream in(text);
  const ViewPage page = make_view(raw, in, a, mesh_name, trace_path, steps);
  if (!page.error.empty()) {
    print_error(page.error);
    return kExitUsage;
  }
  try {
    io::write_file_atomic(out, page.html);
  } catch (const io::IoError& e) {
    print_error(e.what());
    return kExitUsage;
  }
  std::cout << out << ": " << page.verdict << "\n";
  return kExitOk;
}

}  // namespace

ViewPage make_view(const io::RawMesh& mesh, std::istream& trace, const ViewArgs& a,
                   const std::string& mesh_name, const std::string& trace_name, int steps) {
  std::stringstream s;
  s << trace.rdbuf();
  return mesh.dim == 2 ? make_view_dim<2>(mesh, s.str(), a, mesh_name, trace_name, steps)
                       : make_view_dim<3>(mesh, s.str(), a, mesh_name, trace_name, steps);
}

int cmd_view(const ViewArgs& a) {
  // (The page's data is JSON, which has no NaN or infinity.)
  if (a.threshold && !std::isfinite(*a.threshold)) {
    print_error("--threshold must be finite");
    return kExitUsage;
  }
  io::RawMesh raw;
  try {
    raw = io::read_mesh(a.mesh);
  } catch (const io::IoError& e) {
    print_error(e.what());
    return kExitUsage;
  }
  return write_view(raw, a.mesh, a.trace, a.out, a, 0);
}

int view_after_run(const RunOptions& o, int run_exit_code) {
  // Bad usage or an invalid input mesh: no run, no trace.
  if (run_exit_code == kExitUsage || run_exit_code == kExitInvalid) return run_exit_code;
  ViewArgs a;
  a.metric = o.metric;
  a.threshold = o.threshold;
  a.dirichlet_reference = o.dirichlet_reference;
  a.tet_harmonic = o.tet_harmonic;
  io::RawMesh raw;
  try {
    raw = run_input_mesh(o.mesh);
  } catch (const io::IoError& e) {
    print_error(e.what());
    return run_exit_code ? run_exit_code : kExitUsage;
  }
  const int code = write_view(raw, o.mesh.empty() ? "builtin:bar" : o.mesh, o.trace,
                              o.out + "/view.html", a, o.steps);
  return run_exit_code ? run_exit_code : code;
}

}  // namespace revmesh
