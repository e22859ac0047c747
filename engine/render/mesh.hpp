#pragma once
// Triangle meshes and line sets of the 3D scene (engine/render): plain vertex arrays that any GL
// context uploads as they are (position, normal, colour per vertex, 36 bytes). No GL here.
//
// Every builder makes its geometry around the origin (boxes, spheres) or along +z (cylinders,
// wheels, arrows); Mesh::append places it with a rigid transform.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace camber::render {

struct Rgb {
  float r = 0, g = 0, b = 0;
};

struct Vertex {
  float position[3];
  float normal[3];
  float color[3];
};
static_assert(sizeof(Vertex) == 36, "vertices are uploaded as tightly packed floats");

// Triangles, counter-clockwise seen from outside.
struct Mesh {
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;

  bool empty() const { return indices.empty(); }
  std::uint32_t addVertex(const Eigen::Vector3d& p, const Eigen::Vector3d& n, Rgb c);
  void addTriangle(std::uint32_t a, std::uint32_t b, std::uint32_t c);
  // A flat quad a-b-c-d (counter-clockwise) with its own four vertices.
  void addQuad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
               const Eigen::Vector3d& d, const Eigen::Vector3d& n, Rgb col);
  // Appends `other` moved by T (positions and normals).
  void append(const Mesh& other, const Eigen::Isometry3d& T = Eigen::Isometry3d::Identity());
  Eigen::AlignedBox3d bounds() const;
};

// Line segments: vertices in pairs (the normal is unused).
struct Lines {
  std::vector<Vertex> vertices;
  bool empty() const { return vertices.empty(); }
  void add(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Rgb c);
  void append(const Lines& other, const Eigen::Isometry3d& T = Eigen::Isometry3d::Identity());
};

// An orthonormal frame whose third column is `z` (unit); the first is ground X made
// perpendicular to it (ground Y when z is nearly along X), as the model's joint frames.
Eigen::Matrix3d frameFromAxis(const Eigen::Vector3d& z);

// Box of edge lengths `size`, centred at the origin, axis-aligned (flat faces).
Mesh boxMesh(const Eigen::Vector3d& size, Rgb c);
Lines boxEdges(const Eigen::Vector3d& size, Rgb c);
// Cylinder along z, centred, with flat caps.
Mesh cylinderMesh(double radius, double length, Rgb side, Rgb caps, int segments = 40);
Lines cylinderEdges(double radius, double length, Rgb c, int segments = 40);
Mesh sphereMesh(double radius, Rgb c, int slices = 28, int stacks = 16);
// A tyre on a rim, spin axis z, centred: tread (radius `radius`, with darker grooves so that
// spin shows), rounded shoulders, sidewalls down to `rim_radius`, and recessed rim discs on
// both sides with hand holes. `width` is the section width along z.
Mesh wheelMesh(double radius, double width, double rim_radius, Rgb tyre, Rgb groove, Rgb rim, Rgb holes,
               int segments = 72);
// A traffic cone standing on z = 0 along +z: a square base plate of side 2.4 `radius`, then a
// frustum from `radius` to a quarter of it at `height`, `body` coloured with a `band` ring at
// half height.
Mesh trafficConeMesh(double radius, double height, Rgb body, Rgb band, int segments = 16);
// An arrow from `from` along `vector` (its full length): shaft of radius `radius`, cone head.
Mesh arrowMesh(const Eigen::Vector3d& from, const Eigen::Vector3d& vector, double radius, Rgb c);

}  // namespace camber::render
