// revmesh check MESH [--rest MESH] [--json]: validates any triangle or tetrahedral mesh
// against I1–I3 and reports counts, orientations, violations and quality statistics.
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "invariants/checker.hpp"
#include "reference/commands.hpp"
#include "reference/convert.hpp"
#include "reference/quality.hpp"

namespace revmesh {

namespace {

nlohmann::json violation_json(const Violation& v) {
  return {{"invariant", invariant_name(v.invariant)},
          {"kind", v.kind},
          {"elements", v.elements},
          {"vertices", v.vertices},
          {"message", v.message}};
}

template <int D>
int check_dim(const CheckArgs& a, const io::RawMesh& raw, bool two_spaces) {
  const Mesh<D> m = to_mesh<D>(raw);
  CheckOptions opt;
  opt.material = two_spaces;
  opt.max_examples = a.max_examples;
  const CheckReport r = check_mesh(m, opt);
  MeasureConfig mc;
  mc.metric = a.metric == "dirichlet" ? Metric::dirichlet : Metric::quality;
  const Measure<D> measure(mc);
  const QualitySummary qs = summarize(m, measure, true);
  std::size_t isolated = 0;
  for (VId v = 0; v < m.vertex_slots(); ++v) isolated += m.incident(v).empty();
  const char* element_name = D == 2 ? "triangles" : "tetrahedra";
  if (a.json) {
    nlohmann::json j;
    j["file"] = a.mesh;
    j["dimension"] = D;
    j["vertices"] = m.num_vertices();
    j["elements"] = m.num_elements();
    j["isolated_vertices"] = isolated;
    auto orient_json = [](const OrientationCounts& c) {
      return nlohmann::json{
          {"positive", c.positive}, {"negative", c.negative}, {"degenerate", c.degenerate}};
    };
    j["orientation"]["world"] = orient_json(r.world);
    if (two_spaces) j["orientation"]["material"] = orient_json(r.material);
    j["valid"] = r.ok();
    j["violation_counts"] = nlohmann::json::object();
    for (const auto& [k, n] : r.counts) j["violation_counts"][k] = n;
    j["violations"] = nlohmann::json::array();
    for (const auto& v : r.violations) j["violations"].push_back(violation_json(v));
    j["quality"] = {
        {"measure", measure.name()},
        {"worst", std::isfinite(qs.worst) ? nlohmann::json(qs.worst) : nlohmann::json("inf")},
        {"mean", qs.mean},
        {D == 2 ? "min_angle_degrees" : "min_dihedral_degrees", qs.min_angle}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << a.mesh << ": " << D << "D, " << m.num_vertices() << " vertices, "
              << m.num_elements() << " " << element_name;
    if (isolated) std::cout << " (" << isolated << " vertices in no element)";
    std::cout << "\n";
    auto line = [&](const char* name, const OrientationCounts& c) {
      std::cout << "orientation (" << name << "): " << c.positive << " positive, " << c.negative
                << " negative, " << c.degenerate << " degenerate\n";
    };
    line(two_spaces ? "world" : "exact", r.world);
    if (two_spaces) line("material", r.material);
    std::cout << measure.name() << ": worst " << qs.worst << ", mean " << qs.mean << "; "
              << (D == 2 ? "min angle " : "min dihedral angle ") << qs.min_angle << " deg\n";
    if (r.ok()) {
      std::cout << "valid: I1-I3 hold\n";
    } else {
      std::cout << "INVALID:\n" << r.summary();
    }
  }
  return r.ok() ? kExitOk : kExitInvalid;
}

}  // namespace

int cmd_check(const CheckArgs& a) {
  io::RawMesh raw;
  try {
    raw = io::read_mesh(a.mesh);
    if (!a.rest.empty()) {
      const io::RawMesh rest = io::read_mesh(a.rest);
      if (rest.dim != raw.dim || rest.cells != raw.cells ||
          rest.num_vertices() != raw.num_vertices()) {
        print_error(a.rest + ": rest mesh must have the same vertices and elements as " + a.mesh);
        return kExitUsage;
      }
      raw.material = rest.world;
    }
  } catch (const io::IoError& e) {
    print_error(e.what());
    return kExitUsage;
  }
  const bool two_spaces = !raw.material.empty();
  return raw.dim == 2 ? check_dim<2>(a, raw, two_spaces) : check_dim<3>(a, raw, two_spaces);
}

}  // namespace revmesh
