#include "engine/io/model_loader.hpp"

#include "engine/tires/pac2002.hpp"

#include "engine/io/atomic_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <Eigen/Eigenvalues>
#include <filesystem>
#include <functional>
#include <set>

#include "engine/io/json_reader.hpp"
#include "engine/model/time_function.hpp"

namespace camber {
namespace {

// Names become channel names (CSV headers) and file names (sensitivity outputs): safe characters only.
void checkName(const JsonIn& where, const char* kind, const std::string& name) {
  if (!isSafeFileComponent(name))
    where.fail(std::string("the ") + kind + " name \"" + escapeForMessage(name) +
               "\" may hold only letters, digits, '_', '-', '.', '+' and '=' (1 to 200 characters): names become "
               "channel and file names");
}

}  // namespace
namespace {

Road parseRoad(const JsonIn& j, const Model& m) {
  j.allowKeys({"mu", "bumps", "profile", "description"});
  Road r;
  if (j.has("mu")) r.mu = j["mu"].constant(&m);
  if (j.has("profile")) {
    // A random profile after ISO 8608 (engine/road/road.hpp, docs/maneuvers.md).
    const JsonIn p = j["profile"];
    p.allowKeys({"class", "gd0", "waviness", "seed", "x_start", "length", "ramp", "n_min", "n_max", "components",
                 "half_track", "description"});
    RoadProfileSpec s;
    if (p.has("class") == p.has("gd0")) p.fail("give the ISO 8608 road class (\"class\": \"A\" ... \"H\") or \"gd0\" [m³], one of them");
    if (p.has("class")) {
      s.road_class = p["class"].string();
      try {
        s.gd0 = iso8608ClassGd0(s.road_class);
      } catch (const std::invalid_argument&) {
        p["class"].fail("expected an ISO 8608 road class \"A\" ... \"H\", found \"" + s.road_class + "\"");
      }
    } else {
      s.gd0 = p["gd0"].positive();
    }
    if (p.has("waviness")) s.waviness = p["waviness"].positive();
    if (p.has("seed")) {
      const double seed = p["seed"].number();
      if (seed < 0 || seed != std::floor(seed) || seed > 9007199254740992.0) p["seed"].fail("expected a whole number >= 0");
      s.seed = static_cast<unsigned long long>(seed);
    }
    if (p.has("x_start")) s.x_start = p["x_start"].number();
    if (!std::isfinite(s.x_start)) p["x_start"].fail("expected a finite number [m]");
    if (p.has("length")) s.length = p["length"].positive();
    if (p.has("ramp")) s.ramp = p["ramp"].positive();
    if (!(s.length > 2 * s.ramp)) p["length"].fail("the profile must be longer than its two fade ramps (2 × ramp) [m]");
    if (p.has("n_min")) s.n_min = p["n_min"].positive();
    if (p.has("n_max")) s.n_max = p["n_max"].positive();
    if (!(s.n_max > s.n_min)) p["n_max"].fail("expected n_max > n_min [cycles/m]");
    if (s.n_max > 20.0) p["n_max"].fail("at most 20 cycles/m (wavelengths under 5 cm are below a tire's contact patch)");
    if (s.n_min < 1e-4) p["n_min"].fail("at least 1e-4 cycles/m (wavelengths up to 10 km)");
    if (s.waviness > 10) p["waviness"].fail("expected a waviness w from 0 to 10 (ISO 8608: 2)");
    if (p.has("components")) {
      const double c = p["components"].positive();
      if (c != std::floor(c) || c > 10000) p["components"].fail("expected a whole number from 1 to 10000");
      s.components = static_cast<int>(c);
    }
    // The table costs length × 20 n_max nodes × components cosines per track (about 1 s per 1e6).
    if (s.length * s.n_max * s.components > 2e6)
      p["length"].fail("length × n_max × components is at most 2e6 (the profile's table takes 20 nodes per shortest "
                       "wavelength and sums every component at each): " + formatNumber(s.length) + " m × " +
                       formatNumber(s.n_max) + " cycles/m × " + std::to_string(s.components) + " components");
    if (p.has("half_track")) s.half_track = p["half_track"].positive();
    r.profile = std::make_shared<const RoadProfile>(s);
  }
  if (j.has("bumps")) {
    const JsonIn bs = j["bumps"];
    for (size_t i = 0; i < bs.size(); ++i) {
      const JsonIn b = bs.at(i);
      b.allowKeys({"x_start", "length", "height"});
      r.bumps.push_back(SpeedBump{b["x_start"].constant(&m), b["length"].constant(&m), b["height"].constant(&m)});
    }
  }
  validateRoad(r, j.file(), j.pointer());
  return r;
}

JointType parseJointType(const JsonIn& j) {
  const std::string s = j.string();
  if (s == "revolute") return JointType::Revolute;
  if (s == "prismatic") return JointType::Prismatic;
  if (s == "cylindrical") return JointType::Cylindrical;
  if (s == "spherical") return JointType::Spherical;
  if (s == "universal") return JointType::Universal;
  if (s == "free") return JointType::Free;
  if (s == "rigid") return JointType::Rigid;
  j.fail("unknown joint type \"" + s +
         "\" (expected revolute, prismatic, cylindrical, spherical, universal, free or rigid)");
}

// Elementary mobilities of each joint type, in the joint frame (x, y, z columns).
struct Mobility {
  Node::Kind kind;
  int axis;  // 0 = x, 1 = y, 2 = z of the joint frame
  const char* name;
};
std::vector<Mobility> mobilities(JointType t) {
  using K = Node::Kind;
  switch (t) {
    case JointType::Revolute: return {{K::Revolute, 2, "angle"}};
    case JointType::Prismatic: return {{K::Prismatic, 2, "s"}};
    case JointType::Cylindrical: return {{K::Prismatic, 2, "s"}, {K::Revolute, 2, "angle"}};
    case JointType::Universal: return {{K::Revolute, 2, "angle1"}, {K::Revolute, 0, "angle2"}};
    case JointType::Spherical:
      return {{K::Revolute, 2, "yaw"}, {K::Revolute, 1, "pitch"}, {K::Revolute, 0, "roll"}};
    case JointType::Free:
      return {{K::Prismatic, 0, "x"}, {K::Prismatic, 1, "y"}, {K::Prismatic, 2, "z"},
              {K::Revolute, 2, "yaw"}, {K::Revolute, 1, "pitch"}, {K::Revolute, 0, "roll"}};
    case JointType::Rigid: return {};
  }
  return {};
}

TimeFunction parseTimeFunction(const JsonIn& j, const Model& m) {
  TimeFunction f;
  if (j.json().is_number() || j.json().is_string()) {
    f.kind = TimeFunction::Kind::Constant;
    f.a = j.real(m);
    return f;
  }
  j.requireObject();
  const std::string type = j["type"].string();
  if (type == "constant") {
    j.allowKeys({"type", "value"});
    f.a = j["value"].real(m);
  } else if (type == "ramp" || type == "step") {
    // step: 0 to amplitude; ramp: from -> to. Both start at t0 and last `duration`.
    if (type == "ramp") {
      j.allowKeys({"type", "from", "to", "t0", "duration"});
      f.a = j["from"].real(m);
      f.b = j["to"].real(m);
    } else {
      j.allowKeys({"type", "amplitude", "t0", "duration"});
      f.a = Real{0.0, -1};
      f.b = j["amplitude"].real(m);
    }
    f.kind = TimeFunction::Kind::Ramp;
    f.t0 = j["t0"].real(m);
    f.duration = j["duration"].real(m);
    if (!(f.duration.value > 0)) j["duration"].fail("expected a positive duration [s]");
  } else if (type == "sine") {
    j.allowKeys({"type", "offset", "amplitude", "frequency", "t0"});
    f.kind = TimeFunction::Kind::Sine;
    f.a = j.has("offset") ? j["offset"].real(m) : Real{};
    f.b = j["amplitude"].real(m);
    f.frequency = j["frequency"].real(m);
    f.t0 = j.has("t0") ? j["t0"].real(m) : Real{};
    if (!(f.frequency.value > 0)) j["frequency"].fail("expected a positive frequency [Hz]");
  } else if (type == "table") {
    j.allowKeys({"type", "points", "interpolation"});
    f.kind = TimeFunction::Kind::Table;
    const JsonIn pts = j["points"];
    if (pts.size() < 2) pts.fail("a table needs at least 2 points [[t, value], ...]");
    for (size_t i = 0; i < pts.size(); ++i) {
      const JsonIn p = pts.at(i);
      if (p.size() != 2) p.fail("expected a pair [t, value]");
      f.times.push_back(p.at(0).number());
      f.values.push_back(p.at(1).number());
      if (i > 0 && !(f.times[i] > f.times[i - 1])) p.at(0).fail("table times must increase strictly");
    }
    const std::string interp = j.has("interpolation") ? j["interpolation"].string() : "linear";
    if (interp != "linear" && interp != "cubic")
      j["interpolation"].fail("expected \"linear\" or \"cubic\" (natural spline)");
    f.cubic = interp == "cubic";
    prepareSpline(f);
  } else {
    j["type"].fail("unknown function type \"" + type + "\" (expected constant, ramp, step, sine or table)");
  }
  return f;
}

void checkInertia(const JsonIn& j, const Eigen::Matrix3d& I) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
  const Eigen::Vector3d ev = es.eigenvalues();
  const double scale = std::max(1e-300, ev.cwiseAbs().maxCoeff());
  if (ev.minCoeff() < -1e-9 * scale)
    j.fail("inertia tensor is not positive semi-definite (principal moments " +
           formatNumber(ev(0)) + ", " + formatNumber(ev(1)) + ", " + formatNumber(ev(2)) + " kg m²)");
  if (ev(0) + ev(1) < ev(2) * (1 - 1e-9))
    j.fail("inertia violates the triangle inequality (principal moments " + formatNumber(ev(0)) +
           " + " + formatNumber(ev(1)) + " < " + formatNumber(ev(2)) + " kg m²): no rigid body has it");
}

class Builder {
 public:
  Builder(const nlohmann::json& doc, std::string file) : root_(doc, file) { m_.file = file; }

  Model build(const std::map<std::string, double>& overrides) {
    root_.allowKeys({"name", "description", "gravity", "parameters", "bodies", "joints",
                     "constraints", "drivers", "forces", "units", "run", "road", "controllers", "vehicle", "points"});
    if (root_.has("run")) root_["run"].allowKeys({"t_end", "study_t_end", "dt_out", "rtol", "atol", "description"});
    if (root_.has("units") && root_["units"].string() != "SI")
      root_["units"].fail("only \"SI\" units are supported (m, kg, s, N, rad)");
    m_.name = root_.has("name") ? root_["name"].string() : m_.file;
    parameters(overrides);
    m_.gravity_real = root_.has("gravity") ? root_["gravity"].real3(m_)
                                           : Real3{Real{0, -1}, Real{0, -1}, Real{-9.81, -1}};
    m_.gravity = {m_.gravity_real[0].value, m_.gravity_real[1].value, m_.gravity_real[2].value};
    bodies();
    joints();
    if (root_.has("constraints")) constraints();
    m_.driven.assign(static_cast<size_t>(m_.nq()), -1);
    if (root_.has("drivers")) drivers();
    if (root_.has("road")) m_.road = parseRoad(root_["road"], m_);
    if (root_.has("controllers")) controllers();
    if (root_.has("forces")) forces();
    if (root_.has("vehicle")) vehicle();
    if (root_.has("points")) points();
    for (size_t c = 0; c < m_.controllers.size(); ++c)
      if (m_.controllers[c].outputs.empty())
        throw InputError(m_.file, "/controllers/" + std::to_string(c),
                         "controller \"" + m_.controllers[c].name + "\" drives no wheel (add a drive_torque force naming it)");
    m_.indexTireStates();
    return std::move(m_);
  }

 private:
  void parameters(const std::map<std::string, double>& overrides) {
    if (root_.has("parameters")) {
      const JsonIn ps = root_["parameters"];
      ps.requireObject();
      for (auto it = ps.json().begin(); it != ps.json().end(); ++it) {
        const JsonIn p = ps[it.key()];
        p.allowKeys({"value", "unit", "description", "lower", "upper", "design"});
        Parameter par;
        par.name = it.key();
        checkName(p, "parameter", par.name);
        par.value = p["value"].number();
        par.unit = p.has("unit") ? p["unit"].string() : "";
        par.description = p.has("description") ? p["description"].string() : "";
        par.lower = p.has("lower") ? p["lower"].number() : 0.5 * par.value;
        par.upper = p.has("upper") ? p["upper"].number() : 1.5 * par.value;
        if (par.lower > par.upper) std::swap(par.lower, par.upper);
        par.bounds_declared = p.has("lower") && p.has("upper");
        par.design = p.has("design") ? p["design"].boolean() : true;
        m_.parameters.push_back(par);
      }
    }
    for (const auto& [name, v] : overrides) {
      const int i = m_.findParameter(name);
      if (i < 0) {
        std::string list;
        for (const auto& p : m_.parameters) list += (list.empty() ? "" : ", ") + p.name;
        throw InputError(m_.file, "/parameters", "--set names unknown parameter \"" + name +
                                                     "\" (declared: " + (list.empty() ? "none" : list) + ")");
      }
      m_.parameters[static_cast<size_t>(i)].value = v;
    }
  }

  // A point of the reference configuration: [x, y, z] in ground axes (numbers, parameters or
  // expressions), or {"body": NAME, "offset": [dx, dy, dz]}: relative to that body's centre of
  // mass (ground axes at the reference configuration, the model's frame convention), so that a
  // point on a body follows the body's own position parameters.
  Real3 point(const JsonIn& j) const {
    if (!j.json().is_object()) return j.real3(m_);
    j.allowKeys({"body", "offset"});
    const int b = bodyRef(j["body"]);
    if (b < 0) j["body"].fail("a point relative to ground is a point: give [x, y, z]");
    const Real3& c = m_.bodies[static_cast<size_t>(b)].com;
    const Real3 o = j["offset"].real3(m_);
    Real3 out;
    for (size_t i = 0; i < 3; ++i) {
      if (!c[i].parametric() && !o[i].parametric()) {
        out[i] = Real{c[i].value + o[i].value};
        continue;
      }
      out[i] = Real{c[i].value + o[i].value, -1, exprBinary(Expr::Op::Add, toExpr(c[i]), toExpr(o[i]))};
    }
    return out;
  }

  // A point read with point(), its value at the parameters' values and whether it is a hardpoint.
  void readPoint(const JsonIn& j, Real3& r, Eigen::Vector3d& v, bool& is_parametric) const {
    r = point(j);
    v = m_.valueOf(r);
    is_parametric = is_parametric || parametric(r);
  }

  int bodyRef(const JsonIn& j) const {
    const std::string n = j.string();
    const int b = m_.findBody(n);
    if (b == -2) j.fail("unknown body \"" + n + "\"");
    return b;
  }

  void bodies() {
    const JsonIn bs = root_["bodies"];
    // Resources known up front: the workspace holds dense matrices of the coordinates (mass
    // matrix, Jacobians), so memory grows with the square of the model's size. A documented
    // limit, raised with CAMBER_MAX_BODIES, refuses what would exhaust memory instead of trying.
    size_t limit = 1000;
    if (const char* env = std::getenv("CAMBER_MAX_BODIES")) {
      char* end = nullptr;
      const unsigned long long v = std::strtoull(env, &end, 10);
      if (end && *end == 0 && v > 0) limit = static_cast<size_t>(v);
    }
    if (bs.json().is_array() && bs.size() > limit)
      bs.fail("the model has " + std::to_string(bs.size()) + " bodies; at most " + std::to_string(limit) +
              " are accepted (memory grows with the square of the coordinates; set CAMBER_MAX_BODIES to raise the limit)");
    std::set<std::string> names;
    for (size_t i = 0; i < bs.size(); ++i) {
      const JsonIn b = bs.at(i);
      b.allowKeys({"name", "mass", "com", "inertia", "shape", "description"});
      Body bd;
      bd.name = b["name"].string();
      checkName(b["name"], "body", bd.name);
      if (bd.name == "ground") b["name"].fail("\"ground\" is reserved for the fixed frame");
      if (!names.insert(bd.name).second) b["name"].fail("duplicate body name \"" + bd.name + "\"");
      bd.mass = b["mass"].real(m_);
      if (!(bd.mass.value > 0)) b["mass"].fail("mass must be positive [kg], found " + formatNumber(bd.mass.value));
      bd.com = b["com"].real3(m_);
      const JsonIn in = b["inertia"];
      if (in.json().is_array()) {
        if (in.size() != 6) in.fail("expected [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] (kg m², about the centre of mass)");
        for (size_t k = 0; k < 6; ++k) bd.inertia[k] = in.at(k).real(m_);
      } else {
        in.allowKeys({"Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"});
        const char* keys[6] = {"Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"};
        for (size_t k = 0; k < 6; ++k) bd.inertia[k] = in.has(keys[k]) ? in[keys[k]].real(m_) : Real{};
      }
      const auto& I = bd.inertia;
      Eigen::Matrix3d Im;
      Im << I[0].value, I[3].value, I[4].value, I[3].value, I[1].value, I[5].value, I[4].value, I[5].value, I[2].value;
      checkInertia(in, Im);
      if (b.has("shape")) bd.shape = shape(b["shape"]);
      m_.bodies.push_back(bd);
    }
    if (m_.bodies.empty()) bs.fail("a model needs at least one body");
  }

  Shape shape(const JsonIn& s) const {
    s.allowKeys({"type", "size", "radius", "length", "center", "axis"});
    Shape sh;
    const std::string t = s["type"].string();
    if (t == "box") {
      sh.kind = Shape::Kind::Box;
      sh.size = s["size"].vec3();
    } else if (t == "cylinder") {
      sh.kind = Shape::Kind::Cylinder;
      sh.size = {s["radius"].positive(), s["length"].positive(), 0};
      if (s.has("axis")) sh.axis = s["axis"].unitVec3();
    } else if (t == "sphere") {
      sh.kind = Shape::Kind::Sphere;
      sh.size = {s["radius"].positive(), 0, 0};
    } else {
      s["type"].fail("unknown shape \"" + t + "\" (expected box, cylinder or sphere)");
    }
    if (s.has("center")) sh.center = s["center"].vec3();
    return sh;
  }

  // Joint frame: z = axis, x = x_axis (made orthogonal) or any perpendicular.
  static Eigen::Matrix3d jointFrame(const JsonIn& j, const Model* m, bool needs_axis) {
    Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
    if (j.has("axis")) z = j["axis"].unitVec3(m);
    else if (needs_axis) j.fail("missing required member \"axis\"");
    if (!j.has("x_axis")) return jointFrameAbout(z);
    const Eigen::Vector3d x = j["x_axis"].unitVec3(m);
    if ((x - z * z.dot(x)).norm() < 1e-6) j["x_axis"].fail("x_axis must not be parallel to axis");
    return jointFrameAbout(z, &x);
  }

  void joints() {
    const JsonIn js = root_["joints"];
    const size_t nb = m_.bodies.size();
    std::vector<int> tree_joint(nb, -1);
    std::set<std::string> names;
    // Pass 1: parse, decide tree vs cut (a joint whose child already has a parent is a cut).
    for (size_t i = 0; i < js.size(); ++i) {
      const JsonIn j = js.at(i);
      j.allowKeys({"name", "type", "parent", "child", "point", "axis", "x_axis", "initial",
                   "initial_rate", "cut", "description"});
      Joint jt;
      jt.name = j["name"].string();
      checkName(j["name"], "joint", jt.name);
      if (!names.insert(jt.name).second) j["name"].fail("duplicate joint name \"" + jt.name + "\"");
      jt.type = parseJointType(j["type"]);
      jt.parent = bodyRef(j["parent"]);
      jt.child = bodyRef(j["child"]);
      if (jt.child < 0) j["child"].fail("the child of a joint cannot be ground (swap parent and child)");
      if (jt.child == jt.parent) j["child"].fail("a joint cannot connect a body to itself");
      const bool axial = jt.type == JointType::Revolute || jt.type == JointType::Prismatic ||
                         jt.type == JointType::Cylindrical || jt.type == JointType::Universal;
      jt.frame = jointFrame(j, &m_, axial);
      if (j.has("axis")) {
        // An axis that depends on parameters (a wishbone pivot axis's inclination): carried in
        // the scalar type like a hardpoint.
        const Real3 ar = j["axis"].real3(m_);
        if (parametric(ar)) {
          if (jt.type != JointType::Revolute && jt.type != JointType::Prismatic)
            j["axis"].fail("an axis that depends on parameters is supported on revolute and prismatic joints only");
          jt.axis_r = ar;
          jt.axis_parametric = true;
        }
      }
      if (j.has("point")) {
        readPoint(j["point"], jt.point_r, jt.point, jt.parametric);
      } else if (jt.type == JointType::Free || jt.type == JointType::Rigid || jt.type == JointType::Prismatic) {
        const auto& c = m_.bodies[static_cast<size_t>(jt.child)].com;
        jt.point = {c[0].value, c[1].value, c[2].value};
        for (size_t k = 0; k < 3; ++k) jt.point_r[k] = Real{jt.point(static_cast<Eigen::Index>(k)), -1, nullptr};
      } else {
        j.fail("missing required member \"point\"");
      }
      const bool explicit_cut = j.has("cut") && j["cut"].boolean();
      jt.cut = explicit_cut || tree_joint[static_cast<size_t>(jt.child)] >= 0;
      if (jt.cut && jt.type == JointType::Free) j["type"].fail("a free joint cannot close a loop");
      if (jt.cut && jt.axis_parametric)
        j["axis"].fail("a joint that closes a loop cannot have an axis that depends on parameters (its constraint rows "
                       "keep the axis as loaded): give numbers, or choose the tree so that this joint is not the cut");
      if (!jt.cut) tree_joint[static_cast<size_t>(jt.child)] = static_cast<int>(i);
      m_.joints.push_back(jt);
    }
    // Every body needs a tree path to ground.
    for (size_t b = 0; b < nb; ++b) {
      if (tree_joint[b] < 0)
        throw InputError(m_.file, "/bodies/" + std::to_string(b),
                         "body \"" + m_.bodies[b].name + "\" is not connected: no joint has it as child");
      std::set<int> seen;
      int cur = static_cast<int>(b);
      while (cur >= 0) {
        if (!seen.insert(cur).second)
          throw InputError(m_.file, "/joints",
                           "body \"" + m_.bodies[b].name + "\" is not connected to ground (its joints form a closed chain of parents)");
        const int tj = tree_joint[static_cast<size_t>(cur)];
        if (tj < 0)  // a parent on the way to ground that no joint holds (found by the fuzzer)
          throw InputError(m_.file, "/bodies/" + std::to_string(cur),
                           "body \"" + m_.bodies[static_cast<size_t>(cur)].name + "\" is not connected: no joint has it as child");
        cur = m_.joints[static_cast<size_t>(tj)].parent;
      }
    }
    // Pass 2: nodes in depth-first order from ground (parents before children).
    std::function<void(int)> expand = [&](int parent_body) {
      for (size_t ji = 0; ji < m_.joints.size(); ++ji) {
        Joint& jt = m_.joints[ji];
        if (jt.cut || jt.parent != parent_body) continue;
        int node = parent_body < 0 ? -1 : m_.bodies[static_cast<size_t>(parent_body)].node;
        for (const Mobility& mo : mobilities(jt.type)) {
          Node nd;
          nd.kind = mo.kind;
          nd.parent = node;
          nd.axis = jt.frame.col(mo.axis);
          nd.point = jt.point;
          nd.point_r = jt.point_r;
          nd.parametric = jt.parametric;
          nd.axis_r = jt.axis_r;
          nd.axis_parametric = jt.axis_parametric;  // revolute and prismatic joints: one mobility, about z
          nd.joint = static_cast<int>(ji);
          node = static_cast<int>(m_.nodes.size());
          nd.path.push_back(node);
          if (nd.parent >= 0)
            for (int a : m_.nodes[static_cast<size_t>(nd.parent)].path) nd.path.push_back(a);
          m_.nodes.push_back(nd);
          jt.coords.push_back(node);
          jt.coord_names.push_back(mo.name);
        }
        Body& child = m_.bodies[static_cast<size_t>(jt.child)];
        child.node = node;
        child.joint = static_cast<int>(ji);
        expand(jt.child);
      }
    };
    expand(-1);
    // Initial values, by coordinate name ({"angle": 0.3}) or as an array in coordinate order.
    for (size_t ji = 0; ji < m_.joints.size(); ++ji) {
      Joint& jt = m_.joints[ji];
      const JsonIn j = js.at(ji);
      jt.initial.assign(jt.coords.size(), Real{});
      jt.initial_rate.assign(jt.coords.size(), Real{});
      if (jt.cut) {
        if (j.has("initial") || j.has("initial_rate"))
          j.fail("a cut joint (closing a loop) has no coordinates of its own: give initial values on tree joints");
        cutRows(jt, static_cast<int>(ji));
        continue;
      }
      if (j.has("initial")) readCoordValues(j["initial"], jt, jt.initial);
      if (j.has("initial_rate")) readCoordValues(j["initial_rate"], jt, jt.initial_rate);
    }
  }

  void readCoordValues(const JsonIn& v, const Joint& jt, std::vector<Real>& out) {
    if (v.json().is_array()) {
      if (v.size() != jt.coords.size())
        v.fail("expected " + std::to_string(jt.coords.size()) + " values (" + coordList(jt) + ")");
      for (size_t i = 0; i < out.size(); ++i) out[i] = v.at(i).real(m_);
      return;
    }
    if (jt.coords.size() == 1 && (v.json().is_number() || v.json().is_string())) {
      out[0] = v.real(m_);
      return;
    }
    v.requireObject();
    for (auto it = v.json().begin(); it != v.json().end(); ++it) {
      size_t k = 0;
      while (k < jt.coord_names.size() && jt.coord_names[k] != it.key()) ++k;
      if (k == jt.coord_names.size())
        v[it.key()].fail("joint \"" + jt.name + "\" has no coordinate \"" + it.key() + "\" (it has: " + coordList(jt) + ")");
      out[k] = v[it.key()].real(m_);
    }
  }

  static std::string coordList(const Joint& jt) {
    std::string s;
    for (const auto& n : jt.coord_names) s += (s.empty() ? "" : ", ") + n;
    return s.empty() ? "none" : s;
  }

  int nodeOf(int body) const { return body < 0 ? -1 : m_.bodies[static_cast<size_t>(body)].node; }

  void addRow(ConstraintRow r, int source) {
    r.source = source;
    m_.rows.push_back(r);
    m_.constraints[static_cast<size_t>(source)].rows++;
  }

  // Closure equations of a cut joint between parent node a and child node b, at its point.
  void cutRows(const Joint& jt, int ji) {
    (void)ji;
    Constraint c;
    c.name = jt.name;
    c.kind = "cut joint";
    c.first_row = m_.ncons();
    m_.constraints.push_back(c);
    const int src = static_cast<int>(m_.constraints.size()) - 1;
    const int a = nodeOf(jt.parent), b = nodeOf(jt.child);
    const Eigen::Vector3d X = jt.frame.col(0), Y = jt.frame.col(1), Zax = jt.frame.col(2);
    auto point_rows = [&](int along_node, std::initializer_list<Eigen::Vector3d> dirs) {
      for (const auto& n : dirs) {
        ConstraintRow r;
        r.kind = ConstraintRow::Kind::PointAlong;
        r.a = a; r.b = b; r.c = along_node;
        r.pa = jt.point; r.pb = jt.point; r.u = n;
        r.pa_r = jt.point_r; r.pb_r = jt.point_r; r.parametric = jt.parametric;
        addRow(r, src);
      }
    };
    auto dot_row = [&](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
      ConstraintRow r;
      r.kind = ConstraintRow::Kind::Dot;
      r.a = a; r.b = b; r.u = u; r.v = v; r.value = u.dot(v);
      addRow(r, src);
    };
    const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY(), ez = Eigen::Vector3d::UnitZ();
    switch (jt.type) {
      case JointType::Spherical: point_rows(-1, {ex, ey, ez}); break;
      case JointType::Revolute: point_rows(-1, {ex, ey, ez}); dot_row(X, Zax); dot_row(Y, Zax); break;
      case JointType::Universal: point_rows(-1, {ex, ey, ez}); dot_row(Zax, X); break;
      case JointType::Cylindrical: point_rows(a, {X, Y}); dot_row(X, Zax); dot_row(Y, Zax); break;
      case JointType::Prismatic: point_rows(a, {X, Y}); dot_row(X, Zax); dot_row(Y, Zax); dot_row(X, Y); break;
      case JointType::Rigid: point_rows(-1, {ex, ey, ez}); dot_row(X, Y); dot_row(Y, Zax); dot_row(Zax, X); break;
      case JointType::Free: break;
    }
  }

  void constraints() {
    const JsonIn cs = root_["constraints"];
    for (size_t i = 0; i < cs.size(); ++i) {
      const JsonIn c = cs.at(i);
      c.allowKeys({"name", "type", "body_a", "point_a", "body_b", "point_b", "length", "description"});
      const std::string type = c["type"].string();
      if (type != "distance") c["type"].fail("unknown constraint type \"" + type + "\" (expected distance)");
      Constraint con;
      con.name = c.has("name") ? c["name"].string() : "constraint" + std::to_string(i);
      checkName(c, "constraint", con.name);
      con.kind = "distance";
      con.first_row = m_.ncons();
      m_.constraints.push_back(con);
      ConstraintRow r;
      r.kind = ConstraintRow::Kind::Distance;
      r.a = nodeOf(bodyRef(c["body_a"]));
      r.b = nodeOf(bodyRef(c["body_b"]));
      readPoint(c["point_a"], r.pa_r, r.pa, r.parametric);
      readPoint(c["point_b"], r.pb_r, r.pb, r.parametric);
      // Without a length: the distance at the reference configuration (for hardpoints, as an
      // expression of them, so the reference configuration stays assembled).
      r.length = c.has("length") ? c["length"].real(m_) : distanceReal(r.pa_r, r.pb_r);
      if (!(r.length.value > 0)) c.fail("distance constraint length must be positive [m]");
      addRow(r, static_cast<int>(m_.constraints.size()) - 1);
    }
  }

  // Joint coordinate reference "joint" + "coordinate" (coordinate optional for 1-DOF joints).
  int coordRef(const JsonIn& j) const {
    const std::string jn = j["joint"].string();
    for (const Joint& jt : m_.joints) {
      if (jt.name != jn) continue;
      if (jt.cut || jt.coords.empty()) j["joint"].fail("joint \"" + jn + "\" has no coordinates (a cut or rigid joint)");
      if (!j.has("coordinate")) {
        if (jt.coords.size() == 1) return jt.coords[0];
        j.fail("joint \"" + jn + "\" has several coordinates: name one in \"coordinate\" (" + coordList(jt) + ")");
      }
      const std::string cn = j["coordinate"].string();
      for (size_t k = 0; k < jt.coords.size(); ++k)
        if (jt.coord_names[k] == cn) return jt.coords[k];
      j["coordinate"].fail("joint \"" + jn + "\" has no coordinate \"" + cn + "\" (it has: " + coordList(jt) + ")");
    }
    j["joint"].fail("unknown joint \"" + jn + "\"");
  }

  void drivers() {
    const JsonIn ds = root_["drivers"];
    for (size_t i = 0; i < ds.size(); ++i) {
      const JsonIn d = ds.at(i);
      d.allowKeys({"name", "joint", "coordinate", "function", "description"});
      Driver dr;
      dr.coord = coordRef(d);
      dr.name = d.has("name") ? d["name"].string() : m_.coordName(dr.coord);
      dr.f = parseTimeFunction(d["function"], m_);
      if (m_.driven[static_cast<size_t>(dr.coord)] >= 0) d.fail("coordinate " + m_.coordName(dr.coord) + " is driven twice");
      m_.driven[static_cast<size_t>(dr.coord)] = static_cast<int>(m_.drivers.size());
      m_.drivers.push_back(dr);
    }
  }

  void forces() {
    const JsonIn fs = root_["forces"];
    for (size_t i = 0; i < fs.size(); ++i) {
      const JsonIn f = fs.at(i);
      ForceElement e;
      const std::string type = f["type"].string();
      e.name = f.has("name") ? f["name"].string() : type + std::to_string(i);
      checkName(f, "force element", e.name);
      e.damping = Real{};
      e.preload = Real{};
      e.free_length = Real{};
      if (type == "spring_damper") {
        f.allowKeys({"name", "type", "body_a", "point_a", "body_b", "point_b", "stiffness", "free_length",
                     "damping", "damper_table", "damper", "preload", "description"});
        e.kind = ForceElement::Kind::PointSpringDamper;
        e.body_a = bodyRef(f["body_a"]);
        e.body_b = bodyRef(f["body_b"]);
        readPoint(f["point_a"], e.pa_r, e.pa, e.parametric);
        readPoint(f["point_b"], e.pb_r, e.pb, e.parametric);
        if ((e.pa - e.pb).norm() < 1e-9) f.fail("spring-damper end points coincide at the reference configuration");
        e.stiffness = f.has("stiffness") ? f["stiffness"].real(m_) : Real{};
        if (e.stiffness.value < 0) f["stiffness"].fail("stiffness must not be negative [N/m]");
        e.free_length = f.has("free_length") ? f["free_length"].real(m_) : distanceReal(e.pa_r, e.pb_r);
        if (!(e.free_length.value > 0)) f["free_length"].fail("free length must be positive [m]");
        if (f.has("damping") && f.has("damper_table")) f.fail("give either damping or damper_table, not both");
        if (f.has("damping")) e.damping = f["damping"].real(m_);
        if (e.damping.value < 0) f["damping"].fail("damping must not be negative [N s/m]");
        if (f.has("damper_table")) damperTable(f["damper_table"], e);
        if (f.has("damper")) {
          if (f.has("damping") || f.has("damper_table")) f.fail("give one of damping, damper_table or damper");
          kneeDamper(f["damper"], e);
        }
        if (f.has("preload")) e.preload = f["preload"].real(m_);
      } else if (type == "joint_spring_damper") {
        f.allowKeys({"name", "type", "joint", "coordinate", "stiffness", "neutral", "damping", "preload", "description"});
        e.kind = ForceElement::Kind::JointSpringDamper;
        e.coord = coordRef(f);
        e.stiffness = f.has("stiffness") ? f["stiffness"].real(m_) : Real{};
        if (f.has("neutral")) e.free_length = f["neutral"].real(m_);
        if (f.has("damping")) e.damping = f["damping"].real(m_);
        if (f.has("preload")) e.preload = f["preload"].real(m_);
        if (e.stiffness.value < 0) f["stiffness"].fail("stiffness must not be negative");
        if (e.damping.value < 0) f["damping"].fail("damping must not be negative");
      } else if (type == "torsion_spring") {
        f.allowKeys({"name", "type", "body_a", "body_b", "axis", "stiffness", "neutral", "damping", "description"});
        e.kind = ForceElement::Kind::TorsionSpring;
        e.body_a = bodyRef(f["body_a"]);
        e.body_b = bodyRef(f["body_b"]);
        if (e.body_a == e.body_b) f["body_b"].fail("a torsion spring needs two different bodies");
        e.axis = f["axis"].unitVec3(&m_);
        Eigen::Vector3d r = std::abs(e.axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
        e.ref = (r - e.axis * e.axis.dot(r)).normalized();
        e.stiffness = f["stiffness"].real(m_);
        if (e.stiffness.value < 0) f["stiffness"].fail("stiffness must not be negative [N m/rad]");
        if (f.has("neutral")) e.free_length = f["neutral"].real(m_);
        if (f.has("damping")) e.damping = f["damping"].real(m_);
      } else if (type == "applied_force" || type == "applied_torque") {
        f.allowKeys({"name", "type", "body", "point", "value", "axes", "description"});
        e.kind = type == "applied_force" ? ForceElement::Kind::AppliedForce : ForceElement::Kind::AppliedTorque;
        e.body_a = bodyRef(f["body"]);
        if (e.body_a < 0) f["body"].fail("a load cannot act on ground");
        if (e.kind == ForceElement::Kind::AppliedForce) {
          if (f.has("point")) e.pa = f["point"].vec3(&m_);
          else {
            const auto& c = m_.bodies[static_cast<size_t>(e.body_a)].com;
            e.pa = {c[0].value, c[1].value, c[2].value};
          }
        }
        const JsonIn v = f["value"];
        if (v.size() != 3) v.fail("expected [x, y, z] components (numbers, \"$param\" or functions of time)");
        e.fx = parseTimeFunction(v.at(0), m_);
        e.fy = parseTimeFunction(v.at(1), m_);
        e.fz = parseTimeFunction(v.at(2), m_);
        const std::string axes = f.has("axes") ? f["axes"].string() : "ground";
        if (axes != "ground" && axes != "body") f["axes"].fail("expected \"ground\" or \"body\"");
        e.body_axes = axes == "body";
      } else if (type == "tire") {
        f.allowKeys({"name", "type", "body", "center", "axis", "side", "property_file", "relaxation", "description"});
        e.kind = ForceElement::Kind::Tire;
        e.body_a = bodyRef(f["body"]);
        if (e.body_a < 0) f["body"].fail("a tire needs a wheel body, not ground");
        e.pa = f["center"].vec3(&m_);
        e.axis = f["axis"].unitVec3(&m_);
        const std::string side = f["side"].string();
        if (side != "left" && side != "right") f["side"].fail("expected \"left\" or \"right\"");
        e.side = side == "left" ? TireSide::Left : TireSide::Right;
        const std::filesystem::path base = std::filesystem::path(m_.file).parent_path();
        const std::filesystem::path tir = base / f["property_file"].string();
        try {
          e.tire = std::make_shared<const TireProperties>(loadTirFile(tir));
        } catch (const InputError& err) {
          f["property_file"].fail(std::string("cannot use the tire property file: ") + err.what());
        }
        if (f.has("relaxation")) {
          e.relaxation = f["relaxation"].boolean();
          if (e.relaxation && !hasRelaxationLengths(*e.tire))
            f["relaxation"].fail("the tire property file " + tir.string() +
                                 " gives no relaxation lengths (PTX1 and PTY1 must be positive)");
        }
      } else if (type == "drive_torque") {
        f.allowKeys({"name", "type", "controller", "wheel", "carrier", "axis", "description"});
        e.kind = ForceElement::Kind::DriveTorque;
        const std::string cn = f["controller"].string();
        for (size_t c = 0; c < m_.controllers.size(); ++c)
          if (m_.controllers[c].name == cn) e.controller = static_cast<int>(c);
        if (e.controller < 0) f["controller"].fail("unknown controller \"" + cn + "\" (declare it under /controllers)");
        e.body_a = bodyRef(f["wheel"]);
        e.body_b = bodyRef(f["carrier"]);
        if (e.body_a < 0) f["wheel"].fail("the driven wheel cannot be ground");
        e.axis = f["axis"].unitVec3(&m_);
        m_.controllers[static_cast<size_t>(e.controller)].outputs.push_back(static_cast<int>(m_.forces.size()));
      } else {
        f["type"].fail("unknown force element \"" + type +
                       "\" (expected spring_damper, joint_spring_damper, torsion_spring, applied_force, "
                       "applied_torque, tire, drive_torque)");
      }
      m_.forces.push_back(e);
    }
  }

  // The paper's piecewise-linear damper: slopes c1..c4 [N s/m], knees v11 > 0 > v22 [m/s].
  void kneeDamper(const JsonIn& j, ForceElement& e) const {
    j.allowKeys({"c1", "c2", "c3", "c4", "v11", "v22", "smoothing"});
    e.knee_damper = true;
    e.c1 = j["c1"].real(m_);
    e.c2 = j["c2"].real(m_);
    e.c3 = j["c3"].real(m_);
    e.c4 = j["c4"].real(m_);
    e.v11 = j["v11"].real(m_);
    e.v22 = j["v22"].real(m_);
    for (const char* c : {"c1", "c2", "c3", "c4"})
      if (!(j[c].real(m_).value >= 0)) j[c].fail(std::string("damper slope ") + c + " must not be negative [N s/m]");
    if (!(e.v11.value > 0)) j["v11"].fail("the rebound knee v11 must be positive [m/s] (knees inverted?)");
    if (!(e.v22.value < 0)) j["v22"].fail("the compression knee v22 must be negative [m/s] (knees inverted?)");
    if (j.has("smoothing")) {
      e.knee_smoothing = j["smoothing"].real(m_);
      if (!(e.knee_smoothing.value >= 0))
        j["smoothing"].fail("the knee smoothing band must be a velocity >= 0 [m/s] (0: sharp knees)");
    }
  }

  void controllers() {
    const JsonIn cs = root_["controllers"];
    for (size_t i = 0; i < cs.size(); ++i) {
      const JsonIn c = cs.at(i);
      c.allowKeys({"name", "type", "body", "target_speed", "kp", "ki", "torque_limit", "description"});
      if (c["type"].string() != "speed_pi") c["type"].fail("unknown controller type (expected speed_pi)");
      SpeedController sc;
      sc.name = c["name"].string();
      sc.body = bodyRef(c["body"]);
      if (sc.body < 0) c["body"].fail("the controlled body cannot be ground");
      sc.target = c["target_speed"].real(m_);
      sc.kp = c["kp"].real(m_);
      sc.ki = c["ki"].real(m_);
      sc.limit = c["torque_limit"].real(m_);
      if (sc.target.value < 0) c["target_speed"].fail("target speed must not be negative [m/s]");
      if (!(sc.limit.value > 0)) c["torque_limit"].fail("torque limit must be positive [N m]");
      if (sc.kp.value < 0 || sc.ki.value < 0) c.fail("controller gains must not be negative");
      m_.controllers.push_back(sc);
    }
  }

  void vehicle() {
    const JsonIn v = root_["vehicle"];
    v.allowKeys({"bodywork", "steering", "steering_ratio", "cyclic", "spin", "sprung", "description"});
    m_.vehicle.present = true;
    m_.vehicle.bodywork = bodyRef(v["bodywork"]);
    if (m_.vehicle.bodywork < 0) v["bodywork"].fail("the bodywork cannot be ground");
    if (v.has("steering")) {
      m_.vehicle.steering_coord = coordRef(v["steering"]);
      if (m_.driven[static_cast<size_t>(m_.vehicle.steering_coord)] < 0)
        v["steering"].fail("the steering coordinate must be kinematically driven (add a driver)");
    }
    if (v.has("steering_ratio")) {
      if (!v.has("steering")) v["steering_ratio"].fail("a steering ratio needs the steering coordinate (\"steering\")");
      m_.vehicle.steering_ratio = v["steering_ratio"].constant(&m_);
      if (!(m_.vehicle.steering_ratio > 0) || !std::isfinite(m_.vehicle.steering_ratio))
        v["steering_ratio"].fail("expected a positive ratio (steering-wheel angle per actuator angle)");
    }
    auto list = [&](const char* key, std::vector<int>& out) {
      if (!v.has(key)) return;
      const JsonIn l = v[key];
      for (size_t i = 0; i < l.size(); ++i) out.push_back(coordRef(l.at(i)));
    };
    list("cyclic", m_.vehicle.cyclic);
    list("spin", m_.vehicle.spin);
    if (v.has("sprung")) {
      const JsonIn l = v["sprung"];
      l.requireArray();
      if (l.size() == 0) l.fail("expected at least one body (the pieces of the sprung mass)");
      for (size_t i = 0; i < l.size(); ++i) {
        const int b = bodyRef(l.at(i));
        if (b < 0) l.at(i).fail("ground cannot be part of the sprung mass");
        if (std::find(m_.vehicle.sprung.begin(), m_.vehicle.sprung.end(), b) != m_.vehicle.sprung.end())
          l.at(i).fail("body \"" + l.at(i).string() + "\" is listed twice");
        m_.vehicle.sprung.push_back(b);
      }
    } else {
      m_.vehicle.sprung = {m_.vehicle.bodywork};
    }
  }

  // Measuring points: {"name", "body", "position": [x, y, z] (reference configuration, ground
  // axes, m) or "cg" (the whole model's centre of mass at reference), "accelerometer"}.
  void points() {
    const JsonIn ps = root_["points"];
    ps.requireArray();
    std::set<std::string> names;
    for (size_t i = 0; i < ps.size(); ++i) {
      const JsonIn p = ps.at(i);
      p.allowKeys({"name", "body", "position", "accelerometer", "description"});
      MeasuringPoint mp;
      mp.name = p["name"].string();
      checkName(p["name"], "point", mp.name);
      if (!names.insert(mp.name).second) p["name"].fail("duplicate point name \"" + mp.name + "\"");
      mp.body = bodyRef(p["body"]);
      if (mp.body < 0) p["body"].fail("a measuring point moves with a body, not with ground");
      const JsonIn pos = p["position"];
      if (pos.json().is_string()) {
        if (pos.string() != "cg")
          pos.fail("expected [x, y, z] (m, ground axes at the reference configuration) or \"cg\" (the model's centre of mass)");
        double mass = 0;
        Eigen::Vector3d moment = Eigen::Vector3d::Zero();
        for (const Body& b : m_.bodies) {
          if (b.node < 0) continue;
          mass += b.mass.value;
          moment += b.mass.value * Eigen::Vector3d(b.com[0].value, b.com[1].value, b.com[2].value);
        }
        mp.position = moment / mass;
        mp.at_cg = true;
      } else {
        mp.position = pos.vec3(&m_);
      }
      mp.accelerometer = p.has("accelerometer") ? p["accelerometer"].boolean() : false;
      mp.description = p.has("description") ? p["description"].string() : "";
      m_.points.push_back(mp);
    }
  }

  void damperTable(const JsonIn& t, ForceElement& e) const {
    if (t.size() < 2) t.fail("a damper table needs at least 2 points [[velocity m/s, force N], ...]");
    for (size_t i = 0; i < t.size(); ++i) {
      const JsonIn p = t.at(i);
      if (p.size() != 2) p.fail("expected a pair [velocity m/s, force N]");
      e.damper_v.push_back(p.at(0).number());
      e.damper_f.push_back(p.at(1).number());
      if (i > 0 && !(e.damper_v[i] > e.damper_v[i - 1])) p.at(0).fail("damper table velocities must increase strictly");
      if (i > 0 && e.damper_f[i] < e.damper_f[i - 1]) p.at(1).fail("damper force must not decrease with velocity (a damper dissipates)");
    }
  }

  JsonIn root_;
  Model m_;
};

}  // namespace

Model buildModel(const nlohmann::json& doc, const std::string& file,
                 const std::map<std::string, double>& overrides) {
  Builder b(doc, file);
  return b.build(overrides);
}

Road parseRoadJson(const nlohmann::json& j, const std::string& file, const std::string& pointer) {
  return parseRoad(JsonIn(j, file, pointer), Model{});
}

Model loadModel(const std::string& path, const std::map<std::string, double>& overrides) {
  const nlohmann::json doc = JsonIn::parseFile(path);
  return buildModel(doc, path, overrides);
}

}  // namespace camber
