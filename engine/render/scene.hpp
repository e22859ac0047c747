#pragma once
// The 3D scene of a model (no GL, no Qt): triangle meshes of every body at the reference
// configuration, wheels for the tires, the road and a ground grid, coloured by role; and the
// poses of the bodies at a time of a run (or as assembled at t = 0), computed by the engine's
// own position kinematics from the recorded joint coordinates. Rendered by GlRenderer
// (gl_renderer.hpp) in any OpenGL 3.3 context: the Qt 3D view and `camber render` (OSMesa).
//
// What is drawn (docs/rendering.md):
//   - every body's Shape (box, cylinder along its axis, sphere) at its `center`; a shape whose
//     centre is [0, 0, 0] while the body's centre of mass is elsewhere is drawn at the centre of
//     mass (models that leave `center` out mean that); a body without a shape gets a small sphere
//     at its centre of mass;
//   - one wheel (tyre with tread on a rim) per Tire force element, at the tire's centre, spin
//     axis, UNLOADED_RADIUS, WIDTH and RIM_RADIUS (the body's cylinder shape then is not drawn:
//     dual tires on one wheel body are two wheels);
//   - vehicles (a model with tires): the road z = h(x, y) (flat plus the speed bumps, painted),
//     over the area of the run and well beyond, and a 1 m grid on it (5 m lines stronger); a
//     lane change's cones along the edges of its gated lanes (engine/maneuvers/iso3888.hpp);
//     other models: a grid on the plane below the mechanism, perpendicular to gravity.
// Roles: Bodywork (the vehicle block's bodywork and every body with a box at least a quarter of
// its volume), Wheel (bodies that carry a tire), Suspension (every other body of a vehicle),
// Part (bodies of a model without tires: a palette by body index).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/integration/simulation.hpp"
#include "engine/model/model.hpp"
#include "engine/render/mesh.hpp"

namespace camber::render {

enum class Role { Bodywork, Suspension, Wheel, Part };
const char* roleName(Role r);

// The palette (linear RGB in [0, 1]); docs/rendering.md lists it.
namespace colors {
inline constexpr Rgb kSky{0.62f, 0.74f, 0.88f};  // background (and the fog)
inline constexpr Rgb kBodywork{0.80f, 0.17f, 0.13f};
inline constexpr Rgb kBodyworkEdge{0.45f, 0.06f, 0.04f};
inline constexpr Rgb kSuspension{0.30f, 0.46f, 0.74f};
inline constexpr Rgb kTyre{0.07f, 0.07f, 0.075f};
inline constexpr Rgb kTyreGroove{0.17f, 0.17f, 0.17f};
inline constexpr Rgb kRim{0.80f, 0.80f, 0.82f};
inline constexpr Rgb kRimHoles{0.22f, 0.22f, 0.24f};
inline constexpr Rgb kRoad{0.40f, 0.40f, 0.42f};
inline constexpr Rgb kBump{0.92f, 0.74f, 0.10f};
inline constexpr Rgb kGrid{0.55f, 0.55f, 0.58f};
inline constexpr Rgb kGridMajor{0.72f, 0.72f, 0.75f};
inline constexpr Rgb kForce{0.93f, 0.16f, 0.78f};
inline constexpr Rgb kCone{0.95f, 0.36f, 0.05f};      // a lane change's cones
inline constexpr Rgb kConeBand{0.93f, 0.93f, 0.93f};  // their reflective band
Rgb part(int index);  // the palette of Part bodies
}  // namespace colors

struct SceneBody {
  int body = -1;  // index into Model::bodies
  std::string name;
  Role role = Role::Part;
  Mesh mesh;    // at the reference configuration, ground axes (moves with the body)
  Lines edges;  // outline (box edges, cylinder rims), same frame
  Eigen::AlignedBox3d bounds;  // of `mesh`
};

struct SceneTire {
  int force = -1, body = -1;  // Model::forces / Model::bodies index
  std::string name;
  Eigen::Vector3d center, axis;  // reference configuration
  double radius = 0, width = 0;
};

struct Scene {
  std::uint64_t id = 0;  // unique per buildScene call: renderers key their GPU copy on it
  std::string model;
  // Orientation of the world for cameras and the grid: columns forward, left, up (ground axes).
  // Up is against gravity (z when there is none); forward is ground x made perpendicular to up.
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
  bool vehicle = false;  // has tires (and so a road)
  int bodywork = -1;     // body the chase camera follows (-1: none)
  std::vector<SceneBody> bodies;
  std::vector<SceneTire> tires;
  Mesh road;            // empty for mechanisms
  Lines grid;
  double ground = 0.0;  // height of the road plane / grid along `up` [m]
  Eigen::AlignedBox3d extent;  // of the road and grid
  double force_scale = 0.0;    // tire force arrows [m/N] (a round number of N per m)
  double size = 1.0;           // characteristic size of the model [m] (for markers, arrows)
};

// Builds the scene of `m`. With a run, the road and grid cover the area the bodies cross
// (from the pos.<body>.x|y|z channels); without one, the model's neighbourhood.
Scene buildScene(const Model& m, const SimulationResult* run = nullptr);

// The pose of every body: ground position x = R x_ref + p of a point given at the reference
// configuration.
struct BodyPose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d apply(const Eigen::Vector3d& x) const { return R * x + p; }
  Eigen::Isometry3d isometry() const;
};

// A tire force at its contact point (ground axes): F = fx ex + fy ey + fz n in the contact
// frame of the rigid-disk contact (engine/tires/contact.hpp) at that pose.
struct TireForce {
  std::string name;
  Eigen::Vector3d contact = Eigen::Vector3d::Zero(), force = Eigen::Vector3d::Zero();
  bool in_contact = false;
};

struct Pose {
  double t = 0.0;
  std::vector<BodyPose> bodies;  // indexed like Model::bodies
  std::vector<TireForce> tires;  // indexed like Scene::tires; empty without a run
};

// Poses of a model's bodies from a run's joint coordinates (channels q.<joint>.<coord>,
// channels[0] the time), interpolated linearly between samples and put into the engine's
// position kinematics (engine/multibody, Data<double>), or, without a run, as the engine
// assembles the model at t = 0. Keeps its own copy of the model and of the channels it needs.
class PoseSampler {
 public:
  // Throws InputError when the run lacks a coordinate channel, or (without a run) when the
  // model cannot be assembled (the message of `camber check`).
  explicit PoseSampler(const Model& m, const SimulationResult* run = nullptr);
  ~PoseSampler();
  PoseSampler(PoseSampler&&) noexcept;
  PoseSampler& operator=(PoseSampler&&) noexcept;

  bool hasRun() const;
  double startTime() const;  // 0 without a run
  double endTime() const;    // 0 without a run
  // The pose at t (clamped to the run); without a run the assembled pose whatever t.
  Pose at(double t);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Points that bound the bodies at a pose (ground axes): the corners of every body's box, and for
// wheels points on the rims of the tire cylinders (so that the bounds do not change as a wheel
// spins); and their axis-aligned box.
std::vector<Eigen::Vector3d> boundingPoints(const Scene& s, const Pose& p);
Eigen::AlignedBox3d poseBounds(const Scene& s, const Pose& p);

}  // namespace camber::render
