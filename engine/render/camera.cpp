#include "engine/render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace camber::render {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Anchor of the vehicle at a pose: the bodywork's reference centre moved with it (stable as the
// wheels spin), or the centre of the bounds.
Eigen::Vector3d anchor(const Scene& s, const Pose& p) {
  if (s.bodywork >= 0 && static_cast<size_t>(s.bodywork) < p.bodies.size()) {
    for (const SceneBody& b : s.bodies)
      if (b.body == s.bodywork && !b.bounds.isEmpty()) return p.bodies[static_cast<size_t>(s.bodywork)].apply(b.bounds.center());
  }
  return poseBounds(s, p).center();
}

}  // namespace

Eigen::Vector3d OrbitCamera::eye() const {
  const double ce = std::cos(elevation);
  const Eigen::Vector3d e = ce * std::cos(azimuth) * frame.col(0) + ce * std::sin(azimuth) * frame.col(1) +
                            std::sin(elevation) * frame.col(2);
  return target + distance * e;
}

Eigen::Vector3d OrbitCamera::viewDirection() const { return (target - eye()).normalized(); }

Eigen::Vector3d OrbitCamera::upVector() const {
  const double se = std::sin(elevation);
  return (-se * std::cos(azimuth) * frame.col(0) - se * std::sin(azimuth) * frame.col(1) + std::cos(elevation) * frame.col(2))
      .normalized();
}

Eigen::Vector3d OrbitCamera::rightVector() const { return viewDirection().cross(upVector()).normalized(); }

Eigen::Matrix4d OrbitCamera::view() const {
  const Eigen::Vector3d e = eye(), f = viewDirection(), u = upVector(), r = f.cross(u).normalized();
  Eigen::Matrix4d V = Eigen::Matrix4d::Identity();
  V.block<1, 3>(0, 0) = r.transpose();
  V.block<1, 3>(1, 0) = u.transpose();
  V.block<1, 3>(2, 0) = -f.transpose();
  V(0, 3) = -r.dot(e);
  V(1, 3) = -u.dot(e);
  V(2, 3) = f.dot(e);
  return V;
}

Eigen::Matrix4d OrbitCamera::projection(double aspect) const {
  const double f = 1.0 / std::tan(0.5 * fov), n = near_clip, fa = far_clip;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = f / aspect;
  P(1, 1) = f;
  P(2, 2) = (fa + n) / (n - fa);
  P(2, 3) = 2 * fa * n / (n - fa);
  P(3, 2) = -1;
  return P;
}

std::optional<Eigen::Vector2d> OrbitCamera::project(const Eigen::Vector3d& p, int width, int height) const {
  const Eigen::Vector4d c = projection(static_cast<double>(width) / height) * view() * p.homogeneous();
  if (!(c(3) > 1e-12)) return std::nullopt;
  const double x = c(0) / c(3), y = c(1) / c(3);
  return Eigen::Vector2d(0.5 * (x + 1) * width, 0.5 * (1 - y) * height);
}

void OrbitCamera::orbit(double d_azimuth, double d_elevation) {
  azimuth += d_azimuth;
  elevation = std::clamp(elevation + d_elevation, -0.5 * kPi, 0.5 * kPi);
}

void OrbitCamera::pan(double right_fraction, double up_fraction) {
  const double h = 2 * distance * std::tan(0.5 * fov);  // view height at the target
  target += -right_fraction * h * rightVector() - up_fraction * h * upVector();
}

void OrbitCamera::zoom(double factor) {
  if (factor > 0 && std::isfinite(factor)) distance = std::clamp(distance * factor, 1e-3, 1e5);
}

void OrbitCamera::fitClipping(const Eigen::AlignedBox3d& extent) {
  const Eigen::Vector3d e = eye();
  double far = distance;
  if (!extent.isEmpty())
    for (int k = 0; k < 8; ++k)
      far = std::max(far, (extent.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k)) - e).norm());
  far_clip = 1.05 * far + 1.0;
  near_clip = std::clamp(0.02 * distance, 1e-3, 2.0);
}

const char* presetName(CameraPreset p) {
  switch (p) {
    case CameraPreset::Chase: return "chase";
    case CameraPreset::Side: return "side";
    case CameraPreset::Top: return "top";
    case CameraPreset::Iso: return "iso";
  }
  return "chase";
}

std::optional<CameraPreset> parsePreset(const std::string& name) {
  for (CameraPreset p : {CameraPreset::Chase, CameraPreset::Side, CameraPreset::Top, CameraPreset::Iso})
    if (name == presetName(p)) return p;
  return std::nullopt;
}

double bodyworkHeading(const Scene& s, const Pose& p) {
  if (s.bodywork < 0 || static_cast<size_t>(s.bodywork) >= p.bodies.size()) return 0.0;
  const Eigen::Vector3d x = p.bodies[static_cast<size_t>(s.bodywork)].R * s.frame.col(0);
  return std::atan2(x.dot(s.frame.col(1)), x.dot(s.frame.col(0)));
}

OrbitCamera presetCamera(const Scene& s, const Pose& p, CameraPreset preset, double aspect) {
  OrbitCamera c;
  c.frame = s.frame;
  c.fov = 40 * kDeg;
  switch (preset) {
    case CameraPreset::Chase:
      c.azimuth = bodyworkHeading(s, p) + kPi;
      c.elevation = 18 * kDeg;
      break;
    case CameraPreset::Side:
      c.azimuth = -0.5 * kPi;
      c.elevation = 4 * kDeg;
      break;
    case CameraPreset::Top:
      c.azimuth = kPi;
      c.elevation = 0.5 * kPi;
      break;
    case CameraPreset::Iso:
      c.azimuth = -0.25 * kPi;
      c.elevation = 30 * kDeg;
      break;
  }
  // Frame the bodies: centre their box in the camera's axes, then the smallest distance at which
  // every point lies inside 90 % of the field of view (chase: 75 %, to show the road around).
  const std::vector<Eigen::Vector3d> pts = boundingPoints(s, p);
  c.target = Eigen::Vector3d::Zero();
  c.distance = 1.0;
  const Eigen::Vector3d f = c.viewDirection(), u = c.upVector(), r = c.rightVector();
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(inf), hi = Eigen::Vector3d::Constant(-inf);
  for (const Eigen::Vector3d& q : pts) {
    const Eigen::Vector3d k(q.dot(r), q.dot(u), q.dot(f));
    lo = lo.cwiseMin(k);
    hi = hi.cwiseMax(k);
  }
  const Eigen::Vector3d mid = 0.5 * (lo + hi);
  c.target = mid(0) * r + mid(1) * u + mid(2) * f;
  const double fill = preset == CameraPreset::Chase ? 0.75 : 0.9;
  const double ty = fill * std::tan(0.5 * c.fov), tx = ty * aspect;
  // The exact distance at which every point is inside the 90 % field for this target
  auto fit = [&] {
    double d = 0.0, zmin = inf;
    for (const Eigen::Vector3d& q : pts) {
      const Eigen::Vector3d v = q - c.target;
      const double x = std::abs(v.dot(r)), y = std::abs(v.dot(u)), z = v.dot(f);
      d = std::max({d, x / tx - z, y / ty - z});
      zmin = std::min(zmin, z);
    }
    return std::max({d, -zmin + 0.05 * s.size, 0.05 * s.size, 1e-3});
  };
  // Perspective makes the near side larger: move the target until the projected bounds are
  // centred in the image, then fit again
  for (int iter = 0; iter < 4; ++iter) {
    c.distance = fit();
    const Eigen::Vector3d e = c.target - c.distance * f;
    double x0 = inf, x1 = -inf, y0 = inf, y1 = -inf;
    for (const Eigen::Vector3d& q : pts) {
      const Eigen::Vector3d v = q - e;
      const double z = std::max(v.dot(f), 1e-6);
      x0 = std::min(x0, v.dot(r) / z);
      x1 = std::max(x1, v.dot(r) / z);
      y0 = std::min(y0, v.dot(u) / z);
      y1 = std::max(y1, v.dot(u) / z);
    }
    c.target += c.distance * (0.5 * (x0 + x1) * r + 0.5 * (y0 + y1) * u);
  }
  c.distance = fit();
  c.fitClipping(s.extent);
  return c;
}

OrbitCamera followCamera(const OrbitCamera& c, const Scene& s, const Pose& from, const Pose& to, CameraPreset preset) {
  OrbitCamera n = c;
  if (!s.vehicle && s.bodywork < 0) return n;  // mechanisms: the camera stays
  const Eigen::Vector3d a0 = anchor(s, from), a1 = anchor(s, to);
  Eigen::Vector3d offset = c.target - a0;
  if (preset == CameraPreset::Chase) {
    const double dpsi = bodyworkHeading(s, to) - bodyworkHeading(s, from);
    const Eigen::Vector3d up = s.frame.col(2);
    offset = Eigen::AngleAxisd(dpsi, up) * offset;
    n.azimuth += dpsi;
  }
  n.target = a1 + offset;
  n.fitClipping(s.extent);
  return n;
}

}  // namespace camber::render
