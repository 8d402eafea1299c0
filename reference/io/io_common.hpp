// Internal helpers shared by the mesh file readers and writers (not part of the public API).
//
// The readers load the whole file once and scan it with Scanner: a line/token scanner over
// the buffer that tracks line numbers and never allocates per token. Numbers are parsed with
// std::from_chars; every problem is reported as IoError "FILE:LINE: message" on one line.
#pragma once

#include <charconv>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "reference/io/io.hpp"

namespace revmesh::io::detail {

// Reads the whole file; IoError "FILE: cannot open ..." on failure.
std::string read_whole_file(const std::string& path);

// A token made safe to print in a one-line message (control bytes escaped, length capped).
std::string printable(std::string_view s);

[[noreturn]] void fail_line(const std::string& file, std::size_t line, std::string_view msg);
[[noreturn]] void fail_file(const std::string& file, std::string_view msg);

// Number parsing: the whole token must be consumed. false on any problem.
enum class NumStatus { ok, invalid, out_of_range, not_finite };
NumStatus parse_double(std::string_view tok, double& out);
NumStatus parse_int64(std::string_view tok, std::int64_t& out);

bool iequals(std::string_view a, std::string_view b);

class Scanner {
 public:
  // comment: a character that starts a comment running to the end of the line, or 0.
  Scanner(std::string_view buf, const std::string& file, char comment = 0)
      : buf_(buf), file_(file), comment_(comment) {}

  // Moves to the next line that holds at least one token. false at end of file.
  bool next_line();
  // True if the current line has another token.
  bool has_token();
  // Next token on the current line; error "unexpected end of line" if none.
  std::string_view token(const char* what = "value");
  // Next token, moving over line ends as needed; error "unexpected end of file" if none.
  std::string_view any_token(const char* what = "value");
  // Error if the current line has more tokens.
  void expect_end_of_line();
  // The rest of the current line, trimmed (for free-text lines like msh string tags).
  std::string_view rest_of_line();

  double real(const char* what = "coordinate") { return to_real(token(what)); }
  double any_real(const char* what = "coordinate") { return to_real(any_token(what)); }
  std::int64_t integer(std::int64_t lo, std::int64_t hi, const char* what = "integer") {
    return to_integer(token(what), lo, hi, what);
  }
  std::int64_t any_integer(std::int64_t lo, std::int64_t hi, const char* what = "integer") {
    return to_integer(any_token(what), lo, hi, what);
  }
  double to_real(std::string_view tok);
  std::int64_t to_integer(std::string_view tok, std::int64_t lo, std::int64_t hi, const char* what);

  std::size_t line() const { return line_; }
  const std::string& file() const { return file_; }
  std::size_t remaining_bytes() const { return buf_.size() - pos_; }
  [[noreturn]] void fail(std::string_view msg) const { fail_line(file_, line_, msg); }

 private:
  void skip_blanks();
  std::string_view buf_;
  const std::string& file_;
  char comment_;
  std::size_t pos_ = 0;       // scanning position inside the current line
  std::size_t line_end_ = 0;  // end of the current line (before '\n' or comment)
  std::size_t next_ = 0;      // start of the next line
  std::size_t line_ = 0;      // 1-based number of the current line, 0 before the first
};

// Caps a count read from a file before it is used to reserve memory.
inline std::size_t reserve_cap(std::int64_t count, std::size_t bytes_left) {
  std::size_t c = count < 0 ? 0 : static_cast<std::size_t>(count);
  return c < bytes_left ? c : bytes_left;
}

// What the file calls its triangles and tetrahedra (RawMesh::cell_names), one name each.
struct CellNames {
  std::vector<std::int64_t> tris, tets;
};

// Builds the RawMesh from 3D coordinates (3 per vertex), optional material (3 per vertex)
// and triangles/tetrahedra (0-based ids, already range-checked). Tetrahedra present: dim 3,
// triangles dropped. Else dim 2: every z (and material z) must be exactly 0.
RawMesh finish_mesh(const std::string& file, std::vector<double>&& xyz,
                    std::vector<double>&& material_xyz, std::vector<std::int32_t>&& tris,
                    std::vector<std::int32_t>&& tets, CellNames&& names);

// Checks a mesh before writing (sizes, ids in range, finite coordinates).
void check_for_write(const std::string& path, const RawMesh& m);

inline void append_double(std::string& s, double x) {
  char b[32];
  auto r = std::to_chars(b, b + sizeof b, x);
  s.append(b, static_cast<std::size_t>(r.ptr - b));
}
inline void append_int(std::string& s, std::int64_t x) {
  char b[24];
  auto r = std::to_chars(b, b + sizeof b, x);
  s.append(b, static_cast<std::size_t>(r.ptr - b));
}

// Where a writer puts its text: it appends to `buf` and calls maybe_drain() now and then.
// A sink in memory keeps everything (drain() does nothing); a file sink (AtomicFile)
// writes out what is there, so a large file never exists whole in memory.
struct TextSink {
  static constexpr std::size_t kChunk = std::size_t{1} << 20;
  std::string buf;
  virtual ~TextSink() = default;
  virtual void drain() {}
  void maybe_drain() {
    if (buf.size() >= kChunk) drain();
  }
};

// A file written through a temporary file in the same directory, renamed into place by
// commit(); destroyed without commit() (an exception while writing), it removes the
// temporary file, so no half-written file is ever left under `path`.
class AtomicFile : public TextSink {
 public:
  explicit AtomicFile(const std::string& path);
  ~AtomicFile() override;
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  void drain() override;
  /// Writes n bytes straight to the file (what is in `buf` first).
  void write(const char* p, std::size_t n);
  /// The bytes written so far, `buf` included.
  std::uint64_t size() const { return written_ + buf.size(); }
  /// Drops everything after the first n bytes (n <= size()).
  void truncate(std::uint64_t n);
  void commit();

 private:
  void put(const char* p, std::size_t n);  // to the file, all of it
  [[noreturn]] void fail(const char* what, int err);
  std::string path_, tmp_;
  int fd_ = -1;
  std::uint64_t written_ = 0;  // bytes in the file
};

// Format back ends: parse a whole-file buffer / produce the file content into a sink.
// read_vtu parses buf in place (pugixml writes string terminators into it).
RawMesh read_vtu(const std::string& file, std::string& buf);
RawMesh read_msh(const std::string& file, const std::string& buf);
RawMesh read_medit(const std::string& file, const std::string& buf);
RawMesh read_tetgen(const std::string& node_file, const std::string& ele_file);
RawMesh read_vtk(const std::string& file, const std::string& buf);
void write_vtu(const RawMesh& m, VtuEncoding enc, TextSink& out);  // streamed
void write_msh(const RawMesh& m, MshVersion v, TextSink& out);     // streamed
void write_medit(const RawMesh& m, TextSink& out);                 // streamed

}  // namespace revmesh::io::detail
