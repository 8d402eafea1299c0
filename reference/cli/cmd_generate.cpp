// revmesh generate rect|box [--size X,Y[,Z]] [--h H] -o FILE
#include <iostream>

#include "reference/cli/commands.hpp"
#include "reference/generate/generate.hpp"

namespace revmesh {

int cmd_generate(const GenerateArgs& a) {
  io::RawMesh raw;
  try {
    if (a.shape == "rect") {
      RectOptions o;
      if (!a.size.empty()) {
        if (a.size.size() != 2) throw std::invalid_argument("--size takes X,Y for rect");
        o.size = {a.size[0], a.size[1]};
      }
      if (a.h) o.h = *a.h;
      o.alternate = !a.uniform_diagonals;
      raw = generate_rect(o);
    } else {
      BoxOptions o;
      if (!a.size.empty()) {
        if (a.size.size() != 3) throw std::invalid_argument("--size takes X,Y,Z for box");
        o.size = {a.size[0], a.size[1], a.size[2]};
      }
      if (a.h) o.h = *a.h;
      raw = generate_box(o);
    }
  } catch (const std::invalid_argument& e) {
    print_error(e.what());
    return kExitUsage;
  }
  io::WriteOptions w;
  w.msh = a.msh_version == "2.2" ? io::MshVersion::v22 : io::MshVersion::v41;
  w.vtu = a.vtu_encoding == "ascii"    ? io::VtuEncoding::ascii
          : a.vtu_encoding == "base64" ? io::VtuEncoding::base64
                                       : io::VtuEncoding::base64_zlib;
  try {
    io::write_mesh(a.out, raw, w);
  } catch (const io::IoError& e) {
    print_error(e.what());
    return kExitUsage;
  }
  std::cerr << "wrote " << a.out << ": " << raw.num_vertices() << " vertices, " << raw.num_cells()
            << (raw.dim == 2 ? " triangles" : " tetrahedra") << "\n";
  return kExitOk;
}

}  // namespace revmesh
