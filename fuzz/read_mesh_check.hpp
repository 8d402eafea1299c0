// The check shared by the mesh-reader fuzz harnesses (fuzz_read_mesh.cpp) and the
// fuzz_regressions test (fuzz_regressions.cpp).
//
// One input is written to a file in a private temporary directory with the format's extension
// and read with io::read_mesh. The only acceptable outcomes are a RawMesh that passes the
// consistency checks below, or an io::IoError whose message is one non-empty line of
// printable ASCII (the readers escape file bytes with printable()) naming the file. A mesh that was
// read is written back with every writer variant (vtu ascii, base64 and base64+zlib; msh 2.2
// and 4.1; Medit) and read again: coordinates (and material, where the format carries it) and cells
// must come back bit-identical.
//
// TetGen inputs are packed: the .node text, then kTetgenSeparator, then the .ele text (no
// separator: everything is the .node file and the .ele file is empty).
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

#include "reference/io/io.hpp"

namespace revmesh::fuzz {

enum class Format { vtu, vtk, msh, medit, tetgen };

inline constexpr std::string_view kTetgenSeparator = "\n#ELE\n";

// "vtu", "msh", "medit" (or "mesh"), "tetgen"; false if unknown.
inline bool format_from_name(std::string_view n, Format& f) {
  if (n == "vtu")
    f = Format::vtu;
  else if (n == "vtk")
    f = Format::vtk;
  else if (n == "msh")
    f = Format::msh;
  else if (n == "medit" || n == "mesh")
    f = Format::medit;
  else if (n == "tetgen")
    f = Format::tetgen;
  else
    return false;
  return true;
}

inline const char* format_name(Format f) {
  switch (f) {
    case Format::vtu:
      return "vtu";
    case Format::vtk:
      return "vtk";
    case Format::msh:
      return "msh";
    case Format::medit:
      return "medit";
    default:
      return "tetgen";
  }
}

// Meshes larger than this (vertices + cells) are checked but not round-tripped, so that a
// small compressed input that inflates to millions of vertices does not become a "timeout".
inline constexpr std::size_t kMaxRoundTrip = 100000;

class Checker {
 public:
  struct Stats {
    std::size_t accepted = 0, rejected = 0, round_tripped = 0;
  };

  Checker() {
    const char* base = ::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : nullptr;
    if (!base) base = std::getenv("TMPDIR");
    if (!base || !*base) base = "/tmp";
    std::string tmpl = std::string(base) + "/revmesh-fuzz-XXXXXX";
    std::vector<char> b(tmpl.begin(), tmpl.end());
    b.push_back('\0');
    if (!::mkdtemp(b.data())) {
      std::fprintf(stderr, "revmesh fuzz: cannot create %s: %s\n", tmpl.c_str(),
                   std::strerror(errno));
      std::abort();
    }
    dir_ = b.data();
  }
  ~Checker() {
    for (const char* n : {"in.vtu", "in.vtk", "in.msh", "in.mesh", "in.node", "in.ele", "rt.vtu",
                          "rt.msh", "rt.mesh"})
      ::unlink((dir_ + "/" + n).c_str());
    ::rmdir(dir_.c_str());
  }
  Checker(const Checker&) = delete;
  Checker& operator=(const Checker&) = delete;

  // "" if the input was handled correctly, else a one-line description of the bug.
  // After it, last_accepted() tells whether read_mesh returned a mesh, and last_message()
  // is the mesh summary or the IoError message.
  std::string check(Format f, std::string_view input) {
    last_.clear();
    accepted_ = false;
    std::string path;
    switch (f) {
      case Format::vtu:
        path = put("in.vtu", input);
        break;
      case Format::vtk:
        path = put("in.vtk", input);
        break;
      case Format::msh:
        path = put("in.msh", input);
        break;
      case Format::medit:
        path = put("in.mesh", input);
        break;
      case Format::tetgen: {
        std::size_t sep = input.find(kTetgenSeparator);
        std::string_view node = input.substr(0, sep);
        std::string_view ele = sep == std::string_view::npos
                                   ? std::string_view()
                                   : input.substr(sep + kTetgenSeparator.size());
        path = put("in.node", node);
        put("in.ele", ele);
        break;
      }
    }
    io::RawMesh m;
    std::string bug = read(path, m, "read_mesh");
    if (!bug.empty()) return bug;
    if (!ok_) {
      ++stats_.rejected;
      return "";
    }
    ++stats_.accepted;
    accepted_ = true;
    bug = consistent(m);
    if (!bug.empty()) return bug;
    last_ = "dim " + std::to_string(m.dim) + ", " + std::to_string(m.num_vertices()) +
            " vertices, " + std::to_string(m.num_cells()) + " cells" +
            (m.material.empty() ? "" : ", material");
    if (m.num_vertices() + m.num_cells() > kMaxRoundTrip) return "";
    ++stats_.round_tripped;
    struct Variant {
      const char* file;
      const char* name;
      io::WriteOptions opt;
      bool keeps_material;
    };
    const Variant variants[] = {
        {"rt.vtu", "vtu ascii", {io::VtuEncoding::ascii, io::MshVersion::v41}, true},
        {"rt.vtu", "vtu base64", {io::VtuEncoding::base64, io::MshVersion::v41}, true},
        {"rt.vtu", "vtu base64+zlib", {io::VtuEncoding::base64_zlib, io::MshVersion::v41}, true},
        {"rt.msh", "msh 2.2", {io::VtuEncoding::base64, io::MshVersion::v22}, true},
        {"rt.msh", "msh 4.1", {io::VtuEncoding::base64, io::MshVersion::v41}, true},
        {"rt.mesh", "medit", {}, false},
    };
    for (const Variant& v : variants) {
      std::string out = dir_ + "/" + v.file;
      std::string what = std::string("round trip through ") + v.name;
      try {
        io::write_mesh(out, m, v.opt);
      } catch (const io::IoError& e) {
        return what + ": write_mesh rejected a mesh read_mesh returned: " + e.what();
      } catch (const std::exception& e) {
        return what + ": write_mesh threw " + typeid(e).name() + ": " + e.what();
      }
      io::RawMesh back;
      bug = read(out, back, what.c_str());
      if (!bug.empty()) return bug;
      if (!ok_) return what + ": the written file does not read back: " + last_;
      if (back.dim != m.dim)
        return what + ": dim " + std::to_string(m.dim) + " came back as " +
               std::to_string(back.dim);
      if (!same_bits(back.world, m.world)) return what + ": coordinates differ";
      if (back.cells != m.cells) return what + ": cells differ";
      if (v.keeps_material ? !same_bits(back.material, m.material) : !back.material.empty())
        return what + ": material differs";
    }
    return "";
  }

  const std::string& last_message() const { return last_; }
  bool last_accepted() const { return accepted_; }
  const Stats& stats() const { return stats_; }

 private:
  std::string put(const char* name, std::string_view data) {
    std::string p = dir_ + "/" + name;
    int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    if (fd < 0) die("cannot create " + p);
    const char* q = data.data();
    std::size_t left = data.size();
    while (left > 0) {
      ssize_t n = ::write(fd, q, left);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) die("cannot write " + p);
      q += n;
      left -= static_cast<std::size_t>(n);
    }
    if (::close(fd) != 0) die("cannot close " + p);
    return p;
  }

  [[noreturn]] static void die(const std::string& msg) {
    std::fprintf(stderr, "revmesh fuzz: %s: %s\n", msg.c_str(), std::strerror(errno));
    std::abort();
  }

  // Reads path; sets ok_ and last_ (the IoError message). A bug description on anything but
  // success or a well-formed IoError.
  std::string read(const std::string& path, io::RawMesh& m, const char* what) {
    ok_ = false;
    try {
      m = io::read_mesh(path);
      ok_ = true;
      return "";
    } catch (const io::IoError& e) {
      last_ = e.what();
    } catch (const std::exception& e) {
      return std::string(what) + " threw " + typeid(e).name() + " (not IoError): " + e.what();
    } catch (...) {
      return std::string(what) + " threw a non-std exception";
    }
    if (last_.empty()) return std::string(what) + ": IoError with an empty message";
    for (char c : last_)
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f)
        return std::string(what) +
               ": IoError message is not one printable ASCII line: " + escaped(last_);
    if (last_.find(dir_) == std::string::npos)
      return std::string(what) + ": IoError message does not name the file: " + last_;
    return "";
  }

  static std::string consistent(const io::RawMesh& m) {
    if (m.dim != 2 && m.dim != 3) return "dim " + std::to_string(m.dim) + " is not 2 or 3";
    const std::size_t d = static_cast<std::size_t>(m.dim);
    if (m.world.size() % d != 0) return "world size is not a multiple of dim";
    if (m.cells.size() % (d + 1) != 0) return "cells size is not a multiple of dim+1";
    if (m.cells.empty()) return "a mesh with no cells was accepted";
    if (!m.material.empty() && m.material.size() != m.world.size())
      return "material size differs from world size";
    if (!m.cell_names.empty() && m.cell_names.size() != m.num_cells())
      return "cell_names size differs from the cell count";
    if (!m.point_fields.empty() || !m.cell_fields.empty()) return "a reader returned fields";
    const std::size_t nv = m.num_vertices();
    for (std::size_t i = 0; i < m.cells.size(); ++i)
      if (m.cells[i] < 0 || static_cast<std::size_t>(m.cells[i]) >= nv)
        return "cell " + std::to_string(i / (d + 1)) + ": vertex id " + std::to_string(m.cells[i]) +
               " out of range";
    for (double x : m.world)
      if (!std::isfinite(x)) return "non-finite coordinate";
    for (double x : m.material)
      if (!std::isfinite(x)) return "non-finite material coordinate";
    return "";
  }

  static bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
  }

  // Control bytes as \xNN, so that the bug report itself is one line.
  static std::string escaped(const std::string& s) {
    std::string out;
    for (char c : s) {
      unsigned char u = static_cast<unsigned char>(c);
      if (u >= 0x20 && u < 0x7f) {
        out += c;
      } else {
        static const char* hex = "0123456789abcdef";
        out += "\\x";
        out += hex[u >> 4];
        out += hex[u & 15];
      }
    }
    return out;
  }

  std::string dir_;
  std::string last_;
  bool ok_ = false;
  bool accepted_ = false;
  Stats stats_;
};

}  // namespace revmesh::fuzz
