// Replay of traces: see replay.hpp for the contract and docs/trace-format.md for the
// format. The file is in three parts: reading one line into plain data (every mistake is
// "unreadable"), applying it to the mesh through the journaled mutators, and judging the
// result (check_operation, then the shape the op's name promises).
#include "reference/replay/replay.hpp"

#include <simdjson.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <stdexcept>

#include "invariants/checker.hpp"
#include "reference/io/convert.hpp"
#include "reference/io/io.hpp"
#include "reference/mesh/footprint.hpp"
#include "reference/replay/trace.hpp"

namespace revmesh {

namespace {

// ---- reading ------------------------------------------------------------------------

struct Unreadable : std::runtime_error {
  explicit Unreadable(const std::string& what, std::string h = "")
      : std::runtime_error(what), hint(std::move(h)) {}
  std::string hint;  // a likely cause (ReplayLine::hint)
};

// The hint for ids that look 1-based.
const char* kZeroBased =
    "vertex ids are 0-based, in the mesh file's order (a file's 1-based numbers start at 0 "
    "here): is the trace 1-based?";

template <int D>
struct VertexEntry {
  VId id = 0;
  std::optional<Point<D>> world, material;
};

template <int D>
struct TraceLine {
  std::string op;
  std::vector<Simplex<D>> remove, add;
  std::vector<VertexEntry<D>> new_vertices, moved;
};

// The reader uses simdjson's DOM parser (one parser, reused for every line): it is
// several times faster than building an nlohmann::json tree, and parses numbers to the
// correctly rounded double, so coordinates written in shortest round-trip form read back
// bit for bit.
using Element = simdjson::dom::element;

// A vertex id: a JSON integer in [0, 2^31 - 1).
VId read_id(Element j, const std::string& where) {
  std::int64_t i;
  std::uint64_t u;
  if (j.get_int64().get(i) == simdjson::SUCCESS) {
    if (i < 0 || i >= std::numeric_limits<VId>::max())
      throw Unreadable(where + ": vertex id " + std::to_string(i) + " is out of range");
    return static_cast<VId>(i);
  }
  if (j.get_uint64().get(u) == simdjson::SUCCESS)
    throw Unreadable(where + ": vertex id " + std::to_string(u) + " is out of range");
  throw Unreadable(where + ": a vertex id must be an integer");
}

// D finite numbers. (JSON has no NaN or infinity; an overflowing literal like 1e999 is
// refused by the parser already.) A 2D point may carry a third coordinate, as meshio and
// gmsh store 2D meshes, if it is exactly 0.
template <int D>
Point<D> read_point(Element j, const std::string& where) {
  simdjson::dom::array a;
  const bool array = j.get_array().get(a) == simdjson::SUCCESS;
  if (!array || (a.size() != static_cast<std::size_t>(D) && !(D == 2 && a.size() == 3)))
    throw Unreadable(where + ": expected an array of " + std::to_string(D) + " numbers" +
                     (D == 2 ? " (or 3 with z exactly 0)" : ""));
  Point<D> p;
  int k = 0;
  for (Element x : a) {
    double d;
    if (!x.is_number() || x.get_double().get(d) != simdjson::SUCCESS)
      throw Unreadable(where + ": coordinates must be numbers");
    if (!std::isfinite(d)) throw Unreadable(where + ": coordinate is not finite");
    if (k == D) {
      if (d != 0)
        throw Unreadable(where + ": z = " + io::format_double(d) +
                         ": a 2D trace's third coordinate must be exactly 0");
      break;
    }
    p[k++] = d;
  }
  return p;
}

template <int D>
std::vector<Simplex<D>> read_simplices(simdjson::dom::object obj, const char* key) {
  std::vector<Simplex<D>> out;
  Element a;
  if (obj.at_key(key).get(a) != simdjson::SUCCESS) return out;
  const std::string where = std::string("\"") + key + "\"";
  simdjson::dom::array arr;
  if (a.get_array().get(arr) != simdjson::SUCCESS)
    throw Unreadable(where + " must be an array of elements");
  std::size_t i = 0;
  for (Element el : arr) {
    const std::string w = where + "[" + std::to_string(i++) + "]";
    simdjson::dom::array ids;
    if (el.get_array().get(ids) != simdjson::SUCCESS ||
        ids.size() != static_cast<std::size_t>(D + 1))
      throw Unreadable(w + ": an element is an array of " + std::to_string(D + 1) + " vertex ids");
    Simplex<D> s;
    int k = 0;
    for (Element id : ids) s[k++] = read_id(id, w);
    out.push_back(s);
  }
  return out;
}

template <int D>
std::vector<VertexEntry<D>> read_vertices(simdjson::dom::object obj, const char* key,
                                          bool need_both) {
  std::vector<VertexEntry<D>> out;
  Element a;
  if (obj.at_key(key).get(a) != simdjson::SUCCESS) return out;
  const std::string where = std::string("\"") + key + "\"";
  simdjson::dom::array arr;
  if (a.get_array().get(arr) != simdjson::SUCCESS)
    throw Unreadable(where + " must be an array of vertices");
  std::size_t i = 0;
  for (Element el : arr) {
    const std::string w = where + "[" + std::to_string(i++) + "]";
    simdjson::dom::object vo;
    Element id;
    if (el.get_object().get(vo) != simdjson::SUCCESS ||
        vo.at_key("id").get(id) != simdjson::SUCCESS)
      throw Unreadable(w + ": a vertex is an object with an \"id\"");
    VertexEntry<D> v;
    v.id = read_id(id, w + ".id");
    for (const char* space : {"world", "material"}) {
      Element pos;
      if (vo.at_key(space).get(pos) != simdjson::SUCCESS) {
        if (need_both) throw Unreadable(w + ": a new vertex needs \"world\" and \"material\"");
        continue;
      }
      (std::string(space) == "world" ? v.world : v.material) = read_point<D>(pos, w + "." + space);
    }
    out.push_back(v);
  }
  return out;
}

// The header line (docs/trace-format.md): {"revmesh_trace":1,"start":{...}}.
struct Header {
  long long vertices = -1, elements = -1;  // -1: not given
  std::string sha256;                      // "" : not given
};

// The header if `text` is one (an object with the key "revmesh_trace"), else nothing.
std::optional<Header> read_header(const std::string& text) {
  thread_local simdjson::dom::parser parser;
  Element j, version, start;
  simdjson::dom::object obj;
  if (parser.parse(text).get(j) != simdjson::SUCCESS ||
      j.get_object().get(obj) != simdjson::SUCCESS ||
      obj.at_key("revmesh_trace").get(version) != simdjson::SUCCESS)
    return std::nullopt;
  std::int64_t v = 0;
  if (version.get_int64().get(v) != simdjson::SUCCESS || v != 1)
    throw Unreadable("\"revmesh_trace\": this trace format version is not supported (1 is)");
  Header h;
  if (obj.at_key("start").get(start) != simdjson::SUCCESS) return h;
  simdjson::dom::object so;
  if (start.get_object().get(so) != simdjson::SUCCESS)
    throw Unreadable("\"start\" must be an object");
  for (const char* key : {"vertices", "elements"}) {
    Element x;
    if (so.at_key(key).get(x) != simdjson::SUCCESS) continue;
    std::int64_t n = 0;
    if (x.get_int64().get(n) != simdjson::SUCCESS || n < 0)
      throw Unreadable(std::string("\"start\".\"") + key + "\" must be a count");
    (std::string(key) == "vertices" ? h.vertices : h.elements) = n;
  }
  Element x;
  if (so.at_key("sha256").get(x) == simdjson::SUCCESS) {
    std::string_view hex;
    if (x.get_string().get(hex) != simdjson::SUCCESS || hex.size() != 64 ||
        hex.find_first_not_of("0123456789abcdef") != std::string_view::npos)
      throw Unreadable("\"start\".\"sha256\" must be 64 lower-case hex digits");
    h.sha256 = std::string(hex);
  }
  return h;
}

// "" if the mesh is the header's start, else why not.
template <int D>
std::string start_mismatch(const Header& h, const Mesh<D>& m) {
  const TraceStart s = trace_start(m);
  const bool counts =
      (h.vertices < 0 || h.vertices == s.vertices) && (h.elements < 0 || h.elements == s.elements);
  if (counts && (h.sha256.empty() || h.sha256 == s.sha256)) return "";
  auto n = [](long long x) { return x < 0 ? std::string("?") : std::to_string(x); };
  return "this trace was written for another mesh: its header's start has " + n(h.vertices) +
         " vertices and " + n(h.elements) + " elements (sha256 " +
         (h.sha256.empty() ? "not given" : h.sha256.substr(0, 16) + "...") +
         "), the mesh given has " + std::to_string(s.vertices) + " and " +
         std::to_string(s.elements) + " (sha256 " + s.sha256.substr(0, 16) + "...)" +
         (counts ? ": same counts, other coordinates or elements" : "");
}

template <int D>
TraceLine<D> read_line(const std::string& text) {
  thread_local simdjson::dom::parser parser;
  Element j;
  if (const auto error = parser.parse(text).get(j); error != simdjson::SUCCESS)
    throw Unreadable(std::string("malformed JSON: ") + simdjson::error_message(error));
  simdjson::dom::object obj;
  if (j.get_object().get(obj) != simdjson::SUCCESS)
    throw Unreadable("a trace line is a JSON object");
  if (Element h; obj.at_key("revmesh_trace").get(h) == simdjson::SUCCESS)
    throw Unreadable("a header line (\"revmesh_trace\") may only be the first line of a trace");
  std::string_view op;
  Element op_value;
  if (obj.at_key("op").get(op_value) != simdjson::SUCCESS ||
      op_value.get_string().get(op) != simdjson::SUCCESS)
    throw Unreadable("\"op\" must be a string");
  TraceLine<D> t;
  t.op = std::string(op);
  t.remove = read_simplices<D>(obj, "remove");
  t.add = read_simplices<D>(obj, "add");
  t.new_vertices = read_vertices<D>(obj, "new_vertices", true);
  t.moved = read_vertices<D>(obj, "moved", false);
  return t;
}

// ---- small combinatorics ------------------------------------------------------------

template <int D>
std::vector<std::int64_t> ids_of(const Simplex<D>& s) {
  return {s.begin(), s.end()};
}

template <class Array>
std::string ids_text(const Array& a) {
  std::string out = "(";
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (i) out += ' ';
    out += std::to_string(a[i]);
  }
  return out + ")";
}

template <int D>
bool holds(const Simplex<D>& s, VId v) {
  return std::find(s.begin(), s.end(), v) != s.end();
}

// Parity (0 even, 1 odd) of the permutation taking a to b; both hold the same ids.
template <int D>
int permutation_parity(const Simplex<D>& a, const Simplex<D>& b) {
  std::array<int, D + 1> pos;
  for (int i = 0; i <= D; ++i)
    pos[i] = static_cast<int>(std::find(b.begin(), b.end(), a[i]) - b.begin());
  int inversions = 0;
  for (int i = 0; i <= D; ++i)
    for (int j = i + 1; j <= D; ++j) inversions += pos[i] > pos[j];
  return inversions & 1;
}

template <int D>
bool same_oriented(const Simplex<D>& a, const Simplex<D>& b) {
  auto x = a, y = b;
  std::sort(x.begin(), x.end());
  std::sort(y.begin(), y.end());
  return x == y && permutation_parity<D>(a, b) == 0;
}

template <int D>
std::vector<VId> all_vertices(const std::vector<Simplex<D>>& ss) {
  std::vector<VId> out;
  for (const auto& s : ss) out.insert(out.end(), s.begin(), s.end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// ---- applying -----------------------------------------------------------------------

// A failure of the trace's own claims (invariant "trace").
ReplayLine trace_failure(const std::string& kind, std::vector<std::int64_t> vertices,
                         const std::string& message) {
  ReplayLine r;
  r.ok = false;
  r.invariant = "trace";
  r.kind = kind;
  r.vertices = std::move(vertices);
  r.message = message;
  return r;
}

// The same, about one element of the trace (named by its vertices).
template <int D>
ReplayLine element_failure(const std::string& kind, const Simplex<D>& s,
                           const std::string& message) {
  ReplayLine r = trace_failure(kind, ids_of<D>(s), message);
  r.element_vertices = {ids_of<D>(s)};
  return r;
}

// Ids beyond the mesh are unreadable: they cannot name anything.
template <int D>
void check_ranges(const Mesh<D>& m, const TraceLine<D>& t) {
  int slots = m.vertex_slots();
  auto in_range = [&](VId v, const char* what) {
    if (v >= slots)
      throw Unreadable(std::string(what) + " names vertex " + std::to_string(v) +
                           ", but there are " + std::to_string(slots) + " vertex slots (0 to " +
                           std::to_string(slots - 1) + ")",
                       v == slots ? kZeroBased : "");
  };
  for (const auto& s : t.remove)
    for (VId v : s) in_range(v, "\"remove\"");
  for (const auto& nv : t.new_vertices) {
    if (nv.id > slots)
      throw Unreadable("new vertex id " + std::to_string(nv.id) +
                           " skips ids: the next free id is " + std::to_string(slots),
                       nv.id == slots + 1 ? kZeroBased : "");
    slots = std::max(slots, nv.id + 1);
  }
  for (const auto& s : t.add)
    for (VId v : s) in_range(v, "\"add\"");
  for (const auto& mv : t.moved) in_range(mv.id, "\"moved\"");
}

// Every removed element must be in the mesh with the same orientation.
template <int D>
std::optional<ReplayLine> check_removed(const Mesh<D>& m, const TraceLine<D>& t) {
  std::set<Simplex<D>> seen;
  for (const auto& s : t.remove) {
    if (has_repeated_vertex<D>(s))
      return element_failure<D>("repeated_vertex", s,
                                "removed element " + ids_text(s) + " repeats a vertex");
    auto key = s;
    std::sort(key.begin(), key.end());
    if (!seen.insert(key).second)
      return element_failure<D>("duplicate_element", s,
                                "element " + ids_text(s) + " is removed twice");
    const EId e = m.find_element(s);
    if (e == kNone) {
      ReplayLine r = element_failure<D>("no_such_element", s,
                                        "removed element " + ids_text(s) + " is not in the mesh");
      // Off by one: the element with every id one less exists.
      auto lower = s;
      for (VId& v : lower) --v;
      if (*std::min_element(lower.begin(), lower.end()) >= 0 && m.find_element(lower) != kNone)
        r.hint = std::string(kZeroBased) + " " + ids_text(lower) + " is in the mesh";
      return r;
    }
    if (permutation_parity<D>(s, m.element(e)) != 0) {
      ReplayLine r = element_failure<D>("wrong_orientation", s,
                                        "removed element " + ids_text(s) + " is stored as " +
                                            ids_text(m.element(e)) + ", the opposite orientation");
      r.elements = {e};
      return r;
    }
  }
  return std::nullopt;
}

// Removes each removed element; `orphans` gets the vertices they held that are now in no
// element. Every lookup is checked, although check_removed has vouched for each element
// (a guard is no reason for a crash): an element no longer there, as one removed twice
// is the second time, is a failure.
template <int D>
std::optional<ReplayLine> remove_elements(Mesh<D>& m, const TraceLine<D>& t,
                                          std::vector<VId>& orphans) {
  std::vector<VId> held;
  for (const auto& s : t.remove) {
    const EId e = m.find_element(s);
    if (e == kNone)
      return element_failure<D>(
          "no_such_element", s,
          "removed element " + ids_text(s) + " is not in the mesh (removed twice in this line?)");
    m.remove_element(e);
    held.insert(held.end(), s.begin(), s.end());
  }
  std::sort(held.begin(), held.end());
  held.erase(std::unique(held.begin(), held.end()), held.end());
  held.erase(
      std::remove_if(held.begin(), held.end(), [&](VId v) { return !m.incident(v).empty(); }),
      held.end());
  orphans = std::move(held);
  return std::nullopt;
}

// Applies everything but the final vertex clean-up. Returns a failure, if any.
template <int D>
std::optional<ReplayLine> apply_line(Mesh<D>& m, const TraceLine<D>& t, bool deform,
                                     std::vector<VId>& orphans) {
  if (auto bad = remove_elements(m, t, orphans)) return bad;
  for (const auto& nv : t.new_vertices) {
    // A vertex that has just lost its last element dies first, so its id can be reused.
    const auto o = std::find(orphans.begin(), orphans.end(), nv.id);
    if (o != orphans.end()) {
      m.remove_vertex(nv.id);
      orphans.erase(o);
    }
    if (m.vertex_alive(nv.id))
      return trace_failure("vertex_in_use", {nv.id},
                           "new vertex " + std::to_string(nv.id) + " is already in use");
    m.add_vertex_at(nv.id, *nv.world, *nv.material);
  }
  for (const auto& s : t.add) {
    if (has_repeated_vertex<D>(s))
      return element_failure<D>("repeated_vertex", s,
                                "added element " + ids_text(s) + " repeats a vertex");
    for (VId v : s)
      if (!m.vertex_alive(v))
        return trace_failure("dead_vertex", ids_of<D>(s),
                             "added element " + ids_text(s) + " uses vertex " + std::to_string(v) +
                                 ", which does not exist");
    // An element on the same vertices is already there: added twice (in this line or
    // since an earlier one), or added without removing the old one.
    if (const EId there = m.find_element(s); there != kNone) {
      ReplayLine r =
          element_failure<D>("duplicate_element", s,
                             "added element " + ids_text(s) + " is already in the mesh (as " +
                                 ids_text(m.element(there)) + "): added twice?");
      r.elements = {there};
      return r;
    }
    m.add_element(s);
  }
  for (const auto& mv : t.moved) {
    if (!m.vertex_alive(mv.id))
      return trace_failure("dead_vertex", {mv.id},
                           "moved vertex " + std::to_string(mv.id) + " does not exist");
    if (mv.material && deform && *mv.material != m.material(mv.id))
      return trace_failure("material_changed", {mv.id},
                           "a deformation moved vertex " + std::to_string(mv.id) +
                               " in material space (deformations move world positions only)");
    if (mv.world) m.set_world(mv.id, *mv.world);
    if (mv.material && !deform) m.set_material(mv.id, *mv.material);
  }
  return std::nullopt;
}

// ---- judging the shape an op name promises ------------------------------------------

// Contraction: one vertex g disappears, and every new element is a removed one with g
// replaced by the same kept neighbour k.
template <int D>
std::string contraction_problem(const TraceLine<D>& t, const std::vector<VId>& died) {
  if (!t.new_vertices.empty()) return "a contraction creates no vertex";
  if (died.size() != 1)
    return "a contraction removes exactly one vertex, this line removes " +
           std::to_string(died.size());
  const VId g = died[0];
  // Try every neighbour k of g (a vertex sharing a removed element with it) that every
  // new element holds (an image of an element holding g holds k).
  std::vector<Simplex<D>> star;
  for (const auto& s : t.remove)
    if (holds<D>(s, g)) star.push_back(s);
  const CommonVertices<D> in_every_new = common_vertices<D>(t.add);
  for (VId k : all_vertices<D>(star)) {
    if (k == g) continue;
    if (!t.add.empty() && !std::binary_search(in_every_new.begin(), in_every_new.end(), k))
      continue;
    auto is_image = [&](const Simplex<D>& a) {
      return std::any_of(star.begin(), star.end(), [&](Simplex<D> s) {
        std::replace(s.begin(), s.end(), g, k);
        return same_oriented<D>(s, a);
      });
    };
    if (std::all_of(t.add.begin(), t.add.end(), is_image)) return "";
  }
  return "the new elements are not the removed ones with vertex " + std::to_string(g) +
         " replaced by one kept neighbour";
}

// "" if t has the shape of op, else why not. `died` are the vertices the line removed.
template <int D>
std::string shape_problem(const TraceLine<D>& t, const std::vector<VId>& died) {
  const std::string& op = t.op;
  const std::size_t nr = t.remove.size(), na = t.add.size();
  auto counts = [&](std::size_t r, std::size_t a) {
    return nr == r && na == a
               ? std::string()
               : op + " removes " + std::to_string(r) + " and adds " + std::to_string(a) +
                     " elements, not " + std::to_string(nr) + " and " + std::to_string(na);
  };
  auto same_vertex_sets = [&] { return all_vertices<D>(t.remove) == all_vertices<D>(t.add); };
  auto none_holds_both = [&](const std::vector<Simplex<D>>& ss, VId a, VId b) {
    return std::none_of(ss.begin(), ss.end(),
                        [&](const Simplex<D>& s) { return holds<D>(s, a) && holds<D>(s, b); });
  };
  const bool three_d_op = op == "flip23" || op == "flip32" || op == "flip22" || op == "flip44" ||
                          op == "edge_removal" || op == "multi_face_removal";
  if (op == "flip" && D != 2) return "flip is the 2D edge flip; 3D flips are flip23, flip32, ...";
  if (three_d_op && D != 3) return op + " is a 3D operation";
  const bool topological = op == "flip" || three_d_op;
  if (topological && (!t.new_vertices.empty() || !t.moved.empty()))
    return op + " neither creates nor moves vertices";

  if (op == "flip") {
    // Two triangles on the edge (a, b) become two on the other diagonal (c, d).
    if (auto c = counts(2, 2); !c.empty()) return c;
    const auto ab = common_vertices<D>(t.remove);
    const auto cd = common_vertices<D>(t.add);
    if (ab.size() != 2 || cd.size() != 2 || !same_vertex_sets() ||
        !none_holds_both(t.add, ab[0], ab[1]))
      return "the new triangles must share the other diagonal of the removed pair's quad";
  } else if (op == "flip23" || op == "flip32") {
    // 2-3: two tets on the face (a, b, c) with apexes p, q become three around edge p-q.
    const bool f23 = op == "flip23";
    if (auto c = f23 ? counts(2, 3) : counts(3, 2); !c.empty()) return c;
    const auto& two = f23 ? t.remove : t.add;
    const auto& three = f23 ? t.add : t.remove;
    const auto face = common_vertices<D>(two);
    const auto edge = common_vertices<D>(three);
    if (face.size() != 3 || edge.size() != 2 || !same_vertex_sets() ||
        std::find(face.begin(), face.end(), edge[0]) != face.end() ||
        std::find(face.begin(), face.end(), edge[1]) != face.end() ||
        all_vertices<D>(three).size() != 5)
      return "a 2-3 flip turns two tetrahedra on a face into three around the edge between "
             "their apexes";
  } else if (op == "flip22") {
    if (auto c = counts(2, 2); !c.empty()) return c;
    const auto f_before = common_vertices<D>(t.remove), f_after = common_vertices<D>(t.add);
    if (f_before.size() != 3 || f_after.size() != 3 || f_before == f_after || !same_vertex_sets())
      return "a 2-2 flip turns two tetrahedra on a face into two on another face of the same "
             "five vertices";
  } else if (op == "flip44") {
    if (auto c = counts(4, 4); !c.empty()) return c;
    const auto e1 = common_vertices<D>(t.remove), e2 = common_vertices<D>(t.add);
    if (e1.size() != 2 || e2.size() != 2 || e1 == e2 || !same_vertex_sets() ||
        all_vertices<D>(t.add).size() != 6 || !none_holds_both(t.add, e1[0], e1[1]))
      return "a 4-4 flip turns four tetrahedra around one edge into four around another";
  } else if (op == "edge_removal") {
    const auto e = common_vertices<D>(t.remove);
    if (nr < 3 || e.size() != 2)
      return "edge removal removes the n >= 3 tetrahedra around one edge";
    if (na != 2 * nr - 4) return counts(nr, 2 * nr - 4);
    if (!none_holds_both(t.add, e[0], e[1]))
      return "no new tetrahedron may contain the removed edge";
    if (!same_vertex_sets()) return "edge removal uses the vertices of the edge's ring only";
  } else if (op == "multi_face_removal") {
    // 2m tets on m faces sandwiched between a and b become m + 2 around the edge a-b.
    if (nr < 4 || nr % 2 != 0)
      return "multi-face removal removes an even number (>= 4) of tetrahedra";
    if (na != nr / 2 + 2) return counts(nr, nr / 2 + 2);
    const auto e = common_vertices<D>(t.add);
    if (e.size() != 2 || !none_holds_both(t.remove, e[0], e[1]) || !same_vertex_sets())
      return "multi-face removal adds the tetrahedra around a new edge between two apexes";
  } else if (op == "contraction") {
    return contraction_problem(t, died);
  } else if (op == "insertion") {
    if (t.new_vertices.size() != 1) return "an insertion creates exactly one vertex";
    const VId p = t.new_vertices[0].id;
    if (nr == 0 || na == 0) return "an insertion replaces a cavity of elements";
    for (const auto& s : t.add)
      if (!holds<D>(s, p)) return "new element " + ids_text(s) + " does not hold the new vertex";
  } else if (op == "smoothing" || op == "deform") {
    if (nr || na || !t.new_vertices.empty()) return op + " only moves vertices";
  }
  return "";
}

// ---- one line -----------------------------------------------------------------------

const std::vector<std::string>& known_ops() {
  static const std::vector<std::string> ops = {"flip",
                                               "flip23",
                                               "flip32",
                                               "flip22",
                                               "flip44",
                                               "edge_removal",
                                               "multi_face_removal",
                                               "contraction",
                                               "insertion",
                                               "smoothing",
                                               "deform"};
  return ops;
}

// A checker violation as a verdict; elements are also named by their vertices, as the
// trace names them.
template <int D>
ReplayLine from_violation(const Violation& v, const Mesh<D>& m) {
  ReplayLine r;
  r.ok = false;
  r.invariant = invariant_name(v.invariant);
  r.kind = v.kind;
  r.elements = v.elements;
  for (auto e : v.elements)
    if (m.element_alive(static_cast<EId>(e)))
      r.element_vertices.push_back(ids_of<D>(m.element(static_cast<EId>(e))));
  r.vertices = v.vertices;
  r.facets = v.facets;
  r.exact = v.exact;
  r.message = v.message;
  return r;
}

// Messages name an element by its vertices, as the trace does.
template <int D>
void name_by_vertices(CheckOptions& copt, const Mesh<D>& m) {
  copt.element_name = [&m](EId e) { return ids_text(m.element(e)); };
  copt.element_name_shows_vertices = true;
}

// Judges an applied line; returns the failure or an ok result.
template <int D>
ReplayLine judge_line(const Mesh<D>& m, const TraceLine<D>& t, std::size_t mark,
                      const std::vector<VId>& died, const ReplayOptions& opt,
                      WorldWindingMemo& memo) {
  for (const auto& nv : t.new_vertices)
    if (m.incident(nv.id).empty())
      return trace_failure("isolated_new_vertex", {nv.id},
                           "new vertex " + std::to_string(nv.id) + " is in no element");
  if (t.op == "deform") {
    memo.clear();  // a deformation is not checked, and may change any world star
  } else {
    CheckOptions copt;
    copt.max_examples = opt.max_examples;
    // Every line so far was checked, and the start too (in material space).
    copt.material_valid_before = opt.check_start;
    // What the lines so far established about world windings (see check_operation).
    copt.world_memo = &memo;
    name_by_vertices(copt, m);
    const CheckReport rep = check_operation(m, footprint_since(m, mark), copt);
    if (!rep.ok()) {
      ReplayLine r = from_violation(rep.violations.front(), m);
      for (const auto& v : rep.violations)
        r.all.push_back(std::string(invariant_name(v.invariant)) + " " + v.kind + ": " + v.message);
      return r;
    }
  }
  ReplayLine r;
  if (const std::string why = shape_problem<D>(t, died); !why.empty())
    return trace_failure("op_shape", {}, why);
  if (std::find(known_ops().begin(), known_ops().end(), t.op) == known_ops().end()) {
    r.kind = "unknown_op";
    r.message = "op \"" + t.op +
                "\" is not an operation name revmesh knows; checked as a generic re-tessellation";
  }
  return r;
}

// Judges one line; `observe` (if set) sees the verdict with the line still applied.
template <int D>
ReplayLine replay_line(Mesh<D>& m, const std::string& text, std::size_t line,
                       const ReplayOptions& opt, const ReplayObserver<D>& observe,
                       WorldWindingMemo& memo) {
  const std::size_t mark = m.mark();
  auto verdict = [&](ReplayLine r, const std::string& op) {
    r.op = op;
    r.line = line;
    if (observe) observe(r, m, mark);
    return r;
  };
  TraceLine<D> t;
  try {
    t = read_line<D>(text);
    check_ranges(m, t);
  } catch (const Unreadable& e) {
    ReplayLine r;
    r.ok = false;
    r.invariant = "unreadable";
    r.kind = "unreadable";
    r.message = e.what();
    r.hint = e.hint;
    return verdict(r, t.op);
  }
  const bool deform = t.op == "deform";
  if (auto bad = check_removed(m, t)) return verdict(*bad, t.op);
  std::vector<VId> orphans;
  std::optional<ReplayLine> bad = apply_line(m, t, deform, orphans);
  // Vertices of removed elements now in no element die (revmesh does the same); their
  // ids may be reused by later lines.
  std::vector<VId> died;
  if (!bad) {
    for (VId v : orphans)
      if (m.vertex_alive(v) && m.incident(v).empty()) m.remove_vertex(v), died.push_back(v);
    for (const auto& nv : t.new_vertices)  // an id that died and was reborn also died
      if (std::find(orphans.begin(), orphans.end(), nv.id) == orphans.end() &&
          std::any_of(t.remove.begin(), t.remove.end(),
                      [&](const Simplex<D>& s) { return holds<D>(s, nv.id); }))
        died.push_back(nv.id);
    bad = judge_line(m, t, mark, died, opt, memo);
    if (bad->ok) return verdict(*bad, t.op);
  }
  const ReplayLine r = verdict(*bad, t.op);
  m.undo_to(mark);  // a failing line leaves no trace (and ends the replay: the memo is
                    // not read again)
  return r;
}

}  // namespace

template <int D>
ReplayReport replay(Mesh<D>& m, std::istream& trace, const ReplayOptions& opt) {
  return replay<D>(m, trace, opt, ReplayObserver<D>());
}

template <int D>
ReplayReport replay(Mesh<D>& m, std::istream& trace, const ReplayOptions& opt,
                    const ReplayObserver<D>& observe) {
  ReplayReport rep;
  rep.dimension = D;
  std::string text;
  auto next_line = [&] {
    while (std::getline(trace, text)) {
      ++rep.lines_read;
      if (!text.empty() && text.back() == '\r') text.pop_back();
      if (text.find_first_not_of(" \t") != std::string::npos) return true;  // not blank
    }
    return false;
  };
  // A failure before any line was applied: with reverse, the start is trivially back.
  auto fail = [&](ReplayLine r) {
    r.ok = false;
    rep.results.push_back(std::move(r));
    ++rep.verdicts;
    rep.first_failure = rep.results.size() - 1;
    rep.reversed = rep.restored = opt.reverse;
    return rep;
  };
  // The first non-blank line may be the header, which names the start mesh: judged
  // before anything else, since replaying against the wrong mesh explains nothing.
  bool pending = next_line();
  if (pending) {
    try {
      if (const std::optional<Header> h = read_header(text)) {
        rep.has_header = true;
        rep.header_vertices = h->vertices;
        rep.header_elements = h->elements;
        rep.header_sha256 = h->sha256;
        pending = false;
        if (const std::string why = start_mismatch(*h, m); !why.empty()) {
          rep.wrong_start = true;
          ReplayLine r = trace_failure("wrong_start_mesh", {}, why);
          r.line = rep.lines_read;
          r.hint = "replay the trace against the mesh it was written for";
          return fail(r);
        }
      }
    } catch (const Unreadable& e) {
      ReplayLine r;
      r.line = rep.lines_read;
      r.invariant = r.kind = "unreadable";
      r.message = e.what();
      return fail(r);
    }
  }
  if (opt.check_start) {
    CheckOptions copt;
    copt.world = false;  // a start deformed in world space is fine; material must be valid
    copt.max_examples = opt.max_examples;
    copt.element_name = opt.start_element_name;
    const CheckReport start = check_mesh(m, copt);
    if (!start.ok()) {
      rep.start_invalid = true;
      ReplayLine r = from_violation(start.violations.front(), m);
      r.message = "the starting mesh is invalid: " + r.message;
      return fail(r);
    }
  }
  // Only a reverse replay needs the start and the history. Without it, the journal is
  // emptied after every valid line (if it was empty to begin with: a caller's own
  // history before the replay stays undoable), so that it does not grow with the trace.
  std::optional<Mesh<D>> start;
  if (opt.reverse) start = m;
  const std::size_t start_mark = m.mark();
  const bool keep_history = opt.reverse || start_mark != 0;
  WorldWindingMemo memo;
  while (pending || next_line()) {
    pending = false;
    rep.results.push_back(replay_line(m, text, rep.lines_read, opt, observe, memo));
    ++rep.verdicts;
    if (!rep.results.back().ok) {
      rep.first_failure = rep.results.size() - 1;
      break;
    }
    if (!opt.keep_valid_lines && rep.results.back().kind.empty()) rep.results.pop_back();
    if (!keep_history) m.clear_journal();
  }
  if (opt.reverse) {
    m.undo_to(start_mark);
    rep.reversed = true;
    rep.restore_difference = m.first_difference(*start);
    rep.restored = rep.restore_difference.empty();
  }
  return rep;
}

namespace {
ReplayReport unreadable_file(const std::string& message) {
  ReplayReport rep;
  ReplayLine r;
  r.ok = false;
  r.invariant = "unreadable";
  r.kind = "unreadable";
  r.message = message;
  rep.results.push_back(r);
  rep.verdicts = 1;
  rep.first_failure = 0;
  return rep;
}
}  // namespace

template <int D>
ReplayReport replay_raw_dim(const io::RawMesh& raw, std::istream& trace, ReplayOptions opt,
                            ReplayFinal* final) {
  Mesh<D> m = to_mesh<D>(raw);
  if (!opt.start_element_name)
    opt.start_element_name = [&raw](EId e) { return io::cell_name(raw, e); };
  ReplayReport rep = replay(m, trace, opt);
  if (final) {
    final->dim = D;
    final->world.assign(static_cast<std::size_t>(m.vertex_slots()) * D, std::nan(""));
    final->material = final->world;
    final->alive.assign(m.vertex_slots(), 0);
    final->cells.clear();
    for (VId v = 0; v < m.vertex_slots(); ++v) {
      if (!m.vertex_alive(v)) continue;
      final->alive[v] = 1;
      for (int k = 0; k < D; ++k) {
        final->world[v * D + k] = m.world(v)[k];
        final->material[v * D + k] = m.material(v)[k];
      }
    }
    for (EId e = 0; e < m.element_slots(); ++e)
      if (m.element_alive(e))
        final->cells.insert(final->cells.end(), m.element(e).begin(), m.element(e).end());
  }
  return rep;
}

ReplayReport replay_raw(const io::RawMesh& raw, std::istream& trace, const ReplayOptions& opt,
                        ReplayFinal* final) {
  return raw.dim == 2 ? replay_raw_dim<2>(raw, trace, opt, final)
                      : replay_raw_dim<3>(raw, trace, opt, final);
}

ReplayReport replay_files(const std::string& mesh_path, const std::string& trace_path,
                          const ReplayOptions& opt) {
  io::RawMesh raw;
  try {
    raw = io::read_mesh(mesh_path);
  } catch (const io::IoError& e) {
    return unreadable_file(e.what());
  }
  std::ifstream trace(trace_path, std::ios::binary);
  if (!trace) return unreadable_file(trace_path + ": cannot open the trace");
  return replay_raw(raw, trace, opt);
}

template ReplayReport replay<2>(Mesh<2>&, std::istream&, const ReplayOptions&);
template ReplayReport replay<3>(Mesh<3>&, std::istream&, const ReplayOptions&);
template ReplayReport replay<2>(Mesh<2>&, std::istream&, const ReplayOptions&,
                                const ReplayObserver<2>&);
template ReplayReport replay<3>(Mesh<3>&, std::istream&, const ReplayOptions&,
                                const ReplayObserver<3>&);

}  // namespace revmesh
