#pragma once
// The constant description of a multibody system: bodies, joints expanded into elementary
// mobilities ("nodes" of the open tree), loop-closure constraints, force elements, drivers and
// named parameters. It is built once by the loader (engine/io/model_loader) and never changed
// during an evaluation; every evaluation works in a separate mutable workspace (Data<S>).
//
// Geometry convention: every point and direction in the model is given in ground axes at the
// reference configuration, where all joint coordinates are zero ("hardpoint" style, as vehicle
// data are published). Hence the local frame of every node coincides with ground at the
// reference configuration, and body-fixed data need no transformation before use.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/model/expression.hpp"
#include "engine/road/road.hpp"
#include "engine/tires/tir_file.hpp"

namespace camber {

// A numeric model value: a constant, a reference to a named parameter, or an expression of
// parameters (the one way values enter the model, so that later stages can differentiate with
// respect to them).
struct Real {
  Real() = default;
  Real(double v, int p = -1, ExprPtr e = nullptr) : value(v), param(p), expr(std::move(e)) {}
  double value = 0.0;  // value at load time (the parameter's value when param >= 0)
  int param = -1;      // index into Model::parameters, or -1 for a constant
  ExprPtr expr;        // an expression of parameters (then param is -1), e.g. "$track / 2"
  bool parametric() const { return param >= 0 || expr != nullptr; }
};
using Real3 = std::array<Real, 3>;
bool parametric(const Real3& r);
// An expression tree of a Real (a constant, a parameter or its expression).
ExprPtr toExpr(const Real& r);
// |b − a| as a Real: a constant when neither point depends on a parameter, else an expression
// (the default length of a distance constraint or a spring between parametric hardpoints).
Real distanceReal(const Real3& a, const Real3& b);

struct Parameter {
  std::string name, unit, description;
  double value = 0.0;
  double lower = 0.0, upper = 0.0;  // bounds for normalisation and optimisation
  bool bounds_declared = false;     // lower and upper given in the model file (not the ±50 % default)
  bool design = true;               // a design parameter (chosen by default for sensitivities)
};

// A scalar function of time (drivers, applied loads). Its numeric data may be parameters.
struct TimeFunction {
  enum class Kind { Constant, Ramp, Sine, Table } kind = Kind::Constant;
  // Constant: a. Ramp: from a at t <= t0 to b at t >= t0 + duration, quintic smoothstep
  // (C2: continuous velocity and acceleration). Sine: a + b sin(2π f (t - t0)) for t >= t0.
  Real a, b, t0, duration, frequency;
  // Table: (t_i, v_i) with linear or natural-cubic-spline interpolation, constant beyond ends.
  std::vector<double> times, values;
  bool cubic = false;
  std::vector<double> spline_m;  // second derivatives of the natural cubic spline
};

struct Shape {
  enum class Kind { None, Box, Cylinder, Sphere } kind = Kind::None;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: lengths; cylinder: radius, length; sphere: radius
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // cylinder axis
};

struct Body {
  std::string name;
  Real mass;
  Real3 com;                   // centre of mass, reference configuration [m]
  std::array<Real, 6> inertia; // about the com, ground axes at reference: Ixx Iyy Izz Ixy Ixz Iyz [kg m²]
  int node = -1;               // tree node the body moves with (-1: fixed to ground)
  int joint = -1;              // the joint that attaches it to its parent (-1 for ground)
  Shape shape;
};

// One elementary mobility of the open tree: a rotation about, or a translation along, an axis
// fixed in the parent node. Node k carries joint coordinate z[k]; parents come first.
struct Node {
  enum class Kind { Revolute, Prismatic } kind = Kind::Revolute;
  int parent = -1;                       // parent node, -1 = ground
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit axis, parent-node frame
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // point on a rotation axis, parent-node frame
  int joint = -1;                        // user joint this mobility belongs to
  std::vector<int> path;                 // this node and all its ancestors, root last
  // A hardpoint: the point as parameter expressions (parametric: it depends on a parameter;
  // Data::node_point then holds it in the scalar type and `point` its current value).
  Real3 point_r;
  bool parametric = false;
  // The axis as parameter expressions (axis_parametric: it depends on a parameter, a revolute or
  // prismatic tree joint's; Data::node_axis then holds it, normalised, in the scalar type and
  // `axis` its current value).
  Real3 axis_r;
  bool axis_parametric = false;
};

enum class JointType { Revolute, Prismatic, Cylindrical, Spherical, Universal, Free, Rigid };

struct Joint {
  std::string name;
  JointType type = JointType::Revolute;
  int parent = -1, child = -1;           // body indices, -1 = ground
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Real3 point_r;                         // the point as given (parameter expressions allowed)
  bool parametric = false;               // the point depends on a parameter (a hardpoint)
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();  // columns: joint x, y, z (z = axis)
  Real3 axis_r;                          // the axis as given, when it depends on a parameter
  bool axis_parametric = false;          // (revolute and prismatic tree joints only)
  bool cut = false;                      // closes a loop: becomes constraint equations
  std::vector<int> coords;               // coordinates (= nodes) of a tree joint
  std::vector<std::string> coord_names;
  std::vector<Real> initial, initial_rate;
};

// A joint frame (columns x, y, z) about the unit axis z: x is `x_hint` made perpendicular to z,
// or, without a usable hint (none, or within 1e-6 of parallel to z), ground X (ground Y when
// |z · X| ≥ 0.9) made perpendicular; y = z × x.
Eigen::Matrix3d jointFrameAbout(const Eigen::Vector3d& z, const Eigen::Vector3d* x_hint = nullptr);

// A geometric constraint primitive between tree nodes (a, b, c; -1 = ground). Every loop
// closure is a set of these rows.
struct ConstraintRow {
  enum class Kind {
    PointAlong,  // (P_b - P_a) · n_c = 0, n_c a unit vector fixed in node c
    Dot,         // u_a · v_b - value = 0
    Distance     // ½ (|P_b - P_a|² - L²) = 0
  } kind = Kind::PointAlong;
  int a = -1, b = -1, c = -1;
  Eigen::Vector3d pa = Eigen::Vector3d::Zero(), pb = Eigen::Vector3d::Zero(), u = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();  // points / vectors in the nodes' frames (reference axes)
  Real length;                   // Distance only
  double value = 0.0;            // Dot only
  int source = -1;               // index into Model::constraints
  // Hardpoints: pa and pb as parameter expressions; parametric when either depends on a
  // parameter (Data::row_pa/row_pb then hold them in the scalar type, pa/pb their values).
  Real3 pa_r, pb_r;
  bool parametric = false;
};

struct Constraint {
  std::string name;
  std::string kind;  // "cut revolute", "distance", ...
  int first_row = 0, rows = 0;
};

// A closed-loop steering driver (ISO 3888-1 lane change): a single-point preview controller on a
// reference path y_ref(x) drives the steering coordinate through a second-order actuator whose
// angle δ and rate are two states in Data::xc from index `state`:
//   δ̈ = ωn² (δ_cmd − δ) − 2 ζ ωn δ̇,   δ_cmd = gain · e,
//   e = cos ψ (y_ref(P_x) − P_y): the path's lateral offset at the preview point P, `preview`
//   metres ahead of the driver's point (x = eye_x on the bodywork's centre line) along the
//   heading ψ. The bodywork's pose is read from its free joint (x, y, yaw coordinates).
// A two-point driver adds a near point: δ_cmd = gain · e + near_gain · e_n, e_n the same offset
// at `near_preview` metres ahead of the driver's point (the far point anticipates the path, the
// near one holds the vehicle on it).
struct LanePath {
  // y_ref(x): 0 before x0, up to `offset` over [x0 + l1, x0 + l1 + l2] (quintic smoothstep), held
  // over l3, back to 0 over l4, 0 after (the centre line of the ISO 3888-1 lanes).
  double x0 = 0, l1 = 15, l2 = 30, l3 = 25, l4 = 25, l5 = 15, offset = 3.5;
};
struct PathFollower {
  LanePath path;
  double preview = 15.0;   // [m] preview distance (speed × preview time)
  double gain = 0.05;      // [rad of actuator per m of lateral error]
  double near_preview = 0.0;  // [m] the near point's preview distance
  double near_gain = 0.0;     // [rad of actuator per m] its gain (0: a single-point driver)
  double vehicle_width = 0.0;  // [m] the width the course's cone lanes are laid out for (drawn)
  double eye_x = 0.0;      // [m] the driver's point, reference x on the bodywork
  double wn = 12.6, zeta = 0.7;  // actuator natural frequency [rad/s] and damping ratio
  int cx = -1, cy = -1, cyaw = -1;  // the bodywork free joint's x, y, yaw coordinates
  Eigen::Vector3d joint_point = Eigen::Vector3d::Zero();  // that joint's point (reference)
};

struct Driver {
  int coord = -1;
  TimeFunction f;
  std::string name;
  std::shared_ptr<const PathFollower> follower;  // closed loop (then f is not used)
  int state = -1;                                // its two states in Data::xc
};

struct ForceElement {
  enum class Kind {
    PointSpringDamper,  // linear spring with free length + linear or tabulated damper
    JointSpringDamper,  // on one joint coordinate
    TorsionSpring,      // relative rotation of two bodies about an axis
    AppliedForce,       // force vector (function of time) on a body point
    AppliedTorque,      // torque vector (function of time) on a body
    Tire,               // Pacejka tire on a wheel body, contact with Model::road
    DriveTorque         // torque of a speed controller on a wheel, reacted on its carrier
  } kind = Kind::PointSpringDamper;
  std::string name;
  int body_a = -1, body_b = -1;        // body indices (-1 ground)
  Eigen::Vector3d pa = Eigen::Vector3d::Zero(), pb = Eigen::Vector3d::Zero();
  // PointSpringDamper: its end points as parameter expressions (spring seats, damper mounts as
  // hardpoints; Data::force_pa/force_pb in the scalar type when parametric).
  Real3 pa_r, pb_r;
  bool parametric = false;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX(), ref = Eigen::Vector3d::UnitY();
  Real stiffness, free_length, damping, preload;
  std::vector<double> damper_v, damper_f;  // tabulated damper force(velocity), if not empty
  // Piecewise-linear damper of the paper (Fig. 2b), force as tension (positive in rebound):
  // v ≥ 0 (extension, rebound): c1 v up to v11, then slope c2;
  // v < 0 (compression): c3 v down to v22 (< 0), then slope c4. Continuous at the knees.
  bool knee_damper = false;
  Real c1, c2, c3, c4, v11, v22;
  Real knee_smoothing;  // half-width of the blend at each breakpoint [m/s]; 0: sharp knees
  // Tire: wheel centre and spin axis (reference), side, properties.
  std::shared_ptr<const TireProperties> tire;
  TireSide side = TireSide::Left;
  // Tire: first-order relaxation of the slips (transient slip, engine/forces/force_elements.hpp):
  // two states in Data::xc from index `state` on (α', then κ'); -1 without (Model::indexTireStates).
  bool relaxation = false;
  int state = -1;
  int controller = -1;                     // DriveTorque: which controller
  int coord = -1;                          // JointSpringDamper
  TimeFunction fx, fy, fz;                 // applied load components, ground axes
  bool body_axes = false;                  // applied load components in body axes
};

// PI speed controller: drive torque T = kp (v* - v) + ki ∫(v* - v) dt, clipped at ±limit,
// v the forward speed of `body` (its com velocity along its own x axis). Its integral is an
// extra state of the equations of motion.
struct SpeedController {
  std::string name;
  int body = -1;
  Real target, kp, ki, limit;
  std::vector<int> outputs;  // DriveTorque force elements it drives (torque split equally)
};

// Which bodies and coordinates are "the vehicle" (for vehicle channels and maneuvers).
struct VehicleInfo {
  bool present = false;
  int bodywork = -1;            // body whose accelerations and attitude are reported
  int steering_coord = -1;      // kinematically driven steering actuator coordinate δ
  double steering_ratio = 0.0;  // steering-wheel angle per actuator angle (0: not given)
  std::vector<int> cyclic;      // coordinates free in equilibrium (x, y, yaw, wheel spins)
  std::vector<int> spin;        // wheel spin coordinates (rates solved in equilibrium)
  // The sprung mass (the bodywork's pieces): its roll and pitch are their mass-weighted means
  // (vehicle.sprung.roll|pitch). Default: the bodywork alone.
  std::vector<int> sprung;
};

// A named measuring point fixed to a body (a seat, a sensor): channels point.<name>.* of its
// position, velocity and acceleration (docs/model-format.md, "points").
struct MeasuringPoint {
  std::string name, description;
  int body = -1;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // reference configuration, ground axes [m]
  bool at_cg = false;          // position computed: the whole model's centre of mass at reference
  bool accelerometer = false;  // also point.<name>.sensor.x|y|z: what a body-fixed accelerometer reads
};

struct Model {
  std::string name, file;
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);
  Real3 gravity_real;
  std::vector<Parameter> parameters;
  std::vector<Body> bodies;
  std::vector<Joint> joints;
  std::vector<Node> nodes;  // one per joint coordinate, parents first
  std::vector<Constraint> constraints;
  std::vector<ConstraintRow> rows;
  std::vector<Driver> drivers;
  std::vector<ForceElement> forces;
  std::vector<int> driven;  // driven[k] = driver index of coordinate k, or -1
  std::vector<SpeedController> controllers;
  Road road;
  VehicleInfo vehicle;
  std::vector<MeasuringPoint> points;

  int nq() const { return static_cast<int>(nodes.size()); }
  // States besides the coordinates and rates (Data::xc): each controller's integral, then two
  // per tire with relaxation, then two per closed-loop driver. indexTireStates() numbers the
  // tires' and drivers' after any change of ForceElement::relaxation or Driver::follower.
  int extraStates() const;
  void indexTireStates();
  int ncons() const { return static_cast<int>(rows.size()); }
  int findBody(const std::string& n) const;
  int findParameter(const std::string& n) const;
  std::string coordName(int k) const;  // "<joint>.<coordinate>"
  // Set a named parameter's value, and the current values of the hardpoints that depend on it.
  void setParameter(int index, double value);
  // The value of a Real or Real3 at the parameters' current values.
  double valueOf(const Real& r) const;
  Eigen::Vector3d valueOf(const Real3& r) const;
  // Recompute the double geometry of every parametric hardpoint (joint, node, constraint and
  // spring points, default lengths) from the parameters' current values.
  void refreshGeometry();
  bool hasParametricGeometry() const;
};

}  // namespace camber
