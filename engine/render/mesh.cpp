#include "engine/render/mesh.hpp"

#include <algorithm>
#include <cmath>

namespace camber::render {

namespace {

constexpr double kPi = 3.14159265358979323846;

Vertex makeVertex(const Eigen::Vector3d& p, const Eigen::Vector3d& n, Rgb c) {
  Vertex v{};
  for (int i = 0; i < 3; ++i) {
    v.position[i] = static_cast<float>(p(i));
    v.normal[i] = static_cast<float>(n(i));
  }
  v.color[0] = c.r;
  v.color[1] = c.g;
  v.color[2] = c.b;
  return v;
}

Eigen::Vector3d toVec(const float* f) { return {f[0], f[1], f[2]}; }

// Point of a surface of revolution about z: radius r, height z, angle th.
Eigen::Vector3d revolve(double r, double z, double th) { return {r * std::cos(th), r * std::sin(th), z}; }
Eigen::Vector3d revolveNormal(double nr, double nz, double th) {
  return Eigen::Vector3d(nr * std::cos(th), nr * std::sin(th), nz).normalized();
}

}  // namespace

std::uint32_t Mesh::addVertex(const Eigen::Vector3d& p, const Eigen::Vector3d& n, Rgb c) {
  vertices.push_back(makeVertex(p, n, c));
  return static_cast<std::uint32_t>(vertices.size() - 1);
}

void Mesh::addTriangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  indices.push_back(a);
  indices.push_back(b);
  indices.push_back(c);
}

void Mesh::addQuad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                   const Eigen::Vector3d& d, const Eigen::Vector3d& n, Rgb col) {
  const std::uint32_t i0 = addVertex(a, n, col), i1 = addVertex(b, n, col), i2 = addVertex(c, n, col),
                      i3 = addVertex(d, n, col);
  addTriangle(i0, i1, i2);
  addTriangle(i0, i2, i3);
}

void Mesh::append(const Mesh& other, const Eigen::Isometry3d& T) {
  const auto base = static_cast<std::uint32_t>(vertices.size());
  vertices.reserve(vertices.size() + other.vertices.size());
  for (const Vertex& v : other.vertices) {
    Vertex w = v;
    const Eigen::Vector3d p = T * toVec(v.position), n = T.linear() * toVec(v.normal);
    for (int i = 0; i < 3; ++i) {
      w.position[i] = static_cast<float>(p(i));
      w.normal[i] = static_cast<float>(n(i));
    }
    vertices.push_back(w);
  }
  indices.reserve(indices.size() + other.indices.size());
  for (std::uint32_t i : other.indices) indices.push_back(base + i);
}

Eigen::AlignedBox3d Mesh::bounds() const {
  Eigen::AlignedBox3d b;
  for (const Vertex& v : vertices) b.extend(toVec(v.position));
  return b;
}

void Lines::add(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Rgb c) {
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  vertices.push_back(makeVertex(a, n, c));
  vertices.push_back(makeVertex(b, n, c));
}

void Lines::append(const Lines& other, const Eigen::Isometry3d& T) {
  for (const Vertex& v : other.vertices) {
    Vertex w = v;
    const Eigen::Vector3d p = T * toVec(v.position);
    for (int i = 0; i < 3; ++i) w.position[i] = static_cast<float>(p(i));
    vertices.push_back(w);
  }
}

Eigen::Matrix3d frameFromAxis(const Eigen::Vector3d& axis) {
  const Eigen::Vector3d z = axis.normalized();
  Eigen::Vector3d x = std::abs(z.dot(Eigen::Vector3d::UnitX())) >= 0.9 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX();
  x = (x - x.dot(z) * z).normalized();
  Eigen::Matrix3d F;
  F.col(0) = x;
  F.col(1) = z.cross(x);
  F.col(2) = z;
  return F;
}

Mesh boxMesh(const Eigen::Vector3d& size, Rgb c) {
  Mesh m;
  const Eigen::Vector3d h = size / 2;
  // For each axis and sign: a face with normal ±e_a, corners counter-clockwise seen from outside.
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    for (int s : {1, -1}) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n(a) = s;
      auto corner = [&](double su, double sv) {
        Eigen::Vector3d p;
        p(a) = s * h(a);
        p(u) = su * h(u);
        p(v) = sv * h(v);
        return p;
      };
      if (s > 0) m.addQuad(corner(-1, -1), corner(1, -1), corner(1, 1), corner(-1, 1), n, c);
      else m.addQuad(corner(-1, -1), corner(-1, 1), corner(1, 1), corner(1, -1), n, c);
    }
  }
  return m;
}

Lines boxEdges(const Eigen::Vector3d& size, Rgb c) {
  Lines l;
  const Eigen::Vector3d h = size / 2;
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    for (int su : {-1, 1})
      for (int sv : {-1, 1}) {
        Eigen::Vector3d p, q;
        p(a) = -h(a);
        q(a) = h(a);
        p(u) = q(u) = su * h(u);
        p(v) = q(v) = sv * h(v);
        l.add(p, q, c);
      }
  }
  return l;
}

Mesh cylinderMesh(double radius, double length, Rgb side, Rgb caps, int segments) {
  Mesh m;
  const double h = length / 2;
  for (int i = 0; i < segments; ++i) {
    const double t0 = 2 * kPi * i / segments, t1 = 2 * kPi * (i + 1) / segments;
    const std::uint32_t a = m.addVertex(revolve(radius, -h, t0), revolveNormal(1, 0, t0), side);
    const std::uint32_t b = m.addVertex(revolve(radius, -h, t1), revolveNormal(1, 0, t1), side);
    const std::uint32_t c = m.addVertex(revolve(radius, h, t1), revolveNormal(1, 0, t1), side);
    const std::uint32_t d = m.addVertex(revolve(radius, h, t0), revolveNormal(1, 0, t0), side);
    m.addTriangle(a, b, c);
    m.addTriangle(a, c, d);
  }
  for (int s : {1, -1}) {
    const Eigen::Vector3d n(0, 0, s);
    const std::uint32_t centre = m.addVertex(Eigen::Vector3d(0, 0, s * h), n, caps);
    for (int i = 0; i < segments; ++i) {
      const double t0 = 2 * kPi * i / segments, t1 = 2 * kPi * (i + 1) / segments;
      const std::uint32_t a = m.addVertex(revolve(radius, s * h, t0), n, caps);
      const std::uint32_t b = m.addVertex(revolve(radius, s * h, t1), n, caps);
      if (s > 0) m.addTriangle(centre, a, b);
      else m.addTriangle(centre, b, a);
    }
  }
  return m;
}

Lines cylinderEdges(double radius, double length, Rgb c, int segments) {
  Lines l;
  for (int s : {1, -1})
    for (int i = 0; i < segments; ++i) {
      const double t0 = 2 * kPi * i / segments, t1 = 2 * kPi * (i + 1) / segments;
      l.add(revolve(radius, s * length / 2, t0), revolve(radius, s * length / 2, t1), c);
    }
  return l;
}

Mesh sphereMesh(double radius, Rgb c, int slices, int stacks) {
  Mesh m;
  for (int j = 0; j <= stacks; ++j) {
    const double phi = kPi * j / stacks;  // from the +z pole
    for (int i = 0; i <= slices; ++i) {
      const double th = 2 * kPi * i / slices;
      const Eigen::Vector3d n(std::sin(phi) * std::cos(th), std::sin(phi) * std::sin(th), std::cos(phi));
      m.addVertex(radius * n, n, c);
    }
  }
  const auto row = static_cast<std::uint32_t>(slices + 1);
  for (int j = 0; j < stacks; ++j)
    for (int i = 0; i < slices; ++i) {
      const std::uint32_t a = static_cast<std::uint32_t>(j) * row + static_cast<std::uint32_t>(i);
      const std::uint32_t b = a + row;
      if (j > 0) m.addTriangle(a, b, a + 1);
      if (j < stacks - 1) m.addTriangle(a + 1, b, b + 1);
    }
  return m;
}

Mesh wheelMesh(double radius, double width, double rim_radius, Rgb tyre, Rgb groove, Rgb rim, Rgb holes, int segments) {
  Mesh m;
  const double R = radius, w2 = width / 2;
  const double rr = std::clamp(rim_radius, 0.2 * R, 0.9 * R);
  // Tyre profile in (r, z), from the outer bead over the tread to the inner bead: sidewall
  // bulging outwards, a rounded shoulder (quarter circle), the tread.
  const double sh = std::min(0.18 * width, 0.3 * (R - rr));
  std::vector<Eigen::Vector2d> prof;
  prof.emplace_back(rr, 0.90 * w2);
  prof.emplace_back(rr + 0.45 * (R - rr - sh), 0.99 * w2);
  prof.emplace_back(R - sh, w2);
  for (int k = 1; k <= 4; ++k) {
    const double a = 0.5 * kPi * k / 4;
    prof.emplace_back(R - sh + sh * std::sin(a), w2 - sh + sh * std::cos(a));
  }
  const size_t tread_first = prof.size() - 1;  // (R, w2 - sh)
  const int tread_bands = 5;  // across the tread: a circumferential groove in the middle band
  for (int k = 1; k <= tread_bands; ++k) prof.emplace_back(R, (w2 - sh) * (1.0 - 2.0 * k / tread_bands));
  const size_t tread_last = prof.size() - 1;
  for (size_t k = tread_first; k-- > 0;) prof.emplace_back(prof[k](0), -prof[k](1));
  // Vertex normals of the profile: mean of the adjacent segments' outward normals (-dz, dr).
  std::vector<Eigen::Vector2d> pn(prof.size(), Eigen::Vector2d::Zero());
  for (size_t k = 0; k + 1 < prof.size(); ++k) {
    const Eigen::Vector2d d = prof[k + 1] - prof[k];
    const Eigen::Vector2d n = Eigen::Vector2d(-d(1), d(0)).normalized();
    pn[k] += n;
    pn[k + 1] += n;
  }
  for (auto& n : pn) n.normalize();
  for (size_t k = tread_first; k <= tread_last; ++k) pn[k] = Eigen::Vector2d(1, 0);  // flat tread
  for (int i = 0; i < segments; ++i) {
    const double t0 = 2 * kPi * i / segments, t1 = 2 * kPi * (i + 1) / segments;
    const bool lateral_groove = i % 3 == 0;
    for (size_t k = 0; k + 1 < prof.size(); ++k) {
      const bool tread = k >= tread_first && k < tread_last;
      const bool middle = tread && k == tread_first + tread_bands / 2;
      const Rgb c = tread && (lateral_groove || middle) ? groove : tyre;
      const std::uint32_t a = m.addVertex(revolve(prof[k](0), prof[k](1), t0), revolveNormal(pn[k](0), pn[k](1), t0), c);
      const std::uint32_t b = m.addVertex(revolve(prof[k](0), prof[k](1), t1), revolveNormal(pn[k](0), pn[k](1), t1), c);
      const std::uint32_t cc = m.addVertex(revolve(prof[k + 1](0), prof[k + 1](1), t1),
                                           revolveNormal(pn[k + 1](0), pn[k + 1](1), t1), c);
      const std::uint32_t d = m.addVertex(revolve(prof[k + 1](0), prof[k + 1](1), t0),
                                          revolveNormal(pn[k + 1](0), pn[k + 1](1), t0), c);
      // Profile runs from +z to -z with r outward: (t0 -> t1) x (k -> k+1) points outward.
      m.addTriangle(a, cc, b);
      m.addTriangle(a, d, cc);
    }
  }
  // Rim on each side: the visible barrel from the bead down to the recessed disc, and the disc
  // (hub, hand holes, outer ring).
  const double zd = 0.55 * w2, zb = 0.90 * w2;
  const int sectors = 40, holes_every = 4;
  const double rings[] = {0.0, 0.22, 0.42, 0.68, 0.86, 1.0};
  for (int s : {1, -1}) {
    for (int i = 0; i < sectors; ++i) {
      const double t0 = 2 * kPi * i / sectors, t1 = 2 * kPi * (i + 1) / sectors;
      // Barrel (seen from outside we look at its inner face: normal towards the axis)
      const Eigen::Vector3d n0 = revolveNormal(-1, 0, t0), n1 = revolveNormal(-1, 0, t1);
      const std::uint32_t a = m.addVertex(revolve(rr, s * zb, t0), n0, rim);
      const std::uint32_t b = m.addVertex(revolve(rr, s * zb, t1), n1, rim);
      const std::uint32_t c = m.addVertex(revolve(rr, s * zd, t1), n1, rim);
      const std::uint32_t d = m.addVertex(revolve(rr, s * zd, t0), n0, rim);
      if (s > 0) {
        m.addTriangle(a, b, c);
        m.addTriangle(a, c, d);
      } else {
        m.addTriangle(a, c, b);
        m.addTriangle(a, d, c);
      }
      // Disc rings
      const Eigen::Vector3d n(0, 0, s);
      for (size_t k = 0; k + 1 < std::size(rings); ++k) {
        const bool hole = k == 2 && i % holes_every < holes_every / 2;
        const Rgb col = hole ? holes : k == 0 ? Rgb{rim.r * 0.85f, rim.g * 0.85f, rim.b * 0.85f} : rim;
        const double r0 = rings[k] * rr, r1 = rings[k + 1] * rr;
        const Eigen::Vector3d p0 = revolve(r0, s * zd, t0), p1 = revolve(r0, s * zd, t1), p2 = revolve(r1, s * zd, t1),
                              p3 = revolve(r1, s * zd, t0);
        if (s > 0) m.addQuad(p0, p3, p2, p1, n, col);
        else m.addQuad(p0, p1, p2, p3, n, col);
      }
    }
  }
  return m;
}

Mesh trafficConeMesh(double radius, double height, Rgb body, Rgb band, int segments) {
  Mesh m;
  if (!(radius > 0) || !(height > 0)) return m;
  const double plate = 0.04 * height, side = 1.2 * radius;
  m.append(boxMesh(Eigen::Vector3d(2 * side, 2 * side, plate), body),
           Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.5 * plate)));
  // The frustum in three rings: body, band (from 0.45 to 0.65 of the height), body.
  const double top = 0.25 * radius, h = height - plate, slope = (radius - top) / h;
  const double cut[4] = {0.0, 0.45, 0.65, 1.0};
  for (int r = 0; r < 3; ++r) {
    const double z0 = plate + cut[r] * h, z1 = plate + cut[r + 1] * h;
    const double r0 = radius - slope * (z0 - plate), r1 = radius - slope * (z1 - plate);
    const Rgb c = r == 1 ? band : body;
    for (int i = 0; i < segments; ++i) {
      const double t0 = 2 * kPi * i / segments, t1 = 2 * kPi * (i + 1) / segments;
      const std::uint32_t a = m.addVertex(revolve(r0, z0, t0), revolveNormal(1, slope, t0), c);
      const std::uint32_t b = m.addVertex(revolve(r0, z0, t1), revolveNormal(1, slope, t1), c);
      const std::uint32_t d = m.addVertex(revolve(r1, z1, t1), revolveNormal(1, slope, t1), c);
      const std::uint32_t e = m.addVertex(revolve(r1, z1, t0), revolveNormal(1, slope, t0), c);
      m.addTriangle(a, b, d);
      m.addTriangle(a, d, e);
    }
  }
  const std::uint32_t centre = m.addVertex(Eigen::Vector3d(0, 0, height), Eigen::Vector3d::UnitZ(), body);
  for (int i = 0; i < segments; ++i) {
    const double t0 = 2 * kPi * i / segments, t1 = 2 * kPi * (i + 1) / segments;
    m.addTriangle(centre, m.addVertex(revolve(top, height, t0), Eigen::Vector3d::UnitZ(), body),
                  m.addVertex(revolve(top, height, t1), Eigen::Vector3d::UnitZ(), body));
  }
  return m;
}

Mesh arrowMesh(const Eigen::Vector3d& from, const Eigen::Vector3d& vector, double radius, Rgb c) {
  Mesh m;
  const double L = vector.norm();
  if (!(L > 1e-9) || !(radius > 0)) return m;
  const double head = std::min(5.0 * radius, 0.5 * L), hr = 2.2 * radius, shaft = L - head;
  const int seg = 20;
  Mesh a;
  for (int i = 0; i < seg; ++i) {
    const double t0 = 2 * kPi * i / seg, t1 = 2 * kPi * (i + 1) / seg;
    // Shaft side
    a.addQuad(revolve(radius, 0, t0), revolve(radius, 0, t1), revolve(radius, shaft, t1), revolve(radius, shaft, t0),
              revolveNormal(1, 0, 0.5 * (t0 + t1)), c);
    // Shaft bottom
    const std::uint32_t o = a.addVertex(Eigen::Vector3d::Zero(), -Eigen::Vector3d::UnitZ(), c);
    a.addTriangle(o, a.addVertex(revolve(radius, 0, t1), -Eigen::Vector3d::UnitZ(), c),
                  a.addVertex(revolve(radius, 0, t0), -Eigen::Vector3d::UnitZ(), c));
    // Head base (annulus) and cone
    a.addQuad(revolve(radius, shaft, t0), revolve(radius, shaft, t1), revolve(hr, shaft, t1), revolve(hr, shaft, t0),
              -Eigen::Vector3d::UnitZ(), c);
    const double slope = hr / head;
    const Eigen::Vector3d nc0 = revolveNormal(1, slope, t0), nc1 = revolveNormal(1, slope, t1);
    const std::uint32_t b0 = a.addVertex(revolve(hr, shaft, t0), nc0, c), b1 = a.addVertex(revolve(hr, shaft, t1), nc1, c);
    const std::uint32_t tip = a.addVertex(Eigen::Vector3d(0, 0, L), revolveNormal(1, slope, 0.5 * (t0 + t1)), c);
    a.addTriangle(b0, b1, tip);
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = frameFromAxis(vector / L);
  T.translation() = from;
  m.append(a, T);
  return m;
}

}  // namespace camber::render
