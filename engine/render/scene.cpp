#include "engine/render/scene.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "engine/core/errors.hpp"
#include "engine/maneuvers/iso3888.hpp"
#include "engine/multibody/partition.hpp"
#include "engine/multibody/semi_recursive.hpp"
#include "engine/tires/contact.hpp"

namespace camber::render {

namespace {

std::atomic<std::uint64_t> g_scene_id{0};

Rgb scaled(Rgb c, float k) { return {c.r * k, c.g * k, c.b * k}; }
Rgb mix(Rgb a, Rgb b, double t) {
  const auto f = static_cast<float>(std::clamp(t, 0.0, 1.0));
  return {a.r + (b.r - a.r) * f, a.g + (b.g - a.g) * f, a.b + (b.b - a.b) * f};
}

// The nearest of 1, 2, 5 x 10^k to v (> 0) on a logarithmic scale.
double roundNice(double v) {
  const double e = std::floor(std::log10(v));
  const double base = std::pow(10.0, e);
  double best = base, dist = std::numeric_limits<double>::infinity();
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    const double d = std::abs(std::log(m * base / v));
    if (d < dist) {
      dist = d;
      best = m * base;
    }
  }
  return best;
}

Eigen::Vector3d comOf(const Body& b) { return {b.com[0].value, b.com[1].value, b.com[2].value}; }

// The centre a shape is drawn at (see the header: an all-zero centre means "at the com").
Eigen::Vector3d shapeCentre(const Body& b) {
  if (b.shape.center.isZero(0.0)) return comOf(b);
  return b.shape.center;
}

double shapeVolume(const Shape& s) {
  switch (s.kind) {
    case Shape::Kind::Box: return s.size(0) * s.size(1) * s.size(2);
    case Shape::Kind::Cylinder: return 3.14159265358979 * s.size(0) * s.size(0) * s.size(1);
    case Shape::Kind::Sphere: return 4.18879020478639 * s.size(0) * s.size(0) * s.size(0);
    case Shape::Kind::None: break;
  }
  return 0.0;
}

Eigen::Isometry3d placed(const Eigen::Vector3d& centre, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = centre;
  return T;
}

// The road's height as drawn: the contact's surface, except that a random profile (whose height
// road.hpp continues linearly in y beyond its tracks) is drawn out to 1 m beyond its tracks and
// faded to the flat ground over the next metre (no wheel runs there).
double drawnHeight(const Road& road, double x, double y) {
  if (!road.profile) return road.height(x, y);
  const double band = road.profile->spec().half_track + 1.0;
  if (std::abs(y) <= band) return road.height(x, y);
  return road.height(x, std::clamp(y, -band, band)) * std::max(0.0, 1.0 - (std::abs(y) - band));
}

// The road surface over [x0, x1] x [y0, y1]: strips across the road, sampled finely over the
// bumps (which span the whole width) and over a random profile (at an eighth of its shortest
// wavelength along x, every 0.25 m across its two tracks), painted by height (drawnHeight).
Mesh roadMesh(const Road& road, double x0, double x1, double y0, double y1, double gx0, double gx1, std::vector<double>& xs) {
  xs.clear();
  // 5 m strips over the grid's range [gx0, gx1], 50 m beyond, the bumps finely
  for (double x = gx0; x < gx1; x += 5.0) xs.push_back(x);
  for (double x = gx0; x > x0; x -= 50.0) xs.push_back(x);
  for (double x = gx1; x < x1; x += 50.0) xs.push_back(x);
  xs.push_back(x0);
  xs.push_back(x1);
  for (const SpeedBump& b : road.bumps) {
    const int n = 40;
    for (int i = 0; i <= n; ++i) {
      const double x = b.x_start + b.length * i / n;
      if (x > x0 && x < x1) xs.push_back(x);
    }
  }
  const RoadProfile* prof = road.profile.get();
  double yband = 0;  // the profile's band |y| <= yband, drawn as the contact sees it
  if (prof) {
    yband = prof->spec().half_track + 1.0;
    const double dx = 1.0 / (8.0 * prof->spec().n_max);
    for (double x = std::max(x0, prof->x0()); x < std::min(x1, prof->x1()); x += dx) xs.push_back(x);
  }
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end(), [](double a, double b) { return std::abs(a - b) < 1e-6; }), xs.end());
  std::vector<double> ys;
  const int ny0 = std::max(2, static_cast<int>(std::ceil((y1 - y0) / 50.0)) + 1);
  for (int j = 0; j < ny0; ++j) ys.push_back(y0 + (y1 - y0) * j / (ny0 - 1));
  if (prof) {
    for (double y = -yband; y <= yband + 1e-9; y += 0.25) ys.push_back(y);
    ys.push_back(-yband - 1.0);
    ys.push_back(yband + 1.0);
  }
  std::sort(ys.begin(), ys.end());
  ys.erase(std::unique(ys.begin(), ys.end(), [](double a, double b) { return std::abs(a - b) < 1e-6; }), ys.end());
  Mesh m;
  double hmax = 0;
  for (const SpeedBump& b : road.bumps) hmax = std::max(hmax, b.height);
  const double hprof = prof ? 2.0 * prof->rms() : 0.0;
  for (double x : xs) {
    for (double y : ys) {
      const bool outside = prof && std::abs(y) > yband + 1e-9;
      const double h = drawnHeight(road, x, y);
      const Eigen::Vector3d n = outside ? Eigen::Vector3d::UnitZ() : road.normal(x, y);
      Rgb c = hmax > 0 ? mix(colors::kRoad, colors::kBump, 1.6 * std::max(0.0, h) / hmax) : colors::kRoad;
      if (!outside && prof && hprof > 0 && x > prof->x0() && x < prof->x1()) {
        // The profile's stretch: crests lighter, troughs darker than the road, ±2 r.m.s. full scale.
        c = h >= 0 ? mix(colors::kRoad, colors::kBump, h / hprof) : mix(colors::kRoad, Rgb{0.12f, 0.12f, 0.13f}, -h / hprof);
      }
      m.addVertex(Eigen::Vector3d(x, y, h), n, c);
    }
  }
  const auto row = static_cast<std::uint32_t>(ys.size());
  for (size_t i = 0; i + 1 < xs.size(); ++i)
    for (std::uint32_t j = 0; j + 1 < row; ++j) {
      const std::uint32_t a = static_cast<std::uint32_t>(i) * row + j, b = a + row;
      m.addTriangle(a, b, b + 1);
      m.addTriangle(a, b + 1, a + 1);
    }
  return m;
}

}  // namespace

const char* roleName(Role r) {
  switch (r) {
    case Role::Bodywork: return "bodywork";
    case Role::Suspension: return "suspension";
    case Role::Wheel: return "wheel";
    case Role::Part: return "part";
  }
  return "part";
}

Rgb colors::part(int index) {
  static constexpr Rgb palette[] = {{0.90f, 0.50f, 0.12f}, {0.16f, 0.60f, 0.58f}, {0.55f, 0.36f, 0.75f},
                                    {0.55f, 0.62f, 0.18f}, {0.25f, 0.45f, 0.80f}, {0.80f, 0.25f, 0.30f}};
  return palette[static_cast<size_t>(index) % std::size(palette)];
}

Eigen::Isometry3d BodyPose::isometry() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = p;
  return T;
}

Scene buildScene(const Model& m, const SimulationResult* run) {
  Scene s;
  s.id = ++g_scene_id;
  s.model = m.name;

  // World orientation: up against gravity, forward = ground x perpendicular to it
  Eigen::Vector3d up = m.gravity.norm() > 0 ? Eigen::Vector3d(-m.gravity.normalized()) : Eigen::Vector3d::UnitZ();
  Eigen::Vector3d fwd = std::abs(up.dot(Eigen::Vector3d::UnitX())) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  fwd = (fwd - fwd.dot(up) * up).normalized();
  s.frame.col(0) = fwd;
  s.frame.col(1) = up.cross(fwd);
  s.frame.col(2) = up;

  // Tires and the bodies that carry them
  std::vector<int> tires_on(m.bodies.size(), 0);
  double radius_sum = 0;
  for (size_t k = 0; k < m.forces.size(); ++k) {
    const ForceElement& e = m.forces[k];
    if (e.kind != ForceElement::Kind::Tire || e.body_a < 0 || !e.tire) continue;
    SceneTire t;
    t.force = static_cast<int>(k);
    t.body = e.body_a;
    t.name = e.name;
    t.center = e.pa;
    t.axis = e.axis.normalized();
    t.radius = e.tire->UNLOADED_RADIUS > 0 ? e.tire->UNLOADED_RADIUS : 0.3;
    t.width = e.tire->WIDTH;
    s.tires.push_back(t);
    ++tires_on[static_cast<size_t>(e.body_a)];
    radius_sum += t.radius;
  }
  for (SceneTire& t : s.tires) {
    if (t.width > 0) continue;
    const Body& b = m.bodies[static_cast<size_t>(t.body)];
    t.width = b.shape.kind == Shape::Kind::Cylinder ? b.shape.size(1) / tires_on[static_cast<size_t>(t.body)] : 0.35 * t.radius;
  }
  s.vehicle = !s.tires.empty();
  s.bodywork = m.vehicle.present ? m.vehicle.bodywork : -1;

  // Size of the model at the reference configuration
  Eigen::AlignedBox3d ref;
  for (const Body& b : m.bodies) {
    ref.extend(comOf(b));
    if (b.shape.kind != Shape::Kind::None) {
      const Eigen::Vector3d c = shapeCentre(b);
      const double r = b.shape.kind == Shape::Kind::Box ? 0.5 * b.shape.size.norm()
                       : b.shape.kind == Shape::Kind::Cylinder ? std::hypot(b.shape.size(0), 0.5 * b.shape.size(1))
                                                               : b.shape.size(0);
      ref.extend(c + Eigen::Vector3d::Constant(r));
      ref.extend(c - Eigen::Vector3d::Constant(r));
    }
  }
  for (const SceneTire& t : s.tires) {
    ref.extend(t.center + Eigen::Vector3d::Constant(t.radius));
    ref.extend(t.center - Eigen::Vector3d::Constant(t.radius));
  }
  s.size = std::max(ref.diagonal().norm(), 1e-3);
  const double marker = std::max(0.012 * s.size, 0.005);

  // Roles: wheels carry tires; bodywork is the vehicle's body and the large boxes like it
  const double bodywork_volume =
      s.bodywork >= 0 ? shapeVolume(m.bodies[static_cast<size_t>(s.bodywork)].shape) : 0.0;
  int part_index = 0;
  for (size_t i = 0; i < m.bodies.size(); ++i) {
    const Body& b = m.bodies[i];
    SceneBody sb;
    sb.body = static_cast<int>(i);
    sb.name = b.name;
    if (tires_on[i] > 0) sb.role = Role::Wheel;
    else if (s.vehicle || m.vehicle.present)
      sb.role = static_cast<int>(i) == s.bodywork ||
                        (b.shape.kind == Shape::Kind::Box && bodywork_volume > 0 && shapeVolume(b.shape) >= 0.25 * bodywork_volume)
                    ? Role::Bodywork
                    : Role::Suspension;
    else sb.role = Role::Part;
    const Rgb col = sb.role == Role::Bodywork ? colors::kBodywork
                    : sb.role == Role::Suspension ? colors::kSuspension
                    : sb.role == Role::Wheel      ? colors::kRim
                                                  : colors::part(part_index++);
    const Rgb edge = sb.role == Role::Bodywork ? colors::kBodyworkEdge : scaled(col, 0.55f);
    const Eigen::Vector3d c = shapeCentre(b);
    switch (b.shape.kind) {
      case Shape::Kind::Box:
        sb.mesh.append(boxMesh(b.shape.size, col), placed(c));
        if (sb.role == Role::Bodywork) sb.edges.append(boxEdges(b.shape.size, edge), placed(c));
        break;
      case Shape::Kind::Cylinder:
        if (sb.role == Role::Wheel) break;  // drawn as its tires' wheels
        sb.mesh.append(cylinderMesh(b.shape.size(0), b.shape.size(1), col, scaled(col, 0.85f)), placed(c, frameFromAxis(b.shape.axis)));
        break;
      case Shape::Kind::Sphere: sb.mesh.append(sphereMesh(b.shape.size(0), col), placed(c)); break;
      case Shape::Kind::None:
        if (sb.role != Role::Wheel) sb.mesh.append(sphereMesh(marker, col, 16, 10), placed(comOf(b)));
        break;
    }
    for (const SceneTire& t : s.tires) {
      if (t.body != static_cast<int>(i)) continue;
      const ForceElement& e = m.forces[static_cast<size_t>(t.force)];
      const double rim = e.tire->RIM_RADIUS > 0 ? e.tire->RIM_RADIUS : 0.55 * t.radius;
      sb.mesh.append(wheelMesh(t.radius, t.width, rim, colors::kTyre, colors::kTyreGroove, colors::kRim, colors::kRimHoles),
                     placed(t.center, frameFromAxis(t.axis)));
    }
    sb.bounds = sb.mesh.bounds();
    s.bodies.push_back(std::move(sb));
  }

  // The area the run covers (centres of mass of every body over time), else the model
  Eigen::AlignedBox3d area = ref;
  if (run) {
    for (const Body& b : m.bodies) {
      const Channel* cx = run->find("pos." + b.name + ".x");
      const Channel* cy = run->find("pos." + b.name + ".y");
      const Channel* cz = run->find("pos." + b.name + ".z");
      if (!cx || !cy || !cz) continue;
      for (size_t k = 0; k < cx->values.size() && k < cy->values.size() && k < cz->values.size(); ++k)
        area.extend(Eigen::Vector3d(cx->values[k], cy->values[k], cz->values[k]));
    }
    const Eigen::Vector3d lo = area.min() - Eigen::Vector3d::Constant(0.5 * s.size);
    const Eigen::Vector3d hi = area.max() + Eigen::Vector3d::Constant(0.5 * s.size);
    area.extend(lo);
    area.extend(hi);
  }

  if (s.vehicle) {
    // Vehicles: the road (z up, as the tire contact assumes) and a 1 m grid on it
    s.ground = 0.0;
    const double gx0 = std::floor(area.min()(0) - 25), gx1 = std::ceil(area.max()(0) + 25);
    const double gy0 = std::floor(area.min()(1) - 15), gy1 = std::ceil(area.max()(1) + 15);
    std::vector<double> xs;
    s.road = roadMesh(m.road, gx0 - 600, gx1 + 600, gy0 - 600, gy1 + 600, gx0, gx1, xs);
    s.extent = s.road.bounds();
    const double lift = 0.01;
    for (double y = gy0; y <= gy1 + 1e-9; y += 1.0) {
      const bool major = std::fmod(std::abs(y), 5.0) < 1e-9;
      const Rgb c = major ? colors::kGridMajor : colors::kGrid;
      double xa = gx0;
      for (double x : xs) {
        if (x <= gx0) continue;
        const double xb = std::min(x, gx1);
        s.grid.add(Eigen::Vector3d(xa, y, drawnHeight(m.road, xa, y) + lift),
                   Eigen::Vector3d(xb, y, drawnHeight(m.road, xb, y) + lift), c);
        xa = xb;
        if (xb >= gx1) break;
      }
    }
    // The lines across the road: straight over bumps (constant in y); over a random profile
    // broken where the drawn surface is.
    std::vector<double> cross{gy0, gy1};
    if (m.road.profile) {
      const double band = m.road.profile->spec().half_track + 1.0;
      for (double y = -band - 1.0; y <= band + 1.0 + 1e-9; y += 0.25)
        if (y > gy0 && y < gy1) cross.push_back(y);
      std::sort(cross.begin(), cross.end());
    }
    for (double x = gx0; x <= gx1 + 1e-9; x += 1.0) {
      const bool major = std::fmod(std::abs(x), 5.0) < 1e-9;
      for (size_t i = 0; i + 1 < cross.size(); ++i)
        s.grid.add(Eigen::Vector3d(x, cross[i], drawnHeight(m.road, x, cross[i]) + lift),
                   Eigen::Vector3d(x, cross[i + 1], drawnHeight(m.road, x, cross[i + 1]) + lift),
                   major ? colors::kGridMajor : colors::kGrid);
    }
    // A lane change's course: the cone lanes of its gated sections (ISO 3888-1, laneGates), a
    // cone at both ends of each lane edge and at most 5 m apart between them.
    for (const Driver& dr : m.drivers) {
      if (!dr.follower || !(dr.follower->vehicle_width > 0)) continue;
      const Mesh cone = trafficConeMesh(0.15, 0.5, colors::kCone, colors::kConeBand);
      for (const LaneGate& g : laneGates(dr.follower->path, dr.follower->vehicle_width)) {
        const int n = std::max(1, static_cast<int>(std::ceil((g.x1 - g.x0) / 5.0 - 1e-9)));
        for (int i = 0; i <= n; ++i) {
          const double x = g.x0 + (g.x1 - g.x0) * i / n;
          for (double side : {-1.0, 1.0}) {
            const double y = g.yc + side * 0.5 * g.width;
            s.road.append(cone, Eigen::Isometry3d(Eigen::Translation3d(x, y, drawnHeight(m.road, x, y))));
          }
        }
      }
    }
    // Tire force arrows: the static load per tire about twice the wheel radius
    double mass = 0;
    for (const Body& b : m.bodies) mass += b.mass.value;
    const double load = mass * m.gravity.norm() / static_cast<double>(s.tires.size());
    const double radius = radius_sum / static_cast<double>(s.tires.size());
    if (load > 0 && radius > 0) s.force_scale = 1.0 / roundNice(load / (2.0 * radius));
  } else {
    // Mechanisms: a grid on the plane below them, perpendicular to up
    const Eigen::Vector3d fw = s.frame.col(0), lf = s.frame.col(1), upv = s.frame.col(2);
    double lo = std::numeric_limits<double>::infinity(), f0 = lo, f1 = -lo, l0 = lo, l1 = -lo;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d p = area.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k));
      lo = std::min(lo, p.dot(upv));
      f0 = std::min(f0, p.dot(fw));
      f1 = std::max(f1, p.dot(fw));
      l0 = std::min(l0, p.dot(lf));
      l1 = std::max(l1, p.dot(lf));
    }
    s.ground = lo - 0.25 * s.size;
    const double step = roundNice(s.size / 8.0), half = 1.5 * s.size;
    const double a0 = std::floor((0.5 * (f0 + f1) - half) / step) * step, a1 = std::ceil((0.5 * (f0 + f1) + half) / step) * step;
    const double b0 = std::floor((0.5 * (l0 + l1) - half) / step) * step, b1 = std::ceil((0.5 * (l0 + l1) + half) / step) * step;
    auto P = [&](double a, double b) { return Eigen::Vector3d(a * fw + b * lf + s.ground * upv); };
    for (double a = a0; a <= a1 + 1e-9 * step; a += step) s.grid.add(P(a, b0), P(a, b1), colors::kGrid);
    for (double b = b0; b <= b1 + 1e-9 * step; b += step) s.grid.add(P(a0, b), P(a1, b), colors::kGrid);
    s.extent.extend(P(a0, b0));
    s.extent.extend(P(a1, b1));
    s.extent.extend(P(a0, b1));
    s.extent.extend(P(a1, b0));
  }
  s.extent.extend(area);
  return s;
}

// ---- poses ---------------------------------------------------------------------------------

struct PoseSampler::Impl {
  explicit Impl(const Model& m) : model(m), d(model) {}
  Model model;      // own copy: d points at it
  Data<double> d;
  bool run = false;
  std::vector<double> times;
  std::vector<std::vector<double>> q;  // per coordinate
  struct TireChannels {
    int force = -1;
    std::string name;
    std::vector<double> fx, fy, fz;
  };
  std::vector<TireChannels> tires;  // in Scene::tires order (Tire elements in model order)
  VecX<double> z_assembled;
};

PoseSampler::PoseSampler(const Model& m, const SimulationResult* run) : impl_(std::make_unique<Impl>(m)) {
  Impl& I = *impl_;
  for (size_t k = 0; k < I.model.forces.size(); ++k) {
    const ForceElement& e = I.model.forces[k];
    if (e.kind != ForceElement::Kind::Tire || e.body_a < 0 || !e.tire) continue;
    Impl::TireChannels tc;
    tc.force = static_cast<int>(k);
    tc.name = e.name;
    I.tires.push_back(tc);
  }
  if (run && !run->channels.empty() && !run->channels[0].values.empty()) {
    I.run = true;
    I.times = run->channels[0].values;
    for (int k = 0; k < I.model.nq(); ++k) {
      const std::string name = "q." + I.model.coordName(k);
      const Channel* c = run->find(name);
      if (!c || c->values.size() != I.times.size())
        throw InputError(I.model.file, "", "the run has no channel \"" + name + "\" with one value per time (the 3D view needs every joint coordinate)");
      I.q.push_back(c->values);
    }
    for (Impl::TireChannels& tc : I.tires) {
      const Channel *fx = run->find("tire." + tc.name + ".fx"), *fy = run->find("tire." + tc.name + ".fy"),
                    *fz = run->find("tire." + tc.name + ".fz");
      if (fx && fy && fz && fx->values.size() == I.times.size() && fy->values.size() == I.times.size() &&
          fz->values.size() == I.times.size()) {
        tc.fx = fx->values;
        tc.fy = fy->values;
        tc.fz = fz->values;
      }
    }
  } else {
    assemble(I.d, 0.0);
    I.z_assembled = I.d.z;
  }
}

PoseSampler::~PoseSampler() = default;
PoseSampler::PoseSampler(PoseSampler&&) noexcept = default;
PoseSampler& PoseSampler::operator=(PoseSampler&&) noexcept = default;

bool PoseSampler::hasRun() const { return impl_->run; }
double PoseSampler::startTime() const { return impl_->run ? impl_->times.front() : 0.0; }
double PoseSampler::endTime() const { return impl_->run ? impl_->times.back() : 0.0; }

Pose PoseSampler::at(double t) {
  Impl& I = *impl_;
  Pose pose;
  size_t i0 = 0, i1 = 0;
  double w = 0.0;
  if (I.run) {
    const std::vector<double>& T = I.times;
    if (!(t > T.front())) t = T.front();  // also NaN
    if (t > T.back()) t = T.back();
    const size_t hi = static_cast<size_t>(std::upper_bound(T.begin(), T.end(), t) - T.begin());
    i1 = std::min(hi, T.size() - 1);
    i0 = i1 > 0 ? i1 - 1 : 0;
    if (hi >= T.size()) i0 = i1 = T.size() - 1;
    const double dt = T[i1] - T[i0];
    w = dt > 0 ? (t - T[i0]) / dt : 0.0;
    for (size_t k = 0; k < I.q.size(); ++k)
      I.d.z(static_cast<Eigen::Index>(k)) = (1 - w) * I.q[k][i0] + w * I.q[k][i1];
    pose.t = t;
  } else {
    I.d.z = I.z_assembled;
    pose.t = 0.0;
  }
  positionKinematics(I.d);
  pose.bodies.resize(I.model.bodies.size());
  for (size_t b = 0; b < I.model.bodies.size(); ++b) {
    const int n = I.model.bodies[b].node;
    if (n < 0) continue;
    pose.bodies[b].R = I.d.R[static_cast<size_t>(n)];
    pose.bodies[b].p = I.d.p[static_cast<size_t>(n)];
  }
  if (I.run) {
    for (const Impl::TireChannels& tc : I.tires) {
      const ForceElement& e = I.model.forces[static_cast<size_t>(tc.force)];
      TireForce f;
      f.name = tc.name;
      const BodyPose& bp = pose.bodies[static_cast<size_t>(e.body_a)];
      const Eigen::Vector3d C = bp.apply(e.pa), a = (bp.R * e.axis).normalized();
      const ContactGeometry<double> g = diskContact<double>(C, a, e.tire->UNLOADED_RADIUS, I.model.road);
      f.contact = g.point;
      if (!tc.fz.empty()) {
        const double fx = (1 - w) * tc.fx[i0] + w * tc.fx[i1], fy = (1 - w) * tc.fy[i0] + w * tc.fy[i1],
                     fz = (1 - w) * tc.fz[i0] + w * tc.fz[i1];
        f.in_contact = fz > 0;
        f.force = fx * g.ex + fy * g.ey + fz * g.normal;
      }
      pose.tires.push_back(f);
    }
  }
  return pose;
}

// Points that bound the bodies at a pose: box corners of every body's mesh, and for wheels the
// rims of the tire cylinders (which do not change as the wheel spins).
std::vector<Eigen::Vector3d> boundingPoints(const Scene& s, const Pose& p) {
  std::vector<Eigen::Vector3d> pts;
  auto poseOf = [&](int body) {
    return static_cast<size_t>(body) < p.bodies.size() ? p.bodies[static_cast<size_t>(body)] : BodyPose{};
  };
  for (const SceneBody& b : s.bodies) {
    if (b.bounds.isEmpty() || b.role == Role::Wheel) continue;
    const BodyPose bp = poseOf(b.body);
    for (int k = 0; k < 8; ++k) pts.push_back(bp.apply(b.bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k))));
  }
  for (const SceneTire& t : s.tires) {
    const BodyPose bp = poseOf(t.body);
    const Eigen::Vector3d c = bp.apply(t.center), a = (bp.R * t.axis).normalized();
    const Eigen::Matrix3d F = frameFromAxis(a);
    for (int k = 0; k < 24; ++k) {
      const double th = 2 * 3.14159265358979323846 * k / 24;
      const Eigen::Vector3d r = t.radius * (std::cos(th) * F.col(0) + std::sin(th) * F.col(1));
      pts.push_back(c + r + 0.5 * t.width * a);
      pts.push_back(c + r - 0.5 * t.width * a);
    }
  }
  if (pts.empty()) pts.push_back(Eigen::Vector3d::Zero());
  return pts;
}

Eigen::AlignedBox3d poseBounds(const Scene& s, const Pose& p) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& q : boundingPoints(s, p)) box.extend(q);
  return box;
}

}  // namespace camber::render
