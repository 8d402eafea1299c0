/// \file
/// Conversions between the file-level RawMesh and the two-space Mesh<D>.
#pragma once

#include <string>

#include "reference/io/io.hpp"
#include "reference/mesh/mesh.hpp"

namespace revmesh {

/// The Mesh of a RawMesh of dimension D (raw.dim must be D), with an empty journal.
/// Material positions are the file's `material` data if present, else the world ones.
/// No validity is assumed; ids must be in range (the readers guarantee it).
template <int D>
Mesh<D> to_mesh(const io::RawMesh& raw) {
  const std::size_t nv = raw.num_vertices();
  std::vector<Point<D>> world(nv), material(nv);
  const bool has_material = !raw.material.empty();
  for (std::size_t v = 0; v < nv; ++v)
    for (int k = 0; k < D; ++k) {
      world[v][k] = raw.world[v * D + k];
      material[v][k] = has_material ? raw.material[v * D + k] : raw.world[v * D + k];
    }
  std::vector<Simplex<D>> elements(raw.num_cells());
  for (std::size_t e = 0; e < elements.size(); ++e)
    for (int i = 0; i <= D; ++i) elements[e][i] = raw.cells[e * (D + 1) + i];
  return Mesh<D>::from_soup(std::move(world), std::move(material), std::move(elements));
}

/// The RawMesh of m: alive vertices and elements, renumbered densely in slot order. With
/// `with_material` the material positions travel as point data (RawMesh::material).
template <int D>
io::RawMesh to_raw(const Mesh<D>& m, bool with_material) {
  io::RawMesh raw;
  raw.dim = D;
  // Sized once (the final frame of a large run is written while the mesh is in memory).
  const auto nv = static_cast<std::size_t>(m.num_vertices());
  raw.world.reserve(D * nv);
  if (with_material) raw.material.reserve(D * nv);
  raw.cells.reserve((D + 1) * static_cast<std::size_t>(m.num_elements()));
  std::vector<VId> index(m.vertex_slots(), kNone);
  for (VId v = 0; v < m.vertex_slots(); ++v) {
    if (!m.vertex_alive(v)) continue;
    index[v] = static_cast<VId>(raw.world.size() / D);
    for (int k = 0; k < D; ++k) raw.world.push_back(m.world(v)[k]);
    if (with_material)
      for (int k = 0; k < D; ++k) raw.material.push_back(m.material(v)[k]);
  }
  for (EId e = 0; e < m.element_slots(); ++e) {
    if (!m.element_alive(e)) continue;
    for (VId v : m.element(e)) raw.cells.push_back(index[v]);
  }
  return raw;
}

/// The mesh in one space only, as world coordinates of a RawMesh (no material).
template <int D>
io::RawMesh to_raw_space(const Mesh<D>& m, Space s) {
  io::RawMesh raw = to_raw(m, true);
  if (s == Space::material) raw.world = raw.material;
  raw.material.clear();
  return raw;
}

}  // namespace revmesh
