/// \file
/// Deformations: maps phi(X, t) of material positions, t in [0, 1].
///
/// All built-ins work about the mesh's long axis: the longest side of the bounding box
/// of the rest (material) mesh; u in [0, 1] is the position along it, from the near end.
///   stretch s:  axial coordinate scaled by f = 1 + (s - 1) t from the near end (the far
///               end reaches s times the rest extent at t = 1); lateral coordinates
///               scaled about the centre line by 1 - (1 - f^-1/2) 4u(1 - u): the sides
///               bow inward for s > 1 (like an elastic bar, ends held) and outward for
///               s < 1 (`compress` is the same map, named for s < 1).
///   twist a:    rotation about the long axis through the bar's centre by t a u degrees
///               (0 at the near end, the full angle at the far end). 3D only.
///   bend a:     the long axis is bent, length kept, into a circular arc of t a degrees
///               in the plane of the long axis and the next-longest side.
///   keyframes:FILE  piecewise-linear interpolation between world-position frames of the
///               input's vertices (format in docs/manual/contract.md, "Deformations"). Vertices
///               that remeshing creates follow the frames of the input triangle/tet that contains
///               them in material space.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "reference/mesh/mesh.hpp"

namespace revmesh {

/// An axis-aligned bounding box and its longest side.
template <int D>
struct Box {
  /// The lower and upper corners.
  ///@{
  Point<D> lo, hi;
  ///@}
  int long_axis = 0;  ///< the axis (0 = x) of the longest side; the first of equal ones
};

/// The bounding box of m's alive vertices in material space.
template <int D>
Box<D> material_box(const Mesh<D>& m);

/// A deformation phi(X, t): where the material point X is in the world at time t in
/// [0, 1] (see the file comment for the built-ins). A pure function of X and t, so a run
/// is deterministic and a step can be done again in halves (step recovery).
template <int D>
class Deformation {
 public:
  /// kind: stretch | compress | twist | bend | keyframes:FILE; `amount` is the factor
  /// (stretch, compress) or the angle in degrees (twist, bend); `rest` gives the box (and,
  /// for keyframes, the input vertices). Throws std::invalid_argument with a one-line
  /// message on a bad kind, amount or keyframe file (twist in 2D included), and on an
  /// amount that takes a vertex of rest to a non-finite position.
  Deformation(const std::string& kind, double amount, const Mesh<D>& rest);
  /// phi(X, t): the world position of material point X at time t.
  Point<D> operator()(const Point<D>& X, double t) const;
  /// World position at time t of vertex v with material position X: for keyframes, an
  /// input vertex still at its rest position follows its own frames exactly.
  Point<D> of_vertex(VId v, const Point<D>& X, double t) const;
  /// The kind, as given to the constructor.
  const std::string& kind() const { return kind_; }

 private:
  struct FrameTime {
    std::size_t f0, f1;
    double w;
  };
  FrameTime frame_time(double t) const;
  // Throws std::invalid_argument if the full amount takes a vertex of rest to a
  // non-finite position.
  void refuse_non_finite(const Mesh<D>& rest) const;
  Point<D> keyframe_position(const Point<D>& X, double t) const;
  std::string kind_;
  double amount_;
  Box<D> box_;
  // keyframes: frames_[f][v] world position of input vertex v in frame f, and the input
  // mesh (material) to locate new vertices.
  std::vector<std::vector<Point<D>>> frames_;
  std::vector<Point<D>> rest_points_;
  std::vector<Simplex<D>> rest_elements_;
};

}  // namespace revmesh
