// gmsh .msh files, versions 2.2 and 4.1: ASCII and binary read, ASCII written.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "reference/io/io_common.hpp"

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
                       std::move(tets_), std::move(names_));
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
    if (file_type == 1) sc_.fail("binary msh: the format line must read 'VERSION 1 8'");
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
    if (type == 2) tris_.insert(tris_.end(), ids, ids + 3), names_.tris.push_back(tag);
    if (type == 4) tets_.insert(tets_.end(), ids, ids + 4), names_.tets.push_back(tag);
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
  CellNames names_;  // element tags
};

void append_xyz(std::string& s, const RawMesh& m, const std::vector<double>& v, std::size_t i) {
  const int d = m.dim;
  append_double(s, v[d * i]);
  s += ' ';
  append_double(s, v[d * i + 1]);
  s += ' ';
  append_double(s, d == 3 ? v[d * i + 2] : 0.0);
}

// Binary .msh (gmsh -bin, meshio's default): the same sections, whose headers and
// $End lines are text and whose contents are binary, in the byte order announced by the
// int 1 that follows the format line. 2.2: int32 tags, counts as text; 4.1: size_t (8
// bytes) counts and tags, int32 entity fields; $NodeData: text tags, then int32 tag and
// doubles per node.
class BinaryMshReader {
 public:
  BinaryMshReader(const std::string& file, std::string_view buf) : file_(file), buf_(buf) {}

  RawMesh read() {
    if (text_line() != "$MeshFormat") fail("not a gmsh file: expected $MeshFormat");
    {
      const std::string_view f = text_line();
      if (f.substr(0, 4) == "4.1 ")
        version_ = 41;
      else if (f.substr(0, 4) == "2.2 ")
        version_ = 2;
      else
        fail("msh version '" + printable(f) + "' not supported (2.2 and 4.1 are)");
      if (f.substr(4) != "1 8") fail("binary msh needs data-size 8 (found '" + printable(f) + "')");
      const std::uint32_t one = get<std::uint32_t>("the byte-order int");
      if (one == 0x01000000u)
        swap_ = true;
      else if (one != 1)
        fail("the int after the format line must be 1 (byte order)");
      expect_end("MeshFormat");
    }
    bool have_elements = false;
    while (true) {
      skip_blank();
      if (pos_ >= buf_.size()) break;
      const std::string_view tok = text_line();
      if (tok.empty() || tok[0] != '$') fail("expected a section header like $Nodes");
      const std::string_view name = tok.substr(1);
      if (name == "Nodes") {
        if (nodes_.built()) fail("repeated $Nodes section");
        version_ == 2 ? nodes_22() : nodes_41();
        nodes_.build(file_);
        expect_end("Nodes");
      } else if (name == "Elements") {
        if (!nodes_.built()) fail("$Elements before $Nodes");
        if (have_elements) fail("repeated $Elements section");
        version_ == 2 ? elements_22() : elements_41();
        have_elements = true;
        expect_end("Elements");
      } else if (name == "Entities" && version_ == 41) {
        entities_41();
        expect_end("Entities");
      } else if (name == "NodeData") {
        node_data();
      } else if (name.substr(0, 3) == "End" || name == "MeshFormat") {
        fail("unexpected '" + printable(tok) + "'");
      } else {
        skip_section(name);
      }
    }
    if (!nodes_.built()) fail_file(file_, "no $Nodes section");
    if (!have_elements) fail_file(file_, "no $Elements section");
    if (tris_.size() / 3 + tets_.size() / 4 > static_cast<std::size_t>(kMaxCount))
      fail_file(file_, "too many elements");
    return finish_mesh(file_, std::move(xyz_), std::move(material_), std::move(tris_),
                       std::move(tets_), std::move(names_));
  }

 private:
  // At the start of the text line or the binary value being read.
  [[noreturn]] void fail(std::string_view msg) { fail_line(file_, line_at(at_), msg); }
  std::size_t line_at(std::size_t p) {
    p = std::min(p, buf_.size());
    if (p < counted_) counted_ = 0, line_ = 1;
    line_ += static_cast<std::size_t>(std::count(buf_.begin() + counted_, buf_.begin() + p, '\n'));
    counted_ = p;
    return line_;
  }

  // A text line (header, count or tag), trimmed.
  std::string_view text_line() {
    at_ = pos_;
    const std::size_t e = std::min(buf_.find('\n', pos_), buf_.size());
    std::string_view l = buf_.substr(pos_, e - pos_);
    pos_ = std::min(e + 1, buf_.size());
    while (!l.empty() && (l.back() == '\r' || l.back() == ' ' || l.back() == '\t'))
      l.remove_suffix(1);
    while (!l.empty() && (l.front() == ' ' || l.front() == '\t')) l.remove_prefix(1);
    return l;
  }
  void skip_blank() {
    while (pos_ < buf_.size() && (buf_[pos_] == '\n' || buf_[pos_] == '\r' || buf_[pos_] == ' '))
      ++pos_;
  }
  // The line break after binary data, then $EndNAME.
  void expect_end(std::string_view name) {
    skip_blank();
    if (pos_ >= buf_.size()) fail("unexpected end of file, expected $End" + std::string(name));
    const std::string_view tok = text_line();
    if (tok.size() != name.size() + 4 || tok.substr(0, 4) != "$End" || tok.substr(4) != name)
      fail("expected $End" + std::string(name) + ", found '" + printable(tok) + "'");
  }
  void skip_section(std::string_view name) {
    const std::string end = "\n$End" + std::string(name);
    std::size_t at = pos_ == 0 ? std::string_view::npos : buf_.find(end, pos_ - 1);
    if (at == std::string_view::npos)
      fail("section $" + printable(name) + " has no $End" + printable(name));
    pos_ = at + 1;
    text_line();
  }
  std::int64_t text_int(std::int64_t lo, std::int64_t hi, const char* what) {
    const std::string_view t = text_line();
    std::int64_t v = 0;
    if (parse_int64(t, v) != NumStatus::ok || v < lo || v > hi)
      fail(std::string("invalid ") + what + " '" + printable(t) + "'");
    return v;
  }

  template <class T>
  T get(const char* what) {
    at_ = pos_;
    if (buf_.size() - pos_ < sizeof(T))
      fail(std::string("unexpected end of file, expected ") + what);
    unsigned char b[sizeof(T)];
    std::memcpy(b, buf_.data() + pos_, sizeof(T));
    if (swap_) std::reverse(b, b + sizeof(T));
    T v;
    std::memcpy(&v, b, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::int64_t get_int(std::int64_t lo, std::int64_t hi, const char* what) {
    const std::int64_t v = get<std::int32_t>(what);
    if (v < lo || v > hi) fail(std::string("invalid ") + what + " " + std::to_string(v));
    return v;
  }
  std::int64_t get_size(std::int64_t lo, std::int64_t hi, const char* what) {
    const std::uint64_t u = get<std::uint64_t>(what);
    if (u > static_cast<std::uint64_t>(hi) || static_cast<std::int64_t>(u) < lo)
      fail(std::string("invalid ") + what + " " + std::to_string(u));
    return static_cast<std::int64_t>(u);
  }
  double get_real(const char* what) {
    const double d = get<double>(what);
    if (!std::isfinite(d)) fail(std::string("NaN or infinite ") + what);
    return d;
  }
  // Fails unless at least n more records of `bytes` each can follow.
  void room(std::int64_t n, std::size_t bytes) {
    if (n < 0 ||
        static_cast<std::uint64_t>(n) > (buf_.size() - pos_) / std::max<std::size_t>(bytes, 1))
      fail("binary data truncated");
  }

  void node(std::int64_t tag) {
    for (int k = 0; k < 3; ++k) xyz_.push_back(get_real("coordinate"));
    nodes_.add(tag, line_at(pos_));
  }
  void nodes_22() {
    const std::int64_t n = text_int(0, kMaxCount, "node count");
    room(n, 28);
    xyz_.reserve(3 * static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i)
      node(get_int(0, std::numeric_limits<std::int32_t>::max(), "node tag"));
  }
  void nodes_41() {
    const std::int64_t blocks = get_size(0, kMaxCount, "entity block count");
    const std::int64_t n = get_size(0, kMaxCount, "node count");
    const std::int64_t lo = get_size(0, kMaxTag, "minimum node tag");
    const std::int64_t hi = get_size(0, kMaxTag, "maximum node tag");
    room(n, 32);
    xyz_.reserve(3 * static_cast<std::size_t>(n));
    std::int64_t total = 0;
    std::vector<std::int64_t> tags;
    for (std::int64_t b = 0; b < blocks; ++b) {
      const std::int64_t edim = get_int(0, 3, "entity dimension");
      get_int(std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max(),
              "entity tag");
      const std::int64_t param = get_int(0, 1, "parametric flag");
      const std::int64_t k = get_size(0, kMaxCount, "nodes in block");
      if (k > n - total) fail("more nodes in blocks than the header's " + std::to_string(n));
      total += k;
      room(k, 32);
      tags.clear();
      for (std::int64_t i = 0; i < k; ++i) {
        const std::int64_t t = get_size(0, kMaxTag, "node tag");
        if (t < lo || t > hi) fail("node tag " + std::to_string(t) + " outside the header's range");
        tags.push_back(t);
      }
      for (std::int64_t i = 0; i < k; ++i) {
        node(tags[static_cast<std::size_t>(i)]);
        for (std::int64_t p = 0; p < (param ? edim : 0); ++p) get_real("parametric coordinate");
      }
    }
    if (total != n)
      fail("header says " + std::to_string(n) + " nodes, blocks hold " + std::to_string(total));
  }
  void element(std::int64_t tag, std::int64_t type, int nn, bool size_t_tags) {
    std::int32_t ids[4];
    for (int j = 0; j < nn; ++j) {
      const std::int64_t nt =
          size_t_tags ? get_size(0, kMaxTag, "node tag")
                      : get_int(0, std::numeric_limits<std::int32_t>::max(), "node tag");
      const std::int32_t id = nodes_.find(nt);
      if (id < 0)
        fail("element " + std::to_string(tag) + ": node tag " + std::to_string(nt) +
             " does not exist");
      ids[j] = id;
    }
    if (type == 2) tris_.insert(tris_.end(), ids, ids + 3), names_.tris.push_back(tag);
    if (type == 4) tets_.insert(tets_.end(), ids, ids + 4), names_.tets.push_back(tag);
  }
  void elements_22() {
    const std::int64_t m = text_int(0, kMaxCount, "element count");
    std::int64_t done = 0;
    while (done < m) {
      const std::int64_t type = get_int(0, 1000, "element type");
      const std::int64_t k = get_int(1, m - done, "elements in block");
      const std::int64_t ntags = get_int(0, 1000, "number of tags");
      const int nn = nodes_of_type(type);
      if (nn == 0)
        fail("element type " + std::to_string(type) +
             " not supported (2 triangle, 4 tetrahedron; 1, 15 skipped)");
      room(k, 4 * static_cast<std::size_t>(1 + ntags + nn));
      for (std::int64_t i = 0; i < k; ++i) {
        const std::int64_t tag =
            get_int(0, std::numeric_limits<std::int32_t>::max(), "element tag");
        for (std::int64_t t = 0; t < ntags; ++t) get<std::int32_t>("tag");
        element(tag, type, nn, false);
      }
      done += k;
    }
  }
  void elements_41() {
    const std::int64_t blocks = get_size(0, kMaxCount, "entity block count");
    const std::int64_t m = get_size(0, kMaxCount, "element count");
    get_size(0, kMaxTag, "minimum element tag");
    get_size(0, kMaxTag, "maximum element tag");
    std::int64_t total = 0;
    for (std::int64_t b = 0; b < blocks; ++b) {
      get_int(0, 3, "entity dimension");
      get_int(std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max(),
              "entity tag");
      const std::int64_t type = get_int(0, 1000, "element type");
      const std::int64_t k = get_size(0, kMaxCount, "elements in block");
      const int nn = nodes_of_type(type);
      if (nn == 0)
        fail("element type " + std::to_string(type) +
             " not supported (2 triangle, 4 tetrahedron; 1, 15 skipped)");
      if (k > m - total) fail("more elements in blocks than the header's " + std::to_string(m));
      total += k;
      room(k, 8 * static_cast<std::size_t>(1 + nn));
      for (std::int64_t i = 0; i < k; ++i)
        element(get_size(0, kMaxTag, "element tag"), type, nn, true);
    }
    if (total != m)
      fail("header says " + std::to_string(m) + " elements, blocks hold " + std::to_string(total));
  }
  // Skipped, but read: points, curves, surfaces, volumes with their bounding boxes,
  // physical tags and bounding entities.
  void entities_41() {
    std::int64_t count[4];
    for (auto& c : count) c = get_size(0, kMaxCount, "entity count");
    for (int d = 0; d < 4; ++d) {
      room(count[d], 4 + 24);
      for (std::int64_t i = 0; i < count[d]; ++i) {
        get<std::int32_t>("entity tag");
        for (int k = 0; k < (d == 0 ? 3 : 6); ++k) get<double>("bounding box");
        const std::int64_t phys = get_size(0, kMaxCount, "physical tag count");
        room(phys, 4);
        pos_ += 4 * static_cast<std::size_t>(phys);
        if (d == 0) continue;
        const std::int64_t bound = get_size(0, kMaxCount, "bounding entity count");
        room(bound, 4);
        pos_ += 4 * static_cast<std::size_t>(bound);
      }
    }
  }
  // $NodeData: the text tags (as in ASCII files), then binary values. A "material" view
  // with 3 components gives the material positions; other views are skipped.
  void node_data() {
    const std::int64_t nstr = text_int(0, 1000, "string tag count");
    std::string_view name;
    for (std::int64_t i = 0; i < nstr; ++i) {
      const std::string_view t = text_line();
      if (i == 0) name = t;
    }
    if (name.size() >= 2 && name.front() == '"' && name.back() == '"')
      name = name.substr(1, name.size() - 2);
    const std::int64_t nreal = text_int(0, 1000, "real tag count");
    for (std::int64_t i = 0; i < nreal; ++i) text_line();
    const std::int64_t nint = text_int(3, 1000, "integer tag count");
    std::int64_t comps = 0, count = 0;
    for (std::int64_t i = 0; i < nint; ++i) {
      const std::int64_t v = text_int(0, kMaxTag, "integer tag");
      if (i == 1) comps = v;
      if (i == 2) count = v;
    }
    if (comps < 1 || comps > 9) fail("invalid component count " + std::to_string(comps));
    const bool material = name == "material";
    if (material) {
      if (!material_.empty()) fail("repeated material $NodeData");
      if (comps != 3) fail("material $NodeData must have 3 components");
      if (!nodes_.built()) fail("$NodeData before $Nodes");
      if (count != static_cast<std::int64_t>(nodes_.size()))
        fail("material $NodeData must give all " + std::to_string(nodes_.size()) + " nodes");
      material_.assign(3 * nodes_.size(), 0.0);
    }
    room(count, 4 + 8 * static_cast<std::size_t>(comps));
    std::vector<char> seen(material ? nodes_.size() : 0, 0);
    for (std::int64_t i = 0; i < count; ++i) {
      const std::int64_t tag = get<std::int32_t>("node tag");
      if (!material) {
        pos_ += 8 * static_cast<std::size_t>(comps);
        continue;
      }
      const std::int32_t id = nodes_.find(tag);
      if (id < 0) fail("material: node tag " + std::to_string(tag) + " does not exist");
      if (seen[static_cast<std::size_t>(id)])
        fail("material: node tag " + std::to_string(tag) + " repeated");
      seen[static_cast<std::size_t>(id)] = 1;
      for (int k = 0; k < 3; ++k)
        material_[3 * static_cast<std::size_t>(id) + k] = get_real("material coordinate");
    }
    expect_end("NodeData");
  }

  const std::string& file_;
  std::string_view buf_;
  std::size_t pos_ = 0, at_ = 0, counted_ = 0, line_ = 1;
  bool swap_ = false;
  int version_ = 0;
  NodeMap nodes_;
  std::vector<double> xyz_, material_;
  std::vector<std::int32_t> tris_, tets_;
  CellNames names_;
};

// Binary iff the format line's file-type is 1.
bool is_binary_msh(std::string_view buf) {
  std::size_t a = buf.find('\n');
  if (a == std::string_view::npos) return false;
  std::size_t b = buf.find('\n', a + 1);
  std::string_view f = buf.substr(a + 1, (b == std::string_view::npos ? buf.size() : b) - a - 1);
  const std::size_t sp = f.find(' ');
  return sp != std::string_view::npos && f.substr(sp + 1, 1) == "1";
}

}  // namespace

RawMesh read_msh(const std::string& file, const std::string& buf) {
  if (is_binary_msh(buf)) return BinaryMshReader(file, buf).read();
  return MshReader(file, buf).read();
}

// Streamed into `out`: a file sink writes each chunk out as it fills.
void write_msh(const RawMesh& m, MshVersion v, TextSink& out) {
  const std::size_t nv = m.num_vertices(), nc = m.num_cells();
  const int d = m.dim, k = m.dim + 1, type = m.dim == 3 ? 4 : 2;
  std::string& s = out.buf;
  s.reserve(std::min<std::size_t>(64 + nv * 80 + nc * 40, 2 * TextSink::kChunk));
  if (v == MshVersion::v22) {
    s += "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n";
    append_int(s, static_cast<std::int64_t>(nv));
    s += '\n';
    for (std::size_t i = 0; i < nv; ++i) {
      append_int(s, static_cast<std::int64_t>(i + 1));
      s += ' ';
      append_xyz(s, m, m.world, i);
      s += '\n';
      out.maybe_drain();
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
      out.maybe_drain();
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
        out.maybe_drain();
      }
      for (std::size_t i = 0; i < nv; ++i) {
        append_xyz(s, m, m.world, i);
        s += '\n';
        out.maybe_drain();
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
        out.maybe_drain();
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
      out.maybe_drain();
    }
    s += "$EndNodeData\n";
  }
  // Extra fields: one $NodeData / $ElementData view each (gmsh: 1, 3 or 9 components).
  auto view = [&](const RawMesh::Field& f, const char* section, std::size_t n) {
    s += std::string("$") + section + "\n1\n\"" + f.name + "\"\n1\n0\n3\n0\n";
    append_int(s, f.components);
    s += '\n';
    append_int(s, static_cast<std::int64_t>(n));
    s += '\n';
    for (std::size_t i = 0; i < n; ++i) {
      append_int(s, static_cast<std::int64_t>(i + 1));
      for (int c = 0; c < f.components; ++c) {
        s += ' ';
        append_double(s, f.values[i * f.components + c]);
      }
      s += '\n';
      out.maybe_drain();
    }
    s += std::string("$End") + section + "\n";
  };
  for (const RawMesh::Field& f : m.point_fields) view(f, "NodeData", nv);
  for (const RawMesh::Field& f : m.cell_fields) view(f, "ElementData", nc);
}

}  // namespace revmesh::io::detail
