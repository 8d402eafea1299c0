#include "reference/trace.hpp"

#include <nlohmann/json.hpp>

namespace revmesh {

namespace {
template <int D>
nlohmann::ordered_json point_json(const Point<D>& p) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (double x : p) a.push_back(x);
  return a;
}
template <int D>
nlohmann::ordered_json vertex_json(const Mesh<D>& m, VId v) {
  return {
      {"id", v}, {"world", point_json<D>(m.world(v))}, {"material", point_json<D>(m.material(v))}};
}
}  // namespace

template <int D>
std::string trace_line(const char* op, const Footprint<D>& fp, const Mesh<D>& m) {
  // nlohmann::ordered_json keeps the SPEC's key order; doubles print in shortest
  // round-trip form.
  nlohmann::ordered_json j;
  j["op"] = op;
  j["remove"] = nlohmann::ordered_json::array();
  for (const auto& s : fp.removed) j["remove"].push_back(std::vector<VId>(s.begin(), s.end()));
  j["add"] = nlohmann::ordered_json::array();
  for (const auto& s : fp.added) j["add"].push_back(std::vector<VId>(s.begin(), s.end()));
  if (!fp.new_vertices.empty()) {
    j["new_vertices"] = nlohmann::ordered_json::array();
    for (VId v : fp.new_vertices) j["new_vertices"].push_back(vertex_json(m, v));
  }
  if (!fp.moved.empty()) {
    j["moved"] = nlohmann::ordered_json::array();
    for (VId v : fp.moved) j["moved"].push_back(vertex_json(m, v));
  }
  return j.dump();
}

template std::string trace_line<2>(const char*, const Footprint<2>&, const Mesh<2>&);
template std::string trace_line<3>(const char*, const Footprint<3>&, const Mesh<3>&);

}  // namespace revmesh
