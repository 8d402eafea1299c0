// Legacy VTK files (.vtk), DATASET UNSTRUCTURED_GRID, ASCII and BINARY (read only).
//
// The layout: "# vtk DataFile Version X.Y", a title line, ASCII or BINARY, the dataset
// line, then sections: POINTS n type; CELLS (before version 5: n size, then per cell its
// vertex count and ids; from 5.1: nOffsets nConnectivity, then OFFSETS and CONNECTIVITY
// arrays); CELL_TYPES n; POINT_DATA / CELL_DATA n with SCALARS, VECTORS, NORMALS,
// TENSORS, FIELD, ... arrays; FIELD and METADATA blocks. BINARY data is big-endian and
// follows its keyword line directly. A point array named `material` with 3 (or 2)
// components is read as material positions; every other array is skipped. Cell types 5
// (triangle) and 10 (tetrahedron) are read, 1-4 (vertices, lines) skipped.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "reference/io/io_common.hpp"

namespace revmesh::io::detail {

namespace {

constexpr std::int64_t kMaxCount = std::numeric_limits<std::int32_t>::max();

enum class VType { u8, i8, u16, i16, u32, i32, u64, i64, f32, f64, bit, bad };

VType vtype_of(std::string_view s) {
  struct Entry {
    const char* name;
    VType t;
  };
  static const Entry table[] = {
      {"unsigned_char", VType::u8},   {"char", VType::i8},          {"unsigned_short", VType::u16},
      {"short", VType::i16},          {"unsigned_int", VType::u32}, {"int", VType::i32},
      {"unsigned_long", VType::u64},  {"long", VType::i64},         {"vtktypeuint64", VType::u64},
      {"vtktypeint64", VType::i64},   {"vtkIdType", VType::i32},    {"float", VType::f32},
      {"double", VType::f64},         {"bit", VType::bit},          {"vtktypeuint32", VType::u32},
      {"vtktypeint32", VType::i32},   {"vtktypeuint8", VType::u8},  {"vtktypeint8", VType::i8},
      {"vtktypeuint16", VType::u16},  {"vtktypeint16", VType::i16}, {"vtktypefloat32", VType::f32},
      {"vtktypefloat64", VType::f64},
  };
  for (const Entry& e : table)
    if (iequals(s, e.name)) return e.t;
  return VType::bad;
}

std::size_t vsize(VType t) {
  switch (t) {
    case VType::u8:
    case VType::i8:
      return 1;
    case VType::u16:
    case VType::i16:
      return 2;
    case VType::u32:
    case VType::i32:
    case VType::f32:
      return 4;
    default:
      return 8;
  }
}

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

class VtkReader {
 public:
  VtkReader(const std::string& file, std::string_view buf) : file_(file), buf_(buf) {}

  RawMesh read() {
    std::string_view first = line();
    if (first.substr(0, 5) != "# vtk" && first.substr(0, 5) != "# VTK")
      fail("not a legacy VTK file: expected '# vtk DataFile Version ...'");
    const std::size_t v = first.find("Version");
    if (v != std::string_view::npos) {
      std::string_view ver = first.substr(v + 7);
      while (!ver.empty() && is_space(ver.front())) ver.remove_prefix(1);
      version5_ = !ver.empty() && ver.front() >= '5';
    }
    if (pos_ >= buf_.size()) fail("unexpected end of file, expected the title line");
    line();  // title
    std::string_view mode = word("ASCII or BINARY");
    if (iequals(mode, "BINARY"))
      binary_ = true;
    else if (!iequals(mode, "ASCII"))
      fail("expected ASCII or BINARY, found '" + printable(mode) + "'");
    if (!iequals(word("DATASET"), "DATASET")) fail("expected DATASET");
    std::string_view type = word("dataset type");
    if (!iequals(type, "UNSTRUCTURED_GRID"))
      fail("dataset type '" + printable(type) + "' is not UNSTRUCTURED_GRID");
    bool have_points = false, have_cells = false, have_types = false;
    std::vector<double> xyz, material;
    std::vector<std::int64_t> offsets, connectivity, types;
    std::int64_t np = 0, nc = 0;
    std::string data;  // POINT_DATA or CELL_DATA while inside one
    std::int64_t data_count = 0;
    for (std::string_view kw; !(kw = next_word()).empty();) {
      if (iequals(kw, "POINTS")) {
        if (have_points) fail("repeated POINTS");
        np = count("point count");
        const VType t = type_word();
        end_line();
        xyz = reals(static_cast<std::size_t>(3 * np), t);
        have_points = true;
      } else if (iequals(kw, "CELLS")) {
        if (have_cells) fail("repeated CELLS");
        const std::int64_t a = count("cell count"), b = count("cell data size");
        end_line();
        if (version5_) {
          // a offsets (cells + 1), then b connectivity entries.
          if (a < 1) fail("CELLS needs at least one offset");
          nc = a - 1;
          if (!iequals(word("OFFSETS"), "OFFSETS")) fail("expected OFFSETS");
          const VType to = type_word();
          end_line();
          offsets = integers(static_cast<std::size_t>(a), to);
          if (!iequals(word("CONNECTIVITY"), "CONNECTIVITY")) fail("expected CONNECTIVITY");
          const VType tc = type_word();
          end_line();
          connectivity = integers(static_cast<std::size_t>(b), tc);
        } else {
          nc = a;
          const std::size_t data_at = pos_;
          std::vector<std::int64_t> packed = integers(static_cast<std::size_t>(b), VType::i32);
          at_ = data_at;  // problems of the packed cells are reported where their data starts
          offsets.push_back(0);
          std::size_t p = 0;
          for (std::int64_t c = 0; c < nc; ++c) {
            if (p >= packed.size()) fail("CELLS data ends before cell " + std::to_string(c));
            const std::int64_t k = packed[p++];
            if (k < 0 || static_cast<std::uint64_t>(k) > packed.size() - p)
              fail("cell " + std::to_string(c) + " has an invalid vertex count " +
                   std::to_string(k));
            connectivity.insert(connectivity.end(), packed.begin() + static_cast<long>(p),
                                packed.begin() + static_cast<long>(p + k));
            p += static_cast<std::size_t>(k);
            offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
          }
          if (p != packed.size()) fail("CELLS holds more data than its cells use");
        }
        have_cells = true;
      } else if (iequals(kw, "CELL_TYPES")) {
        if (have_types) fail("repeated CELL_TYPES");
        const std::int64_t n = count("cell count");
        end_line();
        types = integers(static_cast<std::size_t>(n), VType::i32);
        have_types = true;
      } else if (iequals(kw, "POINT_DATA") || iequals(kw, "CELL_DATA")) {
        data = iequals(kw, "POINT_DATA") ? "point" : "cell";
        data_count = count("tuple count");
        end_line();
      } else if (iequals(kw, "FIELD")) {
        word("field name");
        const std::int64_t arrays = count("array count");
        end_line();
        for (std::int64_t i = 0; i < arrays; ++i) {
          std::string_view name = word("array name");
          if (iequals(name, "METADATA")) {  // VTK 9 may put one inside a field
            skip_metadata();
            --i;
            continue;
          }
          const std::int64_t comps = count("component count");
          const std::int64_t tuples = count("tuple count");
          const VType t = type_word();
          end_line();
          if (comps < 1 || comps > 1000) fail("invalid component count");
          array(name, comps, tuples, t, data, np, material);
        }
      } else if (iequals(kw, "SCALARS")) {
        std::string_view name = word("array name");
        const VType t = type_word();
        std::int64_t comps = 1;
        if (has_word_on_line()) comps = integer(word("component count"), 1, 4, "component count");
        end_line();
        std::string_view lt = word("LOOKUP_TABLE");
        if (!iequals(lt, "LOOKUP_TABLE")) fail("expected LOOKUP_TABLE after SCALARS");
        word("lookup table name");
        end_line();
        array(name, comps, data_count, t, data, np, material);
      } else if (iequals(kw, "VECTORS") || iequals(kw, "NORMALS")) {
        std::string_view name = word("array name");
        const VType t = type_word();
        end_line();
        array(name, 3, data_count, t, data, np, material);
      } else if (iequals(kw, "TENSORS") || iequals(kw, "TENSORS6")) {
        std::string_view name = word("array name");
        const VType t = type_word();
        end_line();
        array(name, iequals(kw, "TENSORS") ? 9 : 6, data_count, t, data, np, material);
      } else if (iequals(kw, "TEXTURE_COORDINATES")) {
        std::string_view name = word("array name");
        const std::int64_t dim = integer(word("dimension"), 1, 3, "dimension");
        const VType t = type_word();
        end_line();
        array(name, dim, data_count, t, data, np, material);
      } else if (iequals(kw, "COLOR_SCALARS")) {
        std::string_view name = word("array name");
        const std::int64_t comps = integer(word("component count"), 1, 4, "component count");
        end_line();
        array(name, comps, data_count, binary_ ? VType::u8 : VType::f32, data, np, material);
      } else if (iequals(kw, "LOOKUP_TABLE")) {
        word("table name");
        const std::int64_t n = count("table size");
        end_line();
        array("", 4, n, binary_ ? VType::u8 : VType::f32, "", np, material);
      } else if (iequals(kw, "METADATA")) {
        skip_metadata();
      } else {
        fail("unknown keyword '" + printable(kw) + "'");
      }
    }
    if (!have_points) fail_file(file_, "no POINTS section");
    if (!have_cells) fail_file(file_, "no CELLS section");
    if (!have_types) fail_file(file_, "no CELL_TYPES section");
    if (static_cast<std::int64_t>(types.size()) != nc)
      fail_file(file_, "CELL_TYPES has " + std::to_string(types.size()) + " entries, CELLS " +
                           std::to_string(nc));
    std::vector<std::int32_t> tris, tets;
    CellNames names;  // cell indices, as ParaView numbers cells
    for (std::int64_t c = 0; c < nc; ++c) {
      auto bad = [&](const std::string& msg) {
        fail_file(file_, "cell " + std::to_string(c) + ": " + msg);
      };
      const std::int64_t b = offsets[c], e = offsets[c + 1];
      if (b < 0 || e < b || e > static_cast<std::int64_t>(connectivity.size()))
        bad("invalid offsets " + std::to_string(b) + ", " + std::to_string(e));
      const std::int64_t n = e - b, type = types[c];
      std::vector<std::int32_t>* out = nullptr;
      if (type == 10) {
        if (n != 4) bad("tetrahedron with " + std::to_string(n) + " vertices");
        out = &tets;
        names.tets.push_back(c);
      } else if (type == 5) {
        if (n != 3) bad("triangle with " + std::to_string(n) + " vertices");
        out = &tris;
        names.tris.push_back(c);
      } else if (type < 1 || type > 4) {
        bad("cell type " + std::to_string(type) +
            " not supported (5 triangle, 10 tetrahedron; 1-4 skipped)");
      }
      if (!out) continue;
      for (std::int64_t j = b; j < e; ++j) {
        const std::int64_t id = connectivity[j];
        if (id < 0 || id >= np)
          bad("vertex id " + std::to_string(id) + " out of range [0, " + std::to_string(np - 1) +
              "]");
        out->push_back(static_cast<std::int32_t>(id));
      }
      if (tris.size() / 3 + tets.size() / 4 > static_cast<std::size_t>(kMaxCount))
        bad("too many elements");
    }
    return finish_mesh(file_, std::move(xyz), std::move(material), std::move(tris), std::move(tets),
                       std::move(names));
  }

 private:
  // At the start of the word or line last read.
  [[noreturn]] void fail(std::string_view msg) { fail_line(file_, line_at(at_), msg); }

  std::size_t line_at(std::size_t p) {
    p = std::min(p, buf_.size());
    if (p < counted_) counted_ = 0, line_ = 1;
    line_ += static_cast<std::size_t>(std::count(buf_.begin() + counted_, buf_.begin() + p, '\n'));
    counted_ = p;
    return line_;
  }

  // The rest of the current line (without its end), moving past it.
  std::string_view line() {
    at_ = pos_;
    const std::size_t e = std::min(buf_.find('\n', pos_), buf_.size());
    std::string_view l = buf_.substr(pos_, e - pos_);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    pos_ = std::min(e + 1, buf_.size());
    return l;
  }

  // The next whitespace-separated word, "" at end of file.
  std::string_view next_word() {
    while (pos_ < buf_.size() && is_space(buf_[pos_])) ++pos_;
    const std::size_t s = at_ = pos_;
    while (pos_ < buf_.size() && !is_space(buf_[pos_])) ++pos_;
    return buf_.substr(s, pos_ - s);
  }
  std::string_view word(const char* what) {
    std::string_view w = next_word();
    if (w.empty()) fail(std::string("unexpected end of file, expected ") + what);
    return w;
  }
  bool has_word_on_line() const {
    std::size_t p = pos_;
    while (p < buf_.size() && (buf_[p] == ' ' || buf_[p] == '\t' || buf_[p] == '\r')) ++p;
    return p < buf_.size() && buf_[p] != '\n';
  }
  // Moves past the end of the keyword line: binary data starts right after it.
  void end_line() {
    while (pos_ < buf_.size() && (buf_[pos_] == ' ' || buf_[pos_] == '\t' || buf_[pos_] == '\r'))
      ++pos_;
    if (pos_ < buf_.size() && buf_[pos_] != '\n')
      fail("unexpected '" + printable(next_word()) + "' at the end of a keyword line");
    if (pos_ < buf_.size()) ++pos_;
  }

  std::int64_t integer(std::string_view tok, std::int64_t lo, std::int64_t hi, const char* what) {
    std::int64_t v = 0;
    if (parse_int64(tok, v) != NumStatus::ok || v < lo || v > hi)
      fail(std::string("invalid ") + what + " '" + printable(tok) + "'");
    return v;
  }
  std::int64_t count(const char* what) { return integer(word(what), 0, kMaxCount, what); }
  VType type_word() {
    std::string_view t = word("data type");
    const VType v = vtype_of(t);
    if (v == VType::bad) fail("unknown data type '" + printable(t) + "'");
    return v;
  }

  // The next n values as doubles (check: finite) or as integers.
  template <class T>
  std::vector<T> values(std::size_t n, VType t) {
    std::vector<T> out;
    if (t == VType::bit) {  // bits are packed, 8 to a byte; only ever skipped
      if (binary_) {
        const std::size_t bytes = (n + 7) / 8;
        if (bytes > buf_.size() - pos_) fail("binary data truncated");
        pos_ += bytes;
        out.assign(n, T{});
        return out;
      }
    }
    if (!binary_) {
      out.reserve(std::min(n, (buf_.size() - pos_) / 2 + 1));
      for (std::size_t i = 0; i < n; ++i) {
        std::string_view tok = next_word();
        if (tok.empty()) fail("unexpected end of file: " + std::to_string(n) + " values expected");
        if constexpr (std::is_same_v<T, double>) {
          double v = 0;
          const NumStatus st = parse_double(tok, v);
          if (st == NumStatus::not_finite) fail("NaN or infinite value '" + printable(tok) + "'");
          if (st != NumStatus::ok) fail("invalid number '" + printable(tok) + "'");
          out.push_back(v);
        } else {
          std::int64_t v = 0;
          if (parse_int64(tok, v) != NumStatus::ok)
            fail("invalid integer '" + printable(tok) + "'");
          out.push_back(v);
        }
      }
      return out;
    }
    const std::size_t es = vsize(t);
    at_ = pos_;
    if (n > (buf_.size() - pos_) / es) fail("binary data truncated");
    out.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      std::uint64_t u = 0;
      for (std::size_t k = 0; k < es; ++k)  // big-endian
        u = (u << 8) | static_cast<unsigned char>(buf_[pos_ + i * es + k]);
      double d = 0;
      std::int64_t x = 0;
      bool is_real = false;
      switch (t) {
        case VType::i8:
          x = static_cast<std::int8_t>(u);
          break;
        case VType::i16:
          x = static_cast<std::int16_t>(u);
          break;
        case VType::i32:
          x = static_cast<std::int32_t>(u);
          break;
        case VType::i64:
          x = static_cast<std::int64_t>(u);
          break;
        case VType::u64:
          x = u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())
                  ? -1
                  : static_cast<std::int64_t>(u);
          break;
        case VType::f32: {
          float f;
          const auto w = static_cast<std::uint32_t>(u);
          std::memcpy(&f, &w, 4);
          d = f;
          is_real = true;
          break;
        }
        case VType::f64:
          std::memcpy(&d, &u, 8);
          is_real = true;
          break;
        default:
          x = static_cast<std::int64_t>(u);
      }
      if constexpr (std::is_same_v<T, double>) {
        out[i] = is_real ? d : static_cast<double>(x);
        if (!std::isfinite(out[i])) fail("NaN or infinite value at index " + std::to_string(i));
      } else {
        if (is_real) fail("floating-point data where integers are expected");
        out[i] = x;
      }
    }
    pos_ += n * es;
    return out;
  }
  std::vector<double> reals(std::size_t n, VType t) { return values<double>(n, t); }
  std::vector<std::int64_t> integers(std::size_t n, VType t) { return values<std::int64_t>(n, t); }

  // A data array: `material` point data is kept, anything else skipped (but read, so
  // that malformed data is still an error).
  void array(std::string_view name, std::int64_t comps, std::int64_t tuples, VType t,
             const std::string& data, std::int64_t np, std::vector<double>& material) {
    const std::size_t n = static_cast<std::size_t>(comps) * static_cast<std::size_t>(tuples);
    const bool mat = data == "point" && name == "material";
    if (!mat) {
      values<double>(n, t);
      return;
    }
    if (tuples != np) fail("material must have one tuple per point");
    if (comps != 3 && comps != 2) fail("material must have 3 components");
    if (!material.empty()) fail("repeated material array");
    std::vector<double> v = reals(n, t);
    if (comps == 3) {
      material = std::move(v);
    } else {
      material.assign(3 * static_cast<std::size_t>(np), 0.0);
      for (std::size_t i = 0; i < static_cast<std::size_t>(np); ++i)
        material[3 * i] = v[2 * i], material[3 * i + 1] = v[2 * i + 1];
    }
  }

  // METADATA: INFORMATION / COMPONENT_NAMES blocks, up to an empty line.
  void skip_metadata() {
    end_line();
    while (pos_ < buf_.size()) {
      std::string_view l = line();
      if (l.find_first_not_of(" \t\r") == std::string_view::npos) return;
    }
  }

  const std::string& file_;
  std::string_view buf_;
  std::size_t pos_ = 0, at_ = 0, counted_ = 0, line_ = 1;
  bool binary_ = false, version5_ = false;
};

}  // namespace

RawMesh read_vtk(const std::string& file, const std::string& buf) {
  return VtkReader(file, buf).read();
}

}  // namespace revmesh::io::detail
