// `revmesh check` and `revmesh replay` reports (reports.hpp).
#include "reference/replay/reports.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "invariants/checker.hpp"
#include "reference/io/convert.hpp"
#include "reference/mesh/quality.hpp"

namespace revmesh {

namespace {

using Json = nlohmann::ordered_json;

Json exact_json(const std::vector<std::pair<std::string, std::string>>& exact) {
  Json j = Json::object();
  for (const auto& [name, value] : exact) j[name] = value;
  return j;
}

Json violation_json(const Violation& v, const io::RawMesh& raw) {
  Json j;
  j["invariant"] = invariant_name(v.invariant);
  j["kind"] = v.kind;
  Json names = Json::array();
  for (auto e : v.elements)
    names.push_back(static_cast<std::size_t>(e) < raw.cell_names.size() ? raw.cell_names[e] : e);
  j["elements"] = names;
  j["vertices"] = v.vertices;
  if (!v.facets.empty()) j["facets"] = v.facets;
  j["message"] = v.message;
  if (!v.exact.empty()) j["exact"] = exact_json(v.exact);
  return j;
}

template <int D>
CheckOutcome check_dim(const io::RawMesh& raw, const std::string& file, const CheckSettings& s) {
  const bool two_spaces = !raw.material.empty();
  const Mesh<D> m = to_mesh<D>(raw);
  CheckOptions opt;
  opt.material = two_spaces;
  opt.max_examples = s.max_examples;
  opt.element_name = [&raw](EId e) { return io::cell_name(raw, e); };
  const CheckReport r = check_mesh(m, opt);
  MeasureConfig mc;
  mc.metric = s.metric == "dirichlet" ? Metric::dirichlet : Metric::quality;
  const Measure<D> measure(mc);
  const QualitySummary qs = summarize(m, measure, true);
  std::size_t isolated = 0;
  for (VId v = 0; v < m.vertex_slots(); ++v) isolated += m.incident(v).empty();
  CheckOutcome out;
  out.exit_code = r.ok() ? 0 : 1;

  Json j;
  j["file"] = file;
  j["dimension"] = D;
  j["vertices"] = m.num_vertices();
  j["elements"] = m.num_elements();
  j["isolated_vertices"] = isolated;
  auto orient_json = [](const OrientationCounts& c) {
    return Json{{"positive", c.positive}, {"negative", c.negative}, {"degenerate", c.degenerate}};
  };
  j["orientation"]["world"] = orient_json(r.world);
  if (two_spaces) j["orientation"]["material"] = orient_json(r.material);
  j["valid"] = r.ok();
  j["exit_code"] = out.exit_code;
  j["violation_counts"] = Json::object();
  for (const auto& [k, n] : r.counts) j["violation_counts"][k] = n;
  j["violations"] = Json::array();
  for (const auto& v : r.violations) j["violations"].push_back(violation_json(v, raw));
  j["quality"] = {{"measure", measure.name()},
                  {"worst", std::isfinite(qs.worst) ? Json(qs.worst) : Json("inf")},
                  {"mean", qs.mean},
                  {D == 2 ? "min_angle_degrees" : "min_dihedral_degrees", qs.min_angle}};
  out.json = j.dump(2) + "\n";

  // Text: the verdict first (with the first violation), then the other kinds, then the
  // figures.
  std::ostringstream t;
  if (r.ok()) {
    t << file << ": valid: I1-I3 hold\n";
  } else {
    const Violation& first = r.violations.front();
    t << file << ": INVALID: " << invariant_name(first.invariant) << " " << first.kind << ": "
      << first.message << "\n";
    for (const auto& [k, n] : r.counts) {
      const bool headline = k == first.kind;
      if (headline && n == 1) continue;
      for (const auto& v : r.violations)
        if (v.kind == k && (!headline || &v != &first)) {
          t << "  also: " << invariant_name(v.invariant) << " " << k << " ("
            << (headline ? n - 1 : n) << (headline ? " more" : "") << "): " << v.message << "\n";
          break;
        }
    }
  }
  t << file << ": " << D << "D, " << m.num_vertices() << " vertices, " << m.num_elements() << " "
    << (D == 2 ? "triangles" : "tetrahedra");
  if (isolated) t << " (" << isolated << " vertices in no element)";
  t << "\n";
  auto line = [&](const char* name, const OrientationCounts& c) {
    t << "orientation (" << name << "): " << c.positive << " positive, " << c.negative
      << " negative, " << c.degenerate << " degenerate\n";
  };
  line(two_spaces ? "world" : "exact", r.world);
  if (two_spaces) line("material", r.material);
  t << measure.name() << ": worst " << qs.worst << ", mean " << qs.mean << "; "
    << (D == 2 ? "min angle " : "min dihedral angle ") << qs.min_angle << " deg\n";
  out.text = t.str();
  return out;
}

Json line_json(const ReplayLine& r) {
  Json j;
  j["line"] = r.line;
  j["op"] = r.op;
  j["ok"] = r.ok;
  if (!r.invariant.empty()) j["invariant"] = r.invariant;
  if (!r.kind.empty()) j["kind"] = r.kind;
  if (!r.element_vertices.empty()) j["elements"] = r.element_vertices;
  if (!r.vertices.empty()) j["vertices"] = r.vertices;
  if (!r.facets.empty()) j["facets"] = r.facets;
  if (!r.message.empty()) j["message"] = r.message;
  if (!r.hint.empty()) j["hint"] = r.hint;
  if (!r.exact.empty()) j["exact"] = exact_json(r.exact);
  if (!r.all.empty()) j["violations"] = r.all;
  return j;
}

}  // namespace

CheckOutcome check_report(const io::RawMesh& raw, const std::string& file, const CheckSettings& s) {
  return raw.dim == 2 ? check_dim<2>(raw, file, s) : check_dim<3>(raw, file, s);
}

std::string unreadable_json(const std::string& file, const std::string& message) {
  Json j;
  j["file"] = file;
  j["valid"] = false;
  j["exit_code"] = 2;
  j["error"] = {{"kind", "unreadable"}, {"message", message}};
  return j.dump(2) + "\n";
}

std::string replay_json(const ReplayReport& rep, const std::string& mesh,
                        const std::string& trace) {
  Json j;
  j["mesh"] = mesh;
  j["trace"] = trace;
  j["dimension"] = rep.dimension;
  j["lines"] = rep.lines_read;
  j["valid"] = rep.ok();
  j["exit_code"] = rep.exit_code();
  if (rep.has_header) {
    Json h = Json::object();
    if (rep.header_vertices >= 0) h["vertices"] = rep.header_vertices;
    if (rep.header_elements >= 0) h["elements"] = rep.header_elements;
    if (!rep.header_sha256.empty()) h["sha256"] = rep.header_sha256;
    j["start"] = h;
  }
  j["first_failure"] = rep.failure() ? line_json(*rep.failure()) : Json();
  if (rep.unreadable()) {
    const ReplayLine& f = *rep.failure();
    j["error"] = {{"kind", "unreadable"}, {"message", f.message}};
    if (f.line) j["error"]["line"] = f.line;
  }
  j["notes"] = Json::array();
  for (const auto& r : rep.results)
    if (r.ok && !r.kind.empty()) j["notes"].push_back(line_json(r));
  if (rep.reversed) {
    j["restored"] = rep.restored;
    if (!rep.restored) j["restore_difference"] = rep.restore_difference;
  }
  return j.dump(2) + "\n";
}

// TRACE:LINE: INVARIANT KIND: MESSAGE (the format compilers use for file positions): the
// first failure first, then its other violations and its hint, then the notes.
ReplayText replay_text(const ReplayReport& rep, const std::string& mesh, const std::string& trace) {
  std::ostringstream out;
  ReplayText t;
  std::size_t notes = 0;
  for (const auto& r : rep.results) notes += r.ok && !r.kind.empty();
  if (const ReplayLine* f = rep.failure()) {
    const std::string where = rep.start_invalid ? mesh : trace + ":" + std::to_string(f->line);
    const std::string label = f->invariant == f->kind ? f->kind : f->invariant + " " + f->kind;
    const std::string text = where + ": " + label + ": " + f->message;
    if (rep.unreadable()) {
      t.error = (f->line ? text : f->message) + (f->hint.empty() ? "" : " (hint: " + f->hint + ")");
    } else {
      out << text << "\n";
      for (std::size_t k = 1; k < f->all.size(); ++k) out << "  also: " << f->all[k] << "\n";
      if (!f->hint.empty()) out << "  hint: " << f->hint << "\n";
    }
  } else {
    out << trace << ": " << rep.verdicts << " operations valid";
    if (notes) out << " (" << notes << " notes)";
    out << "\n";
  }
  for (const auto& r : rep.results)
    if (r.ok && !r.kind.empty())
      out << trace << ":" << r.line << ": note: " << r.kind << ": " << r.message << "\n";
  if (rep.reversed && !rep.unreadable() && !rep.wrong_start)
    out << (rep.restored ? "reverse: the starting mesh is restored bit-for-bit\n"
                         : "reverse: NOT restored: " + rep.restore_difference + "\n");
  t.out = out.str();
  return t;
}

}  // namespace revmesh
