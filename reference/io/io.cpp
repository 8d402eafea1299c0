// Mesh files: dispatch by extension, atomic writing, and the shared scanning helpers.
#include "reference/io/io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <limits>

#include "reference/io/io_common.hpp"
#include "reference/mesh/types.hpp"

namespace revmesh::io {

namespace detail {

std::string read_whole_file(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail_file(path, std::string("cannot open: ") + std::strerror(errno));
  std::string buf;
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    ::close(fd);
    fail_file(path, "cannot read: is a directory");
  }
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0)
    buf.reserve(static_cast<std::size_t>(st.st_size));
  char chunk[1 << 16];
  for (;;) {
    ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      int e = errno;
      ::close(fd);
      fail_file(path, std::string("cannot read: ") + std::strerror(e));
    }
    if (n == 0) break;
    buf.append(chunk, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return buf;
}

std::string printable(std::string_view s) {
  std::string out;
  const std::size_t cap = 40;
  for (std::size_t i = 0; i < s.size() && i < cap; ++i) {
    unsigned char c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  if (s.size() > cap) out += "...";
  return out;
}

static std::string one_line(std::string_view msg) {
  std::string m(msg);
  for (char& c : m)
    if (c == '\n' || c == '\r') c = ' ';
  return m;
}

void fail_line(const std::string& file, std::size_t line, std::string_view msg) {
  throw IoError(one_line(file + ":" + std::to_string(line) + ": " + std::string(msg)));
}

void fail_file(const std::string& file, std::string_view msg) {
  throw IoError(one_line(file + ": " + std::string(msg)));
}

NumStatus parse_double(std::string_view tok, double& out) {
  const char* b = tok.data();
  const char* e = b + tok.size();
  if (b != e && *b == '+') {
    ++b;
    if (b == e || *b == '-' || *b == '+') return NumStatus::invalid;
  }
  auto r = std::from_chars(b, e, out, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range) return NumStatus::out_of_range;
  if (r.ec != std::errc() || r.ptr != e) return NumStatus::invalid;
  if (!std::isfinite(out)) return NumStatus::not_finite;
  return NumStatus::ok;
}

NumStatus parse_int64(std::string_view tok, std::int64_t& out) {
  const char* b = tok.data();
  const char* e = b + tok.size();
  if (b != e && *b == '+') {
    ++b;
    if (b == e || *b == '-' || *b == '+') return NumStatus::invalid;
  }
  auto r = std::from_chars(b, e, out, 10);
  if (r.ec == std::errc::result_out_of_range) return NumStatus::out_of_range;
  if (r.ec != std::errc() || r.ptr != e) return NumStatus::invalid;
  return NumStatus::ok;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

static inline bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

void Scanner::skip_blanks() {
  while (pos_ < line_end_ && is_blank(buf_[pos_])) ++pos_;
}

bool Scanner::next_line() {
  while (next_ < buf_.size()) {
    std::size_t start = next_;
    const void* nl = std::memchr(buf_.data() + start, '\n', buf_.size() - start);
    std::size_t end =
        nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - buf_.data()) : buf_.size();
    next_ = nl ? end + 1 : end;
    ++line_;
    line_end_ = end;
    if (comment_) {
      const void* c = std::memchr(buf_.data() + start, comment_, end - start);
      if (c) line_end_ = static_cast<std::size_t>(static_cast<const char*>(c) - buf_.data());
    }
    pos_ = start;
    skip_blanks();
    if (pos_ < line_end_) return true;
  }
  pos_ = line_end_ = buf_.size();
  return false;
}

bool Scanner::has_token() {
  skip_blanks();
  return pos_ < line_end_;
}

std::string_view Scanner::token(const char* what) {
  skip_blanks();
  if (pos_ >= line_end_) fail(std::string("unexpected end of line, expected ") + what);
  std::size_t s = pos_;
  while (pos_ < line_end_ && !is_blank(buf_[pos_])) ++pos_;
  return buf_.substr(s, pos_ - s);
}

std::string_view Scanner::any_token(const char* what) {
  while (!has_token()) {
    if (!next_line()) fail(std::string("unexpected end of file, expected ") + what);
  }
  return token(what);
}

void Scanner::expect_end_of_line() {
  if (has_token()) {
    std::size_t s = pos_;
    while (pos_ < line_end_ && !is_blank(buf_[pos_])) ++pos_;
    fail("unexpected extra value '" + printable(buf_.substr(s, pos_ - s)) + "'");
  }
}

std::string_view Scanner::rest_of_line() {
  skip_blanks();
  std::size_t s = pos_, e = line_end_;
  while (e > s && is_blank(buf_[e - 1])) --e;
  pos_ = line_end_;
  return buf_.substr(s, e - s);
}

double Scanner::to_real(std::string_view tok) {
  double v = 0;
  switch (parse_double(tok, v)) {
    case NumStatus::ok:
      return v;
    case NumStatus::not_finite:
      fail("NaN or infinite value '" + printable(tok) + "'");
    case NumStatus::out_of_range:
      fail("number out of range '" + printable(tok) + "'");
    default:
      fail("invalid number '" + printable(tok) + "'");
  }
}

std::int64_t Scanner::to_integer(std::string_view tok, std::int64_t lo, std::int64_t hi,
                                 const char* what) {
  std::int64_t v = 0;
  NumStatus st = parse_int64(tok, v);
  if (st == NumStatus::invalid) fail(std::string("invalid ") + what + " '" + printable(tok) + "'");
  if (st != NumStatus::ok || v < lo || v > hi)
    fail(std::string(what) + " " + printable(tok) + " out of range [" + std::to_string(lo) + ", " +
         std::to_string(hi) + "]");
  return v;
}

RawMesh finish_mesh(const std::string& file, std::vector<double>&& xyz,
                    std::vector<double>&& material_xyz, std::vector<std::int32_t>&& tris,
                    std::vector<std::int32_t>&& tets, CellNames&& names) {
  RawMesh m;
  if (!tets.empty()) {
    m.dim = 3;
    m.world = std::move(xyz);
    m.material = std::move(material_xyz);
    m.cells = std::move(tets);
    if (names.tets.size() == m.num_cells()) m.cell_names = std::move(names.tets);
    return m;
  }
  if (tris.empty()) fail_file(file, "no triangles or tetrahedra");
  m.dim = 2;
  std::size_t n = xyz.size() / 3;
  for (std::size_t i = 0; i < n; ++i) {
    if (xyz[3 * i + 2] != 0.0)
      fail_file(file, "vertex " + std::to_string(i) + ": z = " + format_double(xyz[3 * i + 2]) +
                          ": surface meshes in 3D are not supported");
    if (!material_xyz.empty() && material_xyz[3 * i + 2] != 0.0)
      fail_file(file, "vertex " + std::to_string(i) +
                          ": material z is not 0 in a 2D mesh (surface meshes in 3D are not "
                          "supported)");
  }
  m.world.resize(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    m.world[2 * i] = xyz[3 * i];
    m.world[2 * i + 1] = xyz[3 * i + 1];
  }
  if (!material_xyz.empty()) {
    m.material.resize(2 * n);
    for (std::size_t i = 0; i < n; ++i) {
      m.material[2 * i] = material_xyz[3 * i];
      m.material[2 * i + 1] = material_xyz[3 * i + 1];
    }
  }
  m.cells = std::move(tris);
  if (names.tris.size() == m.num_cells()) m.cell_names = std::move(names.tris);
  return m;
}

void check_for_write(const std::string& path, const RawMesh& m) {
  auto bad = [&](const std::string& msg) { fail_file(path, "cannot write: " + msg); };
  if (m.dim != 2 && m.dim != 3) bad("dimension must be 2 or 3");
  if (m.world.size() % m.dim != 0) bad("coordinate count is not a multiple of the dimension");
  if (m.cells.size() % (m.dim + 1) != 0) bad("cell vertex count is not a multiple of dim+1");
  std::size_t nv = m.num_vertices();
  if (nv > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    bad("too many vertices");
  if (!m.material.empty() && m.material.size() != m.world.size())
    bad("material size differs from world size");
  if (!m.cell_names.empty() && m.cell_names.size() != m.num_cells())
    bad("cell_names size differs from the cell count");
  for (const auto* fields : {&m.point_fields, &m.cell_fields})
    for (const RawMesh::Field& f : *fields) {
      const std::size_t n = fields == &m.point_fields ? nv : m.num_cells();
      if (f.components < 1 || f.values.size() != n * static_cast<std::size_t>(f.components))
        bad("field " + f.name + " has " + std::to_string(f.values.size()) + " values, not " +
            std::to_string(n) + " tuples of " + std::to_string(f.components));
      if (f.name.empty() || f.name.find_first_of("\"<>&\n") != std::string::npos)
        bad("field name '" + printable(f.name) + "' cannot be written");
    }
  for (std::size_t i = 0; i < m.cells.size(); ++i) {
    if (m.cells[i] < 0 || static_cast<std::size_t>(m.cells[i]) >= nv)
      bad("element " + std::to_string(i / (m.dim + 1)) + ": vertex id " +
          std::to_string(m.cells[i]) + " out of range");
  }
  for (std::size_t i = 0; i < m.world.size(); ++i)
    if (!std::isfinite(m.world[i])) bad("vertex " + std::to_string(i / m.dim) + ": not finite");
  for (std::size_t i = 0; i < m.material.size(); ++i)
    if (!std::isfinite(m.material[i]))
      bad("vertex " + std::to_string(i / m.dim) + ": material not finite");
}

}  // namespace detail

namespace {

std::string extension_of(const std::string& path) {
  std::size_t slash = path.find_last_of('/');
  std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  for (char& c : ext)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return ext;
}

}  // namespace

namespace {
// The mesh read, if a Mesh can hold it (its ids are 32-bit); else a one-line error.
RawMesh holdable(const std::string& path, RawMesh raw) {
  const std::string why = mesh_size_error(raw.dim, static_cast<std::int64_t>(raw.num_vertices()),
                                          static_cast<std::int64_t>(raw.num_cells()));
  if (!why.empty()) detail::fail_file(path, why);
  return raw;
}
}  // namespace

RawMesh read_mesh(const std::string& path) {
  std::string ext = extension_of(path);
  if (ext == "node" || ext == "ele") {
    std::string stem = path.substr(0, path.size() - ext.size());
    return holdable(path, detail::read_tetgen(stem + "node", stem + "ele"));
  }
  if (ext != "vtu" && ext != "vtk" && ext != "msh" && ext != "mesh")
    detail::fail_file(path, "unknown extension (expected .vtu, .vtk, .msh, .mesh, .node or .ele)");
  std::string buf = detail::read_whole_file(path);
  if (buf.empty()) detail::fail_line(path, 1, "empty file");
  return holdable(path, ext == "vtu"   ? detail::read_vtu(path, buf)
                        : ext == "vtk" ? detail::read_vtk(path, buf)
                        : ext == "msh" ? detail::read_msh(path, buf)
                                       : detail::read_medit(path, buf));
}

void write_mesh(const std::string& path, const RawMesh& mesh, const WriteOptions& opt) {
  std::string ext = extension_of(path);
  if (ext != "vtu" && ext != "msh" && ext != "mesh")
    detail::fail_file(path, "unknown extension for writing (expected .vtu, .msh or .mesh)");
  detail::check_for_write(path, mesh);
  // Streamed: the file never exists whole in memory.
  detail::AtomicFile f(path);
  if (ext == "vtu")
    detail::write_vtu(mesh, opt.vtu, f);
  else if (ext == "msh")
    detail::write_msh(mesh, opt.msh, f);
  else
    detail::write_medit(mesh, f);
  f.commit();
}

std::string cell_name(const RawMesh& raw, std::size_t c) {
  return std::to_string(c < raw.cell_names.size() ? raw.cell_names[c]
                                                  : static_cast<std::int64_t>(c));
}

std::string format_double(double x) {
  char b[32];
  auto r = std::to_chars(b, b + sizeof b, x);
  return std::string(b, r.ptr);
}

void write_file_atomic(const std::string& path, const std::string& content) {
  detail::AtomicFile f(path);
  f.write(content.data(), content.size());  // no copy of a large content (a trace)
  f.commit();
}

namespace detail {

AtomicFile::AtomicFile(const std::string& path)
    : path_(path), tmp_(path + ".tmp." + std::to_string(static_cast<long>(::getpid()))) {
  // A directory in the way would only show at the rename, after all the writing (a run's
  // --trace naming its own --out directory: the whole run, then the error).
  if (struct stat st; ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw IoError(path_ + ": cannot write: it is a directory");
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) fail("create", errno);
  // The writers drain at kChunk and append far less than a sixteenth of it at a time:
  // with this room the buffer never grows (growing, it doubled to 2 MB).
  buf.reserve(kChunk + kChunk / 16);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFile::fail(const char* what, int err) {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
    fd_ = -1;
  }
  throw IoError(path_ + ": cannot write (" + what + "): " + std::strerror(err));
}

void AtomicFile::drain() {
  put(buf.data(), buf.size());
  buf.clear();  // keeps its capacity for the next piece
}

void AtomicFile::write(const char* p, std::size_t n) {
  drain();
  put(p, n);
}

void AtomicFile::put(const char* p, std::size_t left) {
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write", errno);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
    written_ += static_cast<std::uint64_t>(n);
  }
}

void AtomicFile::truncate(std::uint64_t n) {
  if (n >= written_) {
    buf.resize(static_cast<std::size_t>(n - written_));
    return;
  }
  buf.clear();
  if (::ftruncate(fd_, static_cast<off_t>(n)) != 0) fail("truncate", errno);
  if (::lseek(fd_, static_cast<off_t>(n), SEEK_SET) < 0) fail("seek", errno);
  written_ = n;
}

void AtomicFile::commit() {
  drain();
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int e = errno;
    ::unlink(tmp_.c_str());
    throw IoError(path_ + ": cannot write (close): " + std::strerror(e));
  }
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp_.c_str());
    throw IoError(path_ + ": cannot write (rename): " + std::strerror(e));
  }
}

}  // namespace detail

}  // namespace revmesh::io
