// The oracle API (include/revmesh/oracle.hpp): thin adapters from plain data and files
// to the checker and replay, turning every kind of bad input into a Report.
#include "revmesh/oracle.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "invariants/checker.hpp"
#include "reference/io/convert.hpp"
#include "reference/io/io.hpp"
#include "reference/mesh/footprint.hpp"
#include "reference/replay/replay.hpp"

namespace revmesh::oracle {

namespace {

Finding finding_of(const Violation& v) {
  return {invariant_name(v.invariant), v.kind, v.elements, v.vertices, v.message, 0};
}

Report from_check(const CheckReport& c, int dim) {
  Report r;
  r.dimension = dim;
  for (const auto& v : c.violations) r.findings.push_back(finding_of(v));
  r.ok = r.findings.empty();
  return r;
}

Report unreadable(const std::string& message) {
  Report r;
  r.readable = false;
  r.findings.push_back({"unreadable", "unreadable", {}, {}, message, 0});
  return r;
}

// The problem with a PlainMesh's shape, or "".
std::string plain_problem(const PlainMesh& p, const char* name) {
  const std::string n = name;
  if (p.dimension != 2 && p.dimension != 3) return n + ": dimension must be 2 or 3";
  const std::size_t d = p.dimension;
  if (p.world.size() % d) return n + ": world has a partial vertex";
  if (!p.material.empty() && p.material.size() != p.world.size())
    return n + ": material must be empty or as long as world";
  if (p.elements.size() % (d + 1)) return n + ": elements has a partial element";
  for (double x : p.world)
    if (!std::isfinite(x)) return n + ": a world coordinate is not finite";
  for (double x : p.material)
    if (!std::isfinite(x)) return n + ": a material coordinate is not finite";
  const auto nv = static_cast<std::int64_t>(p.world.size() / d);
  for (auto v : p.elements)
    if (v < 0 || v >= nv) return n + ": vertex id " + std::to_string(v) + " is out of range";
  return "";
}

io::RawMesh raw_of(const PlainMesh& p) {
  io::RawMesh raw;
  raw.dim = p.dimension;
  raw.world = p.world;
  raw.material = p.material;
  raw.cells.assign(p.elements.begin(), p.elements.end());
  return raw;
}

// An oriented element's key: sorted ids plus the parity of the sorting permutation.
template <int D>
std::pair<Simplex<D>, int> oriented_key(Simplex<D> s) {
  int swaps = 0;
  for (int i = 1; i <= D; ++i)
    for (int j = i; j > 0 && s[j - 1] > s[j]; --j) std::swap(s[j - 1], s[j]), ++swaps;
  return {s, swaps & 1};
}

// Applies the difference before -> after to a mesh of `before` through the journaled
// mutators, and checks the footprint like revmesh checks its own operations.
template <int D>
Report check_operation_dim(const PlainMesh& before, const PlainMesh& after) {
  Mesh<D> m = to_mesh<D>(raw_of(before));
  const Mesh<D> a = to_mesh<D>(raw_of(after));
  std::map<std::pair<Simplex<D>, int>, int> count_after;
  for (EId e = 0; e < a.element_slots(); ++e) ++count_after[oriented_key<D>(a.element(e))];
  const std::size_t mark = m.mark();
  // Elements of before also in after are kept (counted, so duplicates pair up).
  std::vector<EId> removed;
  std::vector<VId> held;  // vertices of removed elements
  for (EId e = 0; e < m.element_slots(); ++e) {
    auto it = count_after.find(oriented_key<D>(m.element(e)));
    if (it != count_after.end() && it->second > 0) {
      --it->second;
      continue;
    }
    removed.push_back(e);
    held.insert(held.end(), m.element(e).begin(), m.element(e).end());
  }
  for (EId e : removed) m.remove_element(e);
  const VId nb = m.vertex_slots(), na = a.vertex_slots();
  for (VId v = nb; v < na; ++v) m.add_vertex_at(v, a.world(v), a.material(v));
  // What is left in count_after is new, in after's order.
  for (EId e = 0; e < a.element_slots(); ++e) {
    auto it = count_after.find(oriented_key<D>(a.element(e)));
    if (it->second == 0) continue;
    --it->second;
    m.add_element(a.element(e));
  }
  for (VId v = 0; v < std::min(nb, na); ++v) {
    if (a.world(v) != m.world(v)) m.set_world(v, a.world(v));
    if (a.material(v) != m.material(v)) m.set_material(v, a.material(v));
  }
  // Vertices of removed elements now in no element were removed by the operation.
  std::sort(held.begin(), held.end());
  held.erase(std::unique(held.begin(), held.end()), held.end());
  for (VId v : held)
    if (m.incident(v).empty()) m.remove_vertex(v);
  return from_check(check_operation(m, footprint_since(m, mark)), D);
}

}  // namespace

std::string Report::summary() const {
  std::ostringstream out;
  for (const auto& f : findings) {
    if (f.line) out << "line " << f.line << ": ";
    out << f.invariant << " " << f.kind << ": " << f.message << "\n";
  }
  return out.str();
}

Report check_mesh_file(const std::string& path) {
  io::RawMesh raw;
  try {
    raw = io::read_mesh(path);
  } catch (const io::IoError& e) {
    return unreadable(e.what());
  }
  CheckOptions opt;
  opt.material = !raw.material.empty();
  return raw.dim == 2 ? from_check(check_mesh(to_mesh<2>(raw), opt), 2)
                      : from_check(check_mesh(to_mesh<3>(raw), opt), 3);
}

Report check_operation(const PlainMesh& before, const PlainMesh& after) {
  std::string why = plain_problem(before, "before");
  if (why.empty()) why = plain_problem(after, "after");
  if (why.empty() && before.dimension != after.dimension)
    why = "before and after have different dimensions";
  if (!why.empty()) return unreadable(why);
  return before.dimension == 2 ? check_operation_dim<2>(before, after)
                               : check_operation_dim<3>(before, after);
}

Report replay_trace(const std::string& mesh_path, const std::string& trace_path, bool reverse) {
  ReplayOptions opt;
  opt.reverse = reverse;
  opt.keep_valid_lines = false;  // the report keeps the findings and the notes only
  const ReplayReport rep = replay_files(mesh_path, trace_path, opt);
  Report r;
  r.dimension = rep.dimension;
  r.readable = !rep.unreadable();
  r.reversed = rep.reversed;
  r.restored = rep.restored;
  for (const auto& l : rep.results) {
    if (!l.ok)
      r.findings.push_back({l.invariant, l.kind, l.elements, l.vertices, l.message, l.line});
    if (l.ok && !l.kind.empty()) r.notes.push_back({"", l.kind, {}, {}, l.message, l.line});
  }
  if (rep.reversed && !rep.restored && r.readable)
    r.findings.push_back({"I5", "not_restored", {}, {}, rep.restore_difference, 0});
  r.lines = rep.verdicts;
  r.ok = rep.ok();
  return r;
}

}  // namespace revmesh::oracle
