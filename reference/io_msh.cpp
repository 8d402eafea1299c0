// gmsh .msh files, versions 2.2 and 4.1 ASCII.
#include <algorithm>
#include <cmath>
#include <limits>

#include "reference/io_common.hpp"

namespace revmesh::io::detail {

namespace {

constexpr std::int64_t kMaxCount = std::numeric_limits<std::int32_t>::max();
constexpr std::int64_t kMaxTag = std::numeric_limits<std::int64_t>::max();

// Node tags (arbitrary, possibly sparse) to 0-based indices in file order.
class NodeMap {
 public:
  void add(std::int64_t tag, std::size_t line) {
    tags_.push_back(tag);
    lines_.push_back(static_cast<std::uint32_t>(std::min<std::size_t>(line, UINT32_MAX)));
  }
  std::size_t size() const { return built_ ? count_ : tags_.size(); }
  void build(const std::string& file) {
    std::int64_t max_tag = 0;
    for (std::int64_t t : tags_) max_tag = std::max(max_tag, t);
    std::size_t n = tags_.size();
    if (static_cast<std::uint64_t>(max_tag) <= 2 * static_cast<std::uint64_t>(n) + (1u << 20)) {
      dense_.assign(static_cast<std::size_t>(max_tag) + 1, -1);
      for (std::size_t i = 0; i < n; ++i) {
        std::int32_t& slot = dense_[static_cast<std::size_t>(tags_[i])];
        if (slot >= 0)
          fail_line(file, lines_[i],
                    "node tag " + std::to_string(tags_[i]) + " repeated (first on line " +
                        std::to_string(lines_[static_cast<std::size_t>(slot)]) + ")");
        slot = static_cast<std::int32_t>(i);
      }
    } else {
      sorted_.resize(n);
      for (std::size_t i = 0; i < n; ++i) sorted_[i] = {tags_[i], static_cast<std::int32_t>(i)};
      std::sort(sorted_.begin(), sorted_.end());
      for (std::size_t i = 1; i < n; ++i) {
        if (sorted_[i].first == sorted_[i - 1].first) {
          auto later = static_cast<std::size_t>(sorted_[i].second);
          auto first = static_cast<std::size_t>(sorted_[i - 1].second);
          fail_line(file, lines_[later],
                    "node tag " + std::to_string(tags_[later]) + " repeated (first on line " +
                        std::to_string(lines_[first]) + ")");
        }
      }
      use_sorted_ = true;
    }
    count_ = n;
    std::vector<std::int64_t>().swap(tags_);
    std::vector<std::uint32_t>().swap(lines_);
    built_ = true;
  }
  bool built() const { return built_; }
  // Index of a tag, or -1.
  std::int32_t find(std::int64_t tag) const {
    if (!use_sorted_) {
      if (tag < 0 || static_cast<std::uint64_t>(tag) >= dense_.size()) return -1;
      return dense_[static_cast<std::size_t>(tag)];
    }
    auto it = std::lower_bound(sorted_.begin(), sorted_.end(),
                               std::pair<std::int64_t, std::int32_t>{tag, -1});
    if (it == sorted_.end() || it->first != tag) return -1;
    return it->second;
  }

 private:
  std::vector<std::int64_t> tags_;
  std::vector<std::uint32_t> lines_;
  std::vector<std::int32_t> dense_;
  std::vector<std::pair<std::int64_t, std::int32_t>> sorted_;
  std::size_t count_ = 0;
  bool use_sorted_ = false;
  bool built_ = false;
};

// Nodes per element for the types we read or skip; 0 for unsupported types.
int nodes_of_type(std::int64_t type) {
  switch (type) {
    case 15:
      return 1;  // point
    case 1:
      return 2;  // line
    case 2:
      return 3;  // triangle
    case 4:
      return 4;  // tetrahedron
    default:
      return 0;
  }
}

class MshReader {
 public:
  MshReader(const std::string& file, const std::string& buf) : file_(file), sc_(buf, file) {}

  RawMesh read() {
    bool have_format = false, have_elements = false;
    while (sc_.next_line()) {
      std::string_view tok = sc_.token();
      if (tok.empty() || tok[0] != '$')
        sc_.fail("expected a section header like $Nodes, found '" + printable(tok) + "'");
      std::string_view name = tok.substr(1);
      if (!have_format && name != "MeshFormat")
        sc_.fail("not a gmsh file: expected $MeshFormat, found '" + printable(tok) + "'");
      if (name == "MeshFormat") {
        if (have_format) sc_.fail("repeated $MeshFormat");
        read_format();
        have_format = true;
      } else if (name == "Nodes") {
        if (nodes_.built()) sc_.fail("repeated $Nodes section");
        if (version_ == 2)
          read_nodes_22();
        else
          read_nodes_41();
        nodes_.build(file_);
      } else if (name == "Elements") {
        if (!nodes_.built()) sc_.fail("$Elements before $Nodes");
        if (have_elements) sc_.fail("repeated $Elements section");
        if (version_ == 2)
          read_elements_22();
        else
          read_elements_41();
        have_elements = true;
      } else if (name == "NodeData") {
        read_node_data();
      } else if (name.substr(0, 3) == "End") {
        sc_.fail("unexpected '" + printable(tok) + "'");
      } else {
        skip_section(name);
      }
    }
    if (!have_format) fail_line(file_, 1, "empty file");
    if (!nodes_.built()) fail_file(file_, "no $Nodes section");
    if (!have_elements) fail_file(file_, "no $Elements section");
    return finish_mesh(file_, std::move(xyz_), std::move(material_), std::move(tris_),
                       std::move(tets_));
  }

 private:
  void expect_end(std::string_view name) {
    if (!sc_.next_line()) sc_.fail("unexpected end of file, expected $End" + std::string(name));
    std::string_view tok = sc_.token();
    if (tok.size() != name.size() + 4 || tok.substr(0, 4) != "$End" || tok.substr(4) != name)
      sc_.fail("expected $End" + std::string(name) + ", found '" + printable(tok) + "'");
    sc_.expect_end_of_line();
  }

  void need_line(const char* section) {
    if (!sc_.next_line()) sc_.fail(std::string("unexpected end of file in $") + section);
  }

  void skip_section(std::string_view name) {
    std::size_t start = sc_.line();
    std::string end = "$End" + std::string(name);
    while (sc_.next_line()) {
      if (sc_.token() == end) return;
    }
    fail_line(file_, start, "section $" + printable(name) + " has no " + printable(end));
  }

  void read_format() {
    if (!sc_.next_line()) sc_.fail("unexpected end of file in $MeshFormat");
    std::string_view ver = sc_.token("version");
    std::int64_t file_type = sc_.integer(0, 1, "file-type");
    std::int64_t data_size = sc_.integer(0, 64, "data-size");
    if (file_type == 1) sc_.fail("binary msh not supported");
    if (ver == "2" || ver == "2.0" || ver == "2.1" || ver == "2.2")
      version_ = 2;
    else if (ver == "4.1")
      version_ = 41;
    else
      sc_.fail("msh version " + printable(ver) + " not supported (2.2 and 4.1 ASCII are)");
    if (data_size != 8) sc_.fail("data-size must be 8");
    sc_.expect_end_of_line();
    expect_end("MeshFormat");
  }

  void add_node(std::int64_t tag, std::size_t dim_params) {
    double x = sc_.real(), y = sc_.real(), z = sc_.real();
    for (std::size_t k = 0; k < dim_params; ++k) sc_.real("parametric coordinate");
    sc_.expect_end_of_line();
    xyz_.push_back(x);
    xyz_.push_back(y);
    xyz_.push_back(z);
    nodes_.add(tag, sc_.line());
  }

  void read_nodes_22() {
    need_line("Nodes");
    std::int64_t n = sc_.integer(0, kMaxCount, "node count");
    sc_.expect_end_of_line();
    xyz_.reserve(3 * reserve_cap(n, sc_.remaining_bytes() / 8));
    for (std::int64_t i = 0; i < n; ++i) {
      need_line("Nodes");
      std::int64_t tag = sc_.integer(0, kMaxTag, "node tag");
      add_node(tag, 0);
    }
    expect_end("Nodes");
  }

  void read_nodes_41() {
    need_line("Nodes");
    std::int64_t blocks = sc_.integer(0, kMaxCount, "entity block count");
    std::int64_t n = sc_.integer(0, kMaxCount, "node count");
    std::int64_t min_tag = sc_.integer(0, kMaxTag, "minimum node tag");
    std::int64_t max_tag = sc_.integer(0, kMaxTag, "maximum node tag");
    sc_.expect_end_of_line();
    std::size_t header_line = sc_.line();
    xyz_.reserve(3 * reserve_cap(n, sc_.remaining_bytes() / 8));
    std::vector<std::int64_t> block_tags;
    std::int64_t total = 0;
    for (std::int64_t b = 0; b < blocks; ++b) {
      need_line("Nodes");
      std::int64_t edim = sc_.integer(0, 3, "entity dimension");
      sc_.integer(0, kMaxTag, "entity tag");
      std::int64_t param = sc_.integer(0, 1, "parametric flag");
      std::int64_t k = sc_.integer(0, kMaxCount, "nodes in block");
      sc_.expect_end_of_line();
      if (k > n - total) sc_.fail("more nodes in blocks than the header's " + std::to_string(n));
      total += k;
      block_tags.clear();
      block_tags.reserve(reserve_cap(k, sc_.remaining_bytes() / 2));
      for (std::int64_t i = 0; i < k; ++i) {
        std::int64_t tag = sc_.any_integer(0, kMaxTag, "node tag");
        if (tag < min_tag || tag > max_tag)
          sc_.fail("node tag " + std::to_string(tag) + " outside the header's range [" +
                   std::to_string(min_tag) + ", " + std::to_string(max_tag) + "]");
        block_tags.push_back(tag);
      }
      sc_.expect_end_of_line();
      for (std::int64_t i = 0; i < k; ++i) {
        need_line("Nodes");
        add_node(block_tags[static_cast<std::size_t>(i)],
                 param ? static_cast<std::size_t>(edim) : 0);
      }
    }
    if (total != n)
      fail_line(
          file_, header_line,
          "header says " + std::to_string(n) + " nodes, blocks hold " + std::to_string(total));
    expect_end("Nodes");
  }

  // Reads the node tags of one element (type already known) and stores it.
  void add_element(std::int64_t tag, std::int64_t type, int nn) {
    std::int32_t ids[4];
    for (int j = 0; j < nn; ++j) {
      std::int64_t nt = sc_.integer(0, kMaxTag, "node tag");
      std::int32_t id = nodes_.find(nt);
      if (id < 0)
        sc_.fail("element " + std::to_string(tag) + ": node tag " + std::to_string(nt) +
                 " does not exist");
      ids[j] = id;
    }
    sc_.expect_end_of_line();
    if (type == 2) tris_.insert(tris_.end(), ids, ids + 3);
    if (type == 4) tets_.insert(tets_.end(), ids, ids + 4);
  }

  void check_cell_count() {
    if (tris_.size() / 3 + tets_.size() / 4 > static_cast<std::size_t>(kMaxCount))
      sc_.fail("too many elements");
  }

  void read_elements_22() {
    need_line("Elements");
    std::int64_t m = sc_.integer(0, kMaxCount, "element count");
    sc_.expect_end_of_line();
    tets_.reserve(4 * reserve_cap(m, sc_.remaining_bytes() / 16));
    for (std::int64_t i = 0; i < m; ++i) {
      need_line("Elements");
      std::int64_t tag = sc_.integer(0, kMaxTag, "element tag");
      std::int64_t type = sc_.integer(0, 1000, "element type");
      int nn = nodes_of_type(type);
      if (nn == 0)
        sc_.fail("element " + std::to_string(tag) + ": element type " + std::to_string(type) +
                 " not supported (2 triangle, 4 tetrahedron; 1, 15 skipped)");
      std::int64_t ntags = sc_.integer(0, 1000, "number of tags");
      for (std::int64_t t = 0; t < ntags; ++t) sc_.token("tag");
      add_element(tag, type, nn);
    }
    check_cell_count();
    expect_end("Elements");
  }

  void read_elements_41() {
    need_line("Elements");
    std::int64_t blocks = sc_.integer(0, kMaxCount, "entity block count");
    std::int64_t m = sc_.integer(0, kMaxCount, "element count");
    sc_.integer(0, kMaxTag, "minimum element tag");
    sc_.integer(0, kMaxTag, "maximum element tag");
    sc_.expect_end_of_line();
    std::size_t header_line = sc_.line();
    tets_.reserve(4 * reserve_cap(m, sc_.remaining_bytes() / 16));
    std::int64_t total = 0;
    for (std::int64_t b = 0; b < blocks; ++b) {
      need_line("Elements");
      sc_.integer(0, 3, "entity dimension");
      sc_.integer(0, kMaxTag, "entity tag");
      std::int64_t type = sc_.integer(0, 1000, "element type");
      std::int64_t k = sc_.integer(0, kMaxCount, "elements in block");
      sc_.expect_end_of_line();
      int nn = nodes_of_type(type);
      if (nn == 0)
        sc_.fail("element type " + std::to_string(type) +
                 " not supported (2 triangle, 4 tetrahedron; 1, 15 skipped)");
      if (k > m - total) sc_.fail("more elements in blocks than the header's " + std::to_string(m));
      total += k;
      for (std::int64_t i = 0; i < k; ++i) {
        need_line("Elements");
        std::int64_t tag = sc_.integer(0, kMaxTag, "element tag");
        add_element(tag, type, nn);
      }
    }
    if (total != m)
      fail_line(
          file_, header_line,
          "header says " + std::to_string(m) + " elements, blocks hold " + std::to_string(total));
    check_cell_count();
    expect_end("Elements");
  }

  // $NodeData "material" with 3 components is read as material positions; other views skipped.
  void read_node_data() {
    need_line("NodeData");
    std::int64_t nstr = sc_.integer(0, 1000, "string tag count");
    sc_.expect_end_of_line();
    std::string_view name;
    for (std::int64_t i = 0; i < nstr; ++i) {
      need_line("NodeData");
      std::string_view s = sc_.rest_of_line();
      if (i == 0) name = s;
    }
    if (name.size() >= 2 && name.front() == '"' && name.back() == '"')
      name = name.substr(1, name.size() - 2);
    if (name != "material") {
      skip_section("NodeData");
      return;
    }
    if (!material_.empty()) sc_.fail("repeated material $NodeData");
    need_line("NodeData");
    std::int64_t nreal = sc_.integer(0, 1000, "real tag count");
    sc_.expect_end_of_line();
    for (std::int64_t i = 0; i < nreal; ++i) {
      need_line("NodeData");
      sc_.real("real tag");
      sc_.expect_end_of_line();
    }
    need_line("NodeData");
    std::int64_t nint = sc_.integer(3, 1000, "integer tag count");
    sc_.expect_end_of_line();
    std::int64_t comps = 0, count = 0;
    for (std::int64_t i = 0; i < nint; ++i) {
      need_line("NodeData");
      std::int64_t v = sc_.integer(0, kMaxTag, "integer tag");
      sc_.expect_end_of_line();
      if (i == 1) comps = v;
      if (i == 2) count = v;
    }
    if (comps != 3) sc_.fail("material $NodeData must have 3 components");
    if (!nodes_.built()) sc_.fail("$NodeData before $Nodes");
    std::size_t nv = nodes_.size();
    if (count != static_cast<std::int64_t>(nv))
      sc_.fail("material $NodeData must give all " + std::to_string(nv) + " nodes");
    material_.assign(3 * nv, 0.0);
    std::vector<char> seen(nv, 0);
    for (std::int64_t i = 0; i < count; ++i) {
      need_line("NodeData");
      std::int64_t tag = sc_.integer(0, kMaxTag, "node tag");
      std::int32_t id = nodes_.find(tag);
      if (id < 0) sc_.fail("material: node tag " + std::to_string(tag) + " does not exist");
      if (seen[static_cast<std::size_t>(id)])
        sc_.fail("material: node tag " + std::to_string(tag) + " repeated");
      seen[static_cast<std::size_t>(id)] = 1;
      for (int k = 0; k < 3; ++k)
        material_[3 * static_cast<std::size_t>(id) + k] = sc_.real("material coordinate");
      sc_.expect_end_of_line();
    }
    expect_end("NodeData");
  }

  const std::string& file_;
  Scanner sc_;
  int version_ = 0;
  NodeMap nodes_;
  std::vector<double> xyz_, material_;
  std::vector<std::int32_t> tris_, tets_;
};

void append_xyz(std::string& s, const RawMesh& m, const std::vector<double>& v, std::size_t i) {
  const int d = m.dim;
  append_double(s, v[d * i]);
  s += ' ';
  append_double(s, v[d * i + 1]);
  s += ' ';
  append_double(s, d == 3 ? v[d * i + 2] : 0.0);
}

}  // namespace

RawMesh read_msh(const std::string& file, const std::string& buf) {
  return MshReader(file, buf).read();
}

std::string write_msh(const RawMesh& m, MshVersion v) {
  const std::size_t nv = m.num_vertices(), nc = m.num_cells();
  const int d = m.dim, k = m.dim + 1, type = m.dim == 3 ? 4 : 2;
  std::string s;
  s.reserve(64 + nv * 80 + nc * 40);
  if (v == MshVersion::v22) {
    s += "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n";
    append_int(s, static_cast<std::int64_t>(nv));
    s += '\n';
    for (std::size_t i = 0; i < nv; ++i) {
      append_int(s, static_cast<std::int64_t>(i + 1));
      s += ' ';
      append_xyz(s, m, m.world, i);
      s += '\n';
    }
    s += "$EndNodes\n$Elements\n";
    append_int(s, static_cast<std::int64_t>(nc));
    s += '\n';
    for (std::size_t c = 0; c < nc; ++c) {
      append_int(s, static_cast<std::int64_t>(c + 1));
      s += type == 4 ? " 4 2 1 1" : " 2 2 1 1";
      for (int j = 0; j < k; ++j) {
        s += ' ';
        append_int(s, m.cells[k * c + j] + 1);
      }
      s += '\n';
    }
    s += "$EndElements\n";
  } else {
    // One entity (surface or volume 1) holding every node and element.
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (std::size_t i = 0; i < nv; ++i) {
      for (int j = 0; j < d; ++j) {
        double x = m.world[d * i + j];
        if (i == 0 || x < lo[j]) lo[j] = x;
        if (i == 0 || x > hi[j]) hi[j] = x;
      }
    }
    s += "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Entities\n";
    s += d == 3 ? "0 0 0 1\n1" : "0 0 1 0\n1";
    for (double x : lo) {
      s += ' ';
      append_double(s, x);
    }
    for (double x : hi) {
      s += ' ';
      append_double(s, x);
    }
    s += " 0 0\n$EndEntities\n$Nodes\n";
    std::string dim_tag = std::to_string(d) + " 1 ";
    if (nv == 0) {
      s += "0 0 0 0\n";
    } else {
      s += "1 " + std::to_string(nv) + " 1 " + std::to_string(nv) + "\n";
      s += dim_tag + "0 " + std::to_string(nv) + "\n";
      for (std::size_t i = 0; i < nv; ++i) {
        append_int(s, static_cast<std::int64_t>(i + 1));
        s += '\n';
      }
      for (std::size_t i = 0; i < nv; ++i) {
        append_xyz(s, m, m.world, i);
        s += '\n';
      }
    }
    s += "$EndNodes\n$Elements\n";
    if (nc == 0) {
      s += "0 0 0 0\n";
    } else {
      s += "1 " + std::to_string(nc) + " 1 " + std::to_string(nc) + "\n";
      s += dim_tag + std::to_string(type) + " " + std::to_string(nc) + "\n";
      for (std::size_t c = 0; c < nc; ++c) {
        append_int(s, static_cast<std::int64_t>(c + 1));
        for (int j = 0; j < k; ++j) {
          s += ' ';
          append_int(s, m.cells[k * c + j] + 1);
        }
        s += '\n';
      }
    }
    s += "$EndElements\n";
  }
  if (!m.material.empty()) {
    s += "$NodeData\n1\n\"material\"\n1\n0\n3\n0\n3\n";
    append_int(s, static_cast<std::int64_t>(nv));
    s += '\n';
    for (std::size_t i = 0; i < nv; ++i) {
      append_int(s, static_cast<std::int64_t>(i + 1));
      s += ' ';
      append_xyz(s, m, m.material, i);
      s += '\n';
    }
    s += "$EndNodeData\n";
  }
  return s;
}

}  // namespace revmesh::io::detail
