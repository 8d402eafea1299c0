// TetGen .node/.ele files (read only). '#' starts a comment; the first point number (0 or 1)
// sets the numbering; attributes and boundary markers may be present or not. A 2D .node with
// 3-node elements gives triangles.
#include <limits>

#include "reference/io/io_common.hpp"

namespace revmesh::io::detail {

namespace {
constexpr std::int64_t kMaxCount = std::numeric_limits<std::int32_t>::max();
constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
}  // namespace

RawMesh read_tetgen(const std::string& node_file, const std::string& ele_file) {
  std::vector<double> xyz;
  std::int64_t nv = 0, first = 0;
  int dim = 0;
  {
    std::string buf = read_whole_file(node_file);
    Scanner sc(buf, node_file, '#');
    if (!sc.next_line()) fail_line(node_file, 1, "empty file");
    nv = sc.integer(0, kMaxCount, "point count");
    dim = static_cast<int>(sc.integer(2, 3, "dimension"));
    std::int64_t nattr = sc.integer(0, 1000, "attribute count");
    std::int64_t nbm = sc.integer(0, 1, "boundary marker flag");
    sc.expect_end_of_line();
    xyz.reserve(3 * reserve_cap(nv, sc.remaining_bytes() / 8));
    for (std::int64_t i = 0; i < nv; ++i) {
      if (!sc.next_line())
        sc.fail("unexpected end of file: expected " + std::to_string(nv) + " points, found " +
                std::to_string(i));
      std::int64_t idx = sc.integer(0, kMaxCount + 1, "point number");
      if (i == 0) {
        if (idx != 0 && idx != 1) sc.fail("first point number must be 0 or 1");
        first = idx;
      } else if (idx != first + i) {
        sc.fail("point number " + std::to_string(idx) + ", expected " + std::to_string(first + i));
      }
      for (int k = 0; k < dim; ++k) xyz.push_back(sc.real());
      if (dim == 2) xyz.push_back(0.0);
      for (std::int64_t a = 0; a < nattr; ++a) sc.real("attribute");
      for (std::int64_t b = 0; b < nbm; ++b) sc.integer(kMin, kMax, "boundary marker");
      sc.expect_end_of_line();
    }
    if (sc.next_line()) sc.fail("extra data after the last point");
  }
  std::vector<std::int32_t> tris, tets;
  CellNames names;  // TetGen's element numbers
  {
    std::string buf = read_whole_file(ele_file);
    Scanner sc(buf, ele_file, '#');
    if (!sc.next_line()) fail_line(ele_file, 1, "empty file");
    std::int64_t ne = sc.integer(0, kMaxCount, "element count");
    std::int64_t npe = sc.integer(3, 10, "nodes per element");
    if (npe != 3 && npe != 4 && npe != 6 && npe != 10)
      sc.fail("nodes per element must be 3, 4, 6 or 10");
    const int corners = npe == 3 || npe == 6 ? 3 : 4;
    if (corners == 4 && dim == 2) sc.fail("tetrahedra with a 2D .node file");
    std::int64_t nattr = 0;
    if (sc.has_token()) nattr = sc.integer(0, 1000, "attribute count");
    sc.expect_end_of_line();
    std::vector<std::int32_t>& out = corners == 4 ? tets : tris;
    out.reserve(corners * reserve_cap(ne, sc.remaining_bytes() / 8));
    for (std::int64_t i = 0; i < ne; ++i) {
      if (!sc.next_line())
        sc.fail("unexpected end of file: expected " + std::to_string(ne) + " elements, found " +
                std::to_string(i));
      std::string_view num = sc.token("element number");
      std::int64_t en = 0;
      if (parse_int64(num, en) != NumStatus::ok) sc.fail("invalid element number");
      for (int j = 0; j < npe; ++j) {
        std::string_view t = sc.token("node");
        std::int64_t id = 0;
        if (parse_int64(t, id) != NumStatus::ok || id < first || id >= first + nv)
          sc.fail("element " + std::to_string(en) + ": node '" + printable(t) + "' out of range [" +
                  std::to_string(first) + ", " + std::to_string(first + nv - 1) + "]");
        if (j < corners) out.push_back(static_cast<std::int32_t>(id - first));
      }
      (corners == 4 ? names.tets : names.tris).push_back(en);
      for (std::int64_t a = 0; a < nattr; ++a) sc.real("attribute");
      sc.expect_end_of_line();
    }
    if (sc.next_line()) sc.fail("extra data after the last element");
  }
  return finish_mesh(node_file, std::move(xyz), {}, std::move(tris), std::move(tets),
                     std::move(names));
}

}  // namespace revmesh::io::detail
