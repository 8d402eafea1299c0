// The C++ half of the Python module `revmesh` (python/revmesh/__init__.py is the other):
// numpy arrays in, JSON text and arrays out, on the same library as the command line.
// Reports are the command line's own (reference/replay/reports.hpp); the Python half turns their
// JSON into dicts.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "reference/generate/mesh_generators.hpp"
#include "reference/io/convert.hpp"
#include "reference/io/io.hpp"
#include "reference/replay/replay.hpp"
#include "reference/replay/reports.hpp"
#include "reference/replay/trace.hpp"
#include "reference/run/run.hpp"

namespace py = pybind11;
using namespace revmesh;

namespace {

// points (n x 2 or n x 3 float64; a third column must be 0 for triangles) and cells
// (m x 3 or m x 4 integers, 0-based) as a RawMesh. ValueError for anything else.
io::RawMesh raw_of(const py::array& points, const py::array& cells, const py::object& rest) {
  if (cells.ndim() != 2 || (cells.shape(1) != 3 && cells.shape(1) != 4))
    throw py::value_error("cells must be an m x 3 (triangles) or m x 4 (tetrahedra) array");
  const char kind = cells.dtype().kind();
  if (kind != 'i' && kind != 'u')
    throw py::value_error("cells must hold integers (vertex ids), not dtype " +
                          std::string(py::str(cells.dtype())));
  const int dim = static_cast<int>(cells.shape(1)) - 1;
  auto coords = [&](const py::array& a, const char* name) {
    const auto p = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
    if (!p || p.ndim() != 2 || (p.shape(1) != 2 && p.shape(1) != 3))
      throw py::value_error(std::string(name) + " must be an n x 2 or n x 3 array of numbers");
    if (dim == 3 && p.shape(1) != 3)
      throw py::value_error(std::string(name) + ": tetrahedra need 3 coordinates per point");
    const std::size_t n = p.shape(0), w = p.shape(1);
    std::vector<double> out;
    out.reserve(n * dim);
    const double* d = p.data();
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = 0; k < w; ++k) {
        const double x = d[i * w + k];
        if (!std::isfinite(x))
          throw py::value_error(std::string(name) + "[" + std::to_string(i) + "] is not finite");
        if (static_cast<int>(k) == dim) {
          if (x != 0)
            throw py::value_error(std::string(name) + "[" + std::to_string(i) +
                                  "]: z = " + io::format_double(x) +
                                  ": a triangle mesh's third coordinate must be exactly 0 "
                                  "(surface meshes in 3D are not supported)");
          continue;
        }
        out.push_back(x);
      }
    }
    return out;
  };
  io::RawMesh raw;
  raw.dim = dim;
  raw.world = coords(points, "points");
  const std::size_t nv = raw.num_vertices();
  if (!rest.is_none()) {
    raw.material = coords(py::array(rest), "rest");
    if (raw.material.size() != raw.world.size())
      throw py::value_error("rest must have as many points as points");
  }
  const auto c =
      py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(cells);
  const std::int64_t* ids = c.data();
  std::int64_t lo = std::numeric_limits<std::int64_t>::max();
  for (py::ssize_t i = 0; i < c.size(); ++i) lo = std::min(lo, ids[i]);
  for (py::ssize_t i = 0; i < c.size(); ++i) {
    const std::int64_t v = ids[i];
    if (v < 0 || v >= static_cast<std::int64_t>(nv)) {
      std::string msg = "cells[" + std::to_string(i / (dim + 1)) + "]: vertex id " +
                        std::to_string(v) + " is out of range [0, " + std::to_string(nv) + ")";
      if (v == static_cast<std::int64_t>(nv) && lo >= 1)
        msg += " (vertex ids are 0-based: are these cells 1-based?)";
      throw py::value_error(msg);
    }
    raw.cells.push_back(static_cast<std::int32_t>(v));
  }
  if (raw.cells.empty()) throw py::value_error("cells is empty");
  return raw;
}

py::array_t<double> points_array(const std::vector<double>& v, int dim) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size() / dim), static_cast<py::ssize_t>(dim)});
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}
template <class T>
py::array_t<std::int64_t> cells_array(const std::vector<T>& v, int dim) {
  py::array_t<std::int64_t> a(
      {static_cast<py::ssize_t>(v.size() / (dim + 1)), static_cast<py::ssize_t>(dim + 1)});
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}
py::tuple mesh_tuple(const io::RawMesh& raw) {
  return py::make_tuple(points_array(raw.world, raw.dim), cells_array(raw.cells, raw.dim));
}

std::string check(const py::array& points, const py::array& cells, const py::object& rest,
                  const std::string& metric, std::size_t max_examples) {
  const io::RawMesh raw = raw_of(points, cells, rest);
  CheckSettings s;
  if (metric != "quality" && metric != "dirichlet")
    throw py::value_error("metric must be 'quality' or 'dirichlet'");
  s.metric = metric;
  s.max_examples = max_examples;
  py::gil_scoped_release release;
  return check_report(raw, "<arrays>", s).json;
}

py::tuple replay_arrays(const py::array& points, const py::array& cells, const py::object& rest,
                        const std::string& trace_text, const std::string& trace_name,
                        bool reverse) {
  const io::RawMesh raw = raw_of(points, cells, rest);
  ReplayOptions opt;
  opt.reverse = reverse;
  opt.keep_valid_lines = false;  // the JSON report holds the failure and the notes only
  ReplayFinal final;
  std::string json;
  {
    py::gil_scoped_release release;
    std::istringstream in(trace_text);
    const ReplayReport rep = replay_raw(raw, in, opt, &final);
    json = replay_json(rep, "<arrays>", trace_name);
  }
  py::array_t<bool> alive(static_cast<py::ssize_t>(final.alive.size()));
  std::copy(final.alive.begin(), final.alive.end(), alive.mutable_data());
  return py::make_tuple(json, points_array(final.world, final.dim),
                        points_array(final.material, final.dim), alive,
                        cells_array(final.cells, final.dim));
}

py::dict trace_start_of(const py::array& points, const py::array& cells, const py::object& rest) {
  const io::RawMesh raw = raw_of(points, cells, rest);
  const TraceStart s = raw.dim == 2 ? trace_start(to_mesh<2>(raw)) : trace_start(to_mesh<3>(raw));
  py::dict d;
  d["vertices"] = s.vertices;
  d["elements"] = s.elements;
  d["sha256"] = s.sha256;
  d["header"] = trace_header(s);
  return d;
}

py::dict read_mesh_file(const std::string& path) {
  io::RawMesh raw;
  try {
    raw = io::read_mesh(path);
  } catch (const io::IoError& e) {
    throw py::value_error(e.what());
  }
  py::dict d;
  d["points"] = points_array(raw.world, raw.dim);
  d["cells"] = cells_array(raw.cells, raw.dim);
  d["rest"] = raw.material.empty() ? py::object(py::none())
                                   : py::object(points_array(raw.material, raw.dim));
  std::vector<std::int64_t> names = raw.cell_names;
  if (names.empty())
    for (std::size_t c = 0; c < raw.num_cells(); ++c) names.push_back(static_cast<std::int64_t>(c));
  py::array_t<std::int64_t> n(static_cast<py::ssize_t>(names.size()));
  std::copy(names.begin(), names.end(), n.mutable_data());
  d["cell_names"] = n;
  return d;
}

// run(...): RunOptions from keyword arguments (the Python half checks their names). The
// command's one-line errors go to stderr; they are caught here and raised as ValueError.
int run_options(const py::dict& kw) {
  RunOptions o;
  o.quiet = true;
  for (auto [key, value] : kw) {
    const std::string k = py::str(key);
    if (value.is_none()) continue;
    auto str = [&] { return py::str(value).cast<std::string>(); };
    if (k == "mesh")
      o.mesh = str();
    else if (k == "deform")
      o.deform = str();
    else if (k == "amount")
      o.amount = value.cast<double>();
    else if (k == "steps")
      o.steps = value.cast<int>();
    else if (k == "move")
      o.move = str();
    else if (k == "metric")
      o.metric = str();
    else if (k == "dirichlet_reference")
      o.dirichlet_reference = str();
    else if (k == "tet_harmonic")
      o.tet_harmonic = str();
    else if (k == "threshold")
      o.threshold = value.cast<double>();
    else if (k == "iterations")
      o.iterations = value.cast<int>();
    else if (k == "smoothing_ascent")
      o.smoothing_ascent = value.cast<bool>();
    else if (k == "closing_sweep")
      o.closing_sweep = value.cast<bool>();
    else if (k == "verify")
      o.verify = str();
    else if (k == "no_control_mesh")
      o.no_control_mesh = value.cast<bool>();
    else if (k == "undo")
      o.undo = value.cast<bool>();
    else if (k == "trace")
      o.trace = str();
    else if (k == "seed")
      o.seed = value.cast<std::uint64_t>();
    else if (k == "frames")
      o.frames = str();
    else if (k == "format")
      o.format = str();
    else if (k == "out")
      o.out = str();
    else if (k == "retry_rejected")
      o.retry_rejected = value.cast<bool>();
    else if (k == "quiet")
      o.quiet = value.cast<bool>();
    else
      throw py::type_error("run() got an unexpected keyword argument '" + k + "'");
  }
  std::ostringstream errors;
  int code = 0;
  {
    py::gil_scoped_release release;
    std::streambuf* old = std::cerr.rdbuf(errors.rdbuf());
    try {
      code = cmd_run(o);
    } catch (...) {
      std::cerr.rdbuf(old);
      throw;
    }
    std::cerr.rdbuf(old);
  }
  std::string text = errors.str();
  if (code == 2) {
    const std::string prefix = "revmesh: error: ";
    if (text.rfind(prefix, 0) == 0) text = text.substr(prefix.size());
    while (!text.empty() && text.back() == '\n') text.pop_back();
    throw py::value_error(text.empty() ? "bad run options" : text);
  }
  if (!text.empty()) py::module_::import("sys").attr("stderr").attr("write")(text);
  return code;
}

py::tuple generate_arrays(const std::string& kind, int dim, int n, std::uint64_t seed, double eps,
                          int lattice) {
  gen::MeshSpec s{kind, dim, n, seed, eps, lattice};
  try {
    return mesh_tuple(gen::generate_mesh(s));
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
}

py::tuple generate_from(const std::string& kind, int dim, const std::vector<double>& points,
                        double eps) {
  try {
    return mesh_tuple(gen::generate_mesh_from(kind, dim, points, eps));
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
}

py::tuple delaunay(const py::array& points) {
  const auto p = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(points);
  if (!p || p.ndim() != 2 || (p.shape(1) != 2 && p.shape(1) != 3))
    throw py::value_error("points must be an n x 2 or n x 3 array of numbers");
  try {
    return mesh_tuple(gen::delaunay_mesh(static_cast<int>(p.shape(1)),
                                         std::vector<double>(p.data(), p.data() + p.size())));
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
}

}  // namespace

PYBIND11_MODULE(_revmesh, m) {
  m.doc() = "The C++ half of revmesh; use the package `revmesh`.";
  m.def("check", &check, py::arg("points"), py::arg("cells"), py::arg("rest"), py::arg("metric"),
        py::arg("max_examples"));
  m.def("replay", &replay_arrays, py::arg("points"), py::arg("cells"), py::arg("rest"),
        py::arg("trace_text"), py::arg("trace_name"), py::arg("reverse"));
  m.def("trace_start", &trace_start_of, py::arg("points"), py::arg("cells"), py::arg("rest"));
  m.def("read_mesh", &read_mesh_file, py::arg("path"));
  m.def("run", &run_options, py::arg("options"));
  m.def("generate", &generate_arrays, py::arg("kind"), py::arg("dim"), py::arg("n"),
        py::arg("seed"), py::arg("eps"), py::arg("lattice"));
  m.def("generate_from", &generate_from, py::arg("kind"), py::arg("dim"), py::arg("points"),
        py::arg("eps"));
  m.def("delaunay", &delaunay, py::arg("points"));
  m.attr("mesh_kinds") = gen::mesh_kinds();
}
