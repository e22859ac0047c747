// The 3D scene (engine/render) rendered off screen with OSMesa: real pixels of the coach and of a
// benchmark mechanism, the cameras, the PNG files and `camber render` as a user runs it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "engine/core/errors.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/maneuvers/iso3888.hpp"
#include "engine/maneuvers/maneuver.hpp"
#include "engine/render/camera.hpp"
#include "engine/render/offscreen/offscreen.hpp"
#include "engine/render/scene.hpp"
#include "tests/cli_support.hpp"

namespace {

using namespace camber;
using namespace camber::render;
namespace fs = std::filesystem;

const std::string kSource = CAMBER_SOURCE_DIR;
const std::string kCoach = kSource + "/models/coach/coach.json";
const std::string kStepSteer = kSource + "/models/maneuvers/step-steer.json";
const std::string kBumps = kSource + "/models/maneuvers/speed-bumps.json";

// The coach's step steer, simulated once for the whole file.
struct CoachRun {
  Model model;
  SimulationResult result;
};
const CoachRun& coach() {
  static const CoachRun run = [] {
    CoachRun r;
    const Maneuver man = loadManeuver(kStepSteer);
    r.model = applyManeuver(loadModel(kCoach), man);
    r.result = simulate(r.model, maneuverOptions(man));
    return r;
  }();
  return run;
}

OffscreenRenderer& offscreen() {
  static OffscreenRenderer r(4);
  return r;
}

// ---- pixel classes (the palette of scene.hpp under the renderer's lighting) ---------------

int u8(float c) { return static_cast<int>(std::lround(255.0f * c)); }
bool isSky(const std::uint8_t* p) {
  return std::abs(p[0] - u8(colors::kSky.r)) <= 3 && std::abs(p[1] - u8(colors::kSky.g)) <= 3 &&
         std::abs(p[2] - u8(colors::kSky.b)) <= 3;
}
// Red bodywork, also where it is seen through (it is translucent)
bool isBodywork(const std::uint8_t* p) { return p[0] > p[1] + 40 && p[0] > p[2] + 30; }
// Black tyre rubber (the road, even in shadow, and the rims are lighter)
bool isTyre(const std::uint8_t* p) {
  const int mx = std::max({p[0], p[1], p[2]}), mn = std::min({p[0], p[1], p[2]});
  return mx < 58 && mx - mn < 25;
}

struct Stats {
  double sky = 0, bodywork = 0;  // shares of the image
  double cx = 0, cy = 0;         // centroid of the bodywork pixels [px]
  double border_bodywork = 0;    // share of the border pixels that are bodywork
};
Stats stats(const Image& img) {
  Stats s;
  long n_sky = 0, n_body = 0, n_border = 0, n_border_body = 0;
  double sx = 0, sy = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = img.pixel(x, y);
      const bool b = isBodywork(p);
      n_sky += isSky(p);
      if (b) {
        ++n_body;
        sx += x + 0.5;
        sy += y + 0.5;
      }
      if (x == 0 || y == 0 || x == img.width - 1 || y == img.height - 1) {
        ++n_border;
        n_border_body += b;
      }
    }
  const double n = static_cast<double>(img.width) * img.height;
  s.sky = n_sky / n;
  s.bodywork = n_body / n;
  if (n_body > 0) {
    s.cx = sx / static_cast<double>(n_body);
    s.cy = sy / static_cast<double>(n_body);
  }
  s.border_bodywork = static_cast<double>(n_border_body) / static_cast<double>(n_border);
  return s;
}

// Share of the pixels of a (2r+1)² square around (x, y) that satisfy `pred`.
template <class P>
double around(const Image& img, Eigen::Vector2d at, int r, P pred) {
  int n = 0, k = 0;
  for (int y = static_cast<int>(at(1)) - r; y <= static_cast<int>(at(1)) + r; ++y)
    for (int x = static_cast<int>(at(0)) - r; x <= static_cast<int>(at(0)) + r; ++x) {
      if (x < 0 || y < 0 || x >= img.width || y >= img.height) continue;
      ++n;
      k += pred(img.pixel(x, y)) ? 1 : 0;
    }
  return n ? static_cast<double>(k) / n : 0.0;
}

Image renderCoach(double t, CameraPreset preset, int w, int h, const RenderOptions& o = {}) {
  const CoachRun& c = coach();
  const Scene scene = buildScene(c.model, &c.result);
  PoseSampler sampler(c.model, &c.result);
  const Pose pose = sampler.at(t);
  return offscreen().render(scene, pose, presetCamera(scene, pose, preset, static_cast<double>(w) / h), w, h, o);
}

// ---- the scene and the poses ---------------------------------------------------------------

TEST(RenderScene, CoachRolesWheelsAndBumps) {
  const Maneuver man = loadManeuver(kBumps);
  const Model m = applyManeuver(loadModel(kCoach), man);
  const Scene s = buildScene(m);
  EXPECT_TRUE(s.vehicle);
  ASSERT_EQ(s.tires.size(), 6u);  // dual rear tires are wheels of their own
  int bodywork = 0, wheels = 0, suspension = 0;
  for (const SceneBody& b : s.bodies) {
    bodywork += b.role == Role::Bodywork;
    wheels += b.role == Role::Wheel;
    suspension += b.role == Role::Suspension;
    EXPECT_FALSE(b.mesh.empty()) << b.name;
  }
  EXPECT_EQ(bodywork, 2);  // body_front and body_rear
  EXPECT_EQ(wheels, 4);
  EXPECT_EQ(suspension, static_cast<int>(m.bodies.size()) - 6);
  double zmax = 0;
  for (const Vertex& v : s.road.vertices) zmax = std::max(zmax, static_cast<double>(v.position[2]));
  EXPECT_NEAR(zmax, 0.05, 1e-3);  // the bumps' crests are in the road mesh
  EXPECT_NEAR(1.0 / s.force_scale, 20000.0, 1e-6);  // 1 m = 20 kN for the 17 t coach
}

// A lane change's cones stand on the edges of its gated lanes, at both ends of each lane and at
// most 5 m apart; other maneuvers have none.
TEST(RenderScene, LaneChangeConesStandOnTheLaneEdges) {
  auto isCone = [](const Vertex& v) {
    return v.color[0] == colors::kCone.r && v.color[1] == colors::kCone.g && v.color[2] == colors::kCone.b;
  };
  const Maneuver man = loadManeuver(kSource + "/models/maneuvers/double-lane-change.json");
  const Model m = applyManeuver(loadModel(kCoach), man);
  const Scene s = buildScene(m);
  std::vector<Eigen::Vector2d> expected;
  for (const LaneGate& g : laneGates(man.path, man.vehicle_width)) {
    const int n = static_cast<int>(std::ceil((g.x1 - g.x0) / 5.0 - 1e-9));
    EXPECT_LE((g.x1 - g.x0) / n, 5.0 + 1e-9);
    for (int i = 0; i <= n; ++i)
      for (double side : {-1.0, 1.0}) expected.emplace_back(g.x0 + (g.x1 - g.x0) * i / n, g.yc + side * 0.5 * g.width);
  }
  EXPECT_EQ(expected.size(), 28u);  // 15 m, 25 m and 15 m lanes: 4 + 6 + 4 cones per edge
  std::vector<int> near(expected.size(), 0);
  size_t cone_vertices = 0;
  for (const Vertex& v : s.road.vertices) {
    if (!isCone(v)) continue;
    ++cone_vertices;
    size_t best = 0;
    for (size_t k = 1; k < expected.size(); ++k)
      if ((Eigen::Vector2d(v.position[0], v.position[1]) - expected[k]).norm() <
          (Eigen::Vector2d(v.position[0], v.position[1]) - expected[best]).norm())
        best = k;
    EXPECT_LT((Eigen::Vector2d(v.position[0], v.position[1]) - expected[best]).norm(), 0.26) << "a cone vertex off every cone site";
    EXPECT_GE(v.position[2], -1e-6f);
    EXPECT_LE(v.position[2], 0.5f + 1e-6f);
    ++near[best];
  }
  EXPECT_GT(cone_vertices, 0u);
  for (size_t k = 0; k < expected.size(); ++k) EXPECT_GT(near[k], 0) << "no cone at " << expected[k].transpose();
  const Scene plain = buildScene(applyManeuver(loadModel(kCoach), loadManeuver(kStepSteer)));
  EXPECT_TRUE(std::none_of(plain.road.vertices.begin(), plain.road.vertices.end(), isCone));
}

// A random road (ISO 8608) is drawn where the wheels run: inside the tracks' band the mesh is the
// contact's surface, beyond it the drawing fades to the flat ground.
TEST(RenderScene, RandomRoadProfileIsDrawn) {
  const Maneuver man = loadManeuver(kSource + "/models/maneuvers/random-road-b.json");
  const Model m = applyManeuver(loadModel(kCoach), man);
  ASSERT_TRUE(m.road.profile);
  const Scene s = buildScene(m);
  const double band = m.road.profile->spec().half_track + 1.0, rms = m.road.profile->rms();
  size_t inside = 0;
  double hmin = 0, hmax = 0;
  for (const Vertex& v : s.road.vertices) {
    const double x = v.position[0], y = v.position[1], z = v.position[2];
    if (std::abs(y) <= band) {
      EXPECT_NEAR(z, m.road.height(x, y), 1e-6) << x << " " << y;  // float vertices
      if (x > m.road.profile->x0() + 10 && x < m.road.profile->x1() - 10) {
        ++inside;
        hmin = std::min(hmin, z);
        hmax = std::max(hmax, z);
      }
    } else if (std::abs(y) >= band + 1.0) {
      EXPECT_EQ(z, 0.0f) << x << " " << y;
    }
  }
  // Sampled at an eighth of the shortest wavelength over 180 m, 17 rows across the band.
  EXPECT_GT(inside, 180.0 * 8 * m.road.profile->spec().n_max * 17 * 0.9);
  EXPECT_GT(hmax, 2.0 * rms);
  EXPECT_LT(hmin, -2.0 * rms);
}

TEST(RenderScene, PosesComeFromTheEngineKinematics) {
  const CoachRun& c = coach();
  const Scene s = buildScene(c.model, &c.result);
  PoseSampler sampler(c.model, &c.result);
  EXPECT_DOUBLE_EQ(sampler.startTime(), 0.0);
  EXPECT_NEAR(sampler.endTime(), 6.0, 1e-9);
  const std::vector<double>& t = c.result.channels[0].values;
  for (size_t k : {size_t(0), size_t(150), size_t(420)}) {
    const Pose p = sampler.at(t[k]);
    for (const char* name : {"body_front", "wheel_fl", "rear_axle", "upright_fr"}) {
      const int b = c.model.findBody(name);
      const Body& body = c.model.bodies[static_cast<size_t>(b)];
      const Eigen::Vector3d com(body.com[0].value, body.com[1].value, body.com[2].value);
      const Eigen::Vector3d at = p.bodies[static_cast<size_t>(b)].apply(com);
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(at(i), c.result.find(std::string("pos.") + name + "." + "xyz"[i])->values[k], 1e-9) << name << " t " << t[k];
    }
  }
  // Between samples: linear in the coordinates, so close to the mean of the neighbours
  const int b = c.model.findBody("body_front");
  const Pose mid = sampler.at(0.5 * (t[300] + t[301]));
  const double x = mid.bodies[static_cast<size_t>(b)].apply(Eigen::Vector3d(-0.35, 0, 1.53992))(0);
  const auto& px = c.result.find("pos.body_front.x")->values;
  EXPECT_NEAR(x, 0.5 * (px[300] + px[301]), 1e-3);
  // Tire forces at the contact points, the vertical load up
  ASSERT_EQ(mid.tires.size(), 6u);
  for (const TireForce& f : mid.tires) {
    EXPECT_TRUE(f.in_contact) << f.name;
    EXPECT_GT(f.force(2), 3000.0) << f.name;
    EXPECT_NEAR(f.contact(2), 0.0, 1e-9) << f.name;  // on the flat road
  }
}

// ---- pixels ----------------------------------------------------------------------------------

TEST(RenderPixels, CoachAtRestIsCentredWithSkyAboveAndRoadBelow) {
  const Image img = renderCoach(0.0, CameraPreset::Chase, 480, 270);
  ASSERT_EQ(img.width, 480);
  ASSERT_EQ(img.height, 270);
  const Stats s = stats(img);
  EXPECT_GT(s.sky, 0.04) << "sky above the horizon";
  EXPECT_LT(s.sky, 0.40) << "the road and the coach below it";
  EXPECT_GT(s.bodywork, 0.08);
  EXPECT_LT(s.bodywork, 0.60);
  EXPECT_NEAR(s.cx, 240, 0.08 * 480) << "the coach centred left-right";
  EXPECT_NEAR(s.cy, 135, 0.12 * 270) << "the coach centred up-down";
  EXPECT_LT(s.border_bodywork, 0.02) << "the coach fits the image";
  EXPECT_TRUE(isSky(img.pixel(2, 2)) && isSky(img.pixel(477, 2))) << "sky in the top corners";
  EXPECT_FALSE(isSky(img.pixel(240, 268))) << "the road at the bottom";
}

TEST(RenderPixels, WheelsAreWhereTheCameraProjectsThem) {
  const CoachRun& c = coach();
  const Scene scene = buildScene(c.model, &c.result);
  PoseSampler sampler(c.model, &c.result);
  const Pose pose = sampler.at(0.0);
  const int w = 640, h = 360;
  const OrbitCamera cam = presetCamera(scene, pose, CameraPreset::Side, static_cast<double>(w) / h);
  const Image img = offscreen().render(scene, pose, cam, w, h);
  int checked = 0;
  for (const SceneTire& t : scene.tires) {
    const BodyPose& bp = pose.bodies[static_cast<size_t>(t.body)];
    const Eigen::Vector3d C = bp.apply(t.center), a = (bp.R * t.axis).normalized();
    if (C(1) > -0.9) continue;  // the outer wheels of the right side face the camera
    // The sidewall facing the camera, below the bodywork's floor (z = 0.35 m)
    const Eigen::Vector3d P = C - 0.78 * t.radius * Eigen::Vector3d::UnitZ() - 0.5 * t.width * a.cwiseAbs().cwiseProduct(Eigen::Vector3d::UnitY());
    const auto px = cam.project(P, w, h);
    ASSERT_TRUE(px) << t.name;
    EXPECT_GT(around(img, *px, 2, isTyre), 0.6) << t.name << " at pixel " << px->transpose();
    // 1.5 wheel radii in front of the wheel at the same height: road, not tyre
    const auto road = cam.project(P + Eigen::Vector3d(1.5 * t.radius, 0, 0), w, h);
    ASSERT_TRUE(road);
    EXPECT_LT(around(img, *road, 2, isTyre), 0.2) << t.name << " at pixel " << road->transpose();
    ++checked;
  }
  EXPECT_EQ(checked, 2) << "fr and rr_outer";
}

TEST(RenderPixels, StepSteerFramesDifferWhereTheCoachMoved) {
  const CoachRun& c = coach();
  const Scene scene = buildScene(c.model, &c.result);
  PoseSampler sampler(c.model, &c.result);
  const int w = 480, h = 270;
  const Pose p0 = sampler.at(0.0), p1 = sampler.at(0.5);
  OrbitCamera cam = presetCamera(scene, p0, CameraPreset::Side, static_cast<double>(w) / h);
  cam.zoom(3.0);  // a fixed camera wide enough for both poses
  cam.fitClipping(scene.extent);
  const Image a = offscreen().render(scene, p0, cam, w, h), b = offscreen().render(scene, p1, cam, w, h);
  auto changed = [&](int x, int y) {
    const std::uint8_t *pa = a.pixel(x, y), *pb = b.pixel(x, y);
    return std::abs(pa[0] - pb[0]) + std::abs(pa[1] - pb[1]) + std::abs(pa[2] - pb[2]) > 30;
  };
  long n = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) n += changed(x, y);
  EXPECT_GT(static_cast<double>(n) / (w * h), 0.02);
  // The coach drove ~11 m forward: its old tail and its new nose changed, the sky did not
  const int body = c.model.findBody("body_front");
  const Eigen::Vector3d tail = p0.bodies[static_cast<size_t>(body)].apply(Eigen::Vector3d(-8.5, -1.3, 1.9));
  const Eigen::Vector3d nose = p1.bodies[static_cast<size_t>(body)].apply(Eigen::Vector3d(2.0, -1.3, 1.9));
  for (const Eigen::Vector3d& q : {tail, nose}) {
    const auto px = cam.project(q, w, h);
    ASSERT_TRUE(px);
    EXPECT_TRUE(changed(static_cast<int>((*px)(0)), static_cast<int>((*px)(1)))) << "at pixel " << px->transpose();
    EXPECT_TRUE(isBodywork(q == tail ? a.pixel(static_cast<int>((*px)(0)), static_cast<int>((*px)(1)))
                                     : b.pixel(static_cast<int>((*px)(0)), static_cast<int>((*px)(1)))));
  }
  long corner = 0;
  for (int y = 0; y < h / 8; ++y)
    for (int x = 0; x < w / 8; ++x) {
      corner += changed(x, y);
      EXPECT_TRUE(isSky(a.pixel(x, y)));
    }
  EXPECT_EQ(corner, 0) << "the empty sky in the top left corner does not change";
}

TEST(RenderPixels, EveryCameraAndSizeFramesTheCoach) {
  for (CameraPreset preset : {CameraPreset::Chase, CameraPreset::Side, CameraPreset::Top, CameraPreset::Iso})
    for (auto [w, h] : {std::pair{160, 90}, std::pair{333, 217}, std::pair{640, 360}, std::pair{200, 400}}) {
      SCOPED_TRACE(std::string(presetName(preset)) + " " + std::to_string(w) + "x" + std::to_string(h));
      const Image img = renderCoach(3.0, preset, w, h);
      ASSERT_EQ(img.width, w);
      ASSERT_EQ(img.height, h);
      ASSERT_EQ(img.rgba.size(), 4u * static_cast<size_t>(w) * static_cast<size_t>(h));
      const Stats s = stats(img);
      EXPECT_GT(s.bodywork, preset == CameraPreset::Chase ? 0.04 : 0.08);
      EXPECT_LT(s.bodywork, 0.8);
      EXPECT_NEAR(s.cx, 0.5 * w, 0.15 * w);
      EXPECT_NEAR(s.cy, 0.5 * h, 0.15 * h);
      EXPECT_LT(s.border_bodywork, 0.03) << "clipped";
      if (preset == CameraPreset::Top || preset == CameraPreset::Iso) EXPECT_LT(s.sky, 0.01) << "looking down: road only";
      else EXPECT_GT(s.sky, 0.02) << "the horizon in the image";
    }
}

TEST(RenderPixels, ForceArrowsAreDrawnWhenAsked) {
  RenderOptions o;
  o.forces = true;
  const Image with = renderCoach(3.0, CameraPreset::Iso, 320, 180, o), without = renderCoach(3.0, CameraPreset::Iso, 320, 180);
  // Magenta, also through the red bodywork (blue well above green, unlike the bodywork's red)
  auto magenta = [](const std::uint8_t* p) { return p[0] > p[1] + 60 && p[2] > p[1] + 40; };
  long a = 0, b = 0;
  for (int y = 0; y < 180; ++y)
    for (int x = 0; x < 320; ++x) {
      a += magenta(with.pixel(x, y));
      b += magenta(without.pixel(x, y));
    }
  EXPECT_GT(a, 40);
  EXPECT_EQ(b, 0);
}

TEST(RenderPixels, BenchmarkMechanismRenders) {
  const Model m = loadModel(kSource + "/models/benchmarks/a02-four-bar-n2.json");
  const Scene s = buildScene(m);
  EXPECT_FALSE(s.vehicle);
  EXPECT_TRUE(s.road.empty());
  EXPECT_FALSE(s.grid.empty());
  EXPECT_NEAR(s.frame.col(2).dot(Eigen::Vector3d::UnitY()), 1.0, 1e-12) << "up against gravity (-y)";
  PoseSampler sampler(m);
  const Pose p = sampler.at(0.0);
  const int w = 320, h = 240;
  const Image img = offscreen().render(s, p, presetCamera(s, p, CameraPreset::Side, 4.0 / 3.0), w, h);
  long coloured = 0, sky = 0;
  double sx = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* q = img.pixel(x, y);
      sky += isSky(q);
      if (std::max({q[0], q[1], q[2]}) - std::min({q[0], q[1], q[2]}) > 60) {
        ++coloured;
        sx += x;
      }
    }
  EXPECT_GT(static_cast<double>(coloured) / (w * h), 0.01) << "the links in the palette's colours";
  EXPECT_GT(static_cast<double>(sky) / (w * h), 0.5);
  EXPECT_NEAR(sx / std::max(1L, coloured), 0.5 * w, 0.15 * w);
}

TEST(RenderPng, WrittenAndDecodedAtTheRightSize) {
  const Image img = renderCoach(1.0, CameraPreset::Iso, 123, 77);
  const std::string path = ::testing::TempDir() + "/render-roundtrip.png";
  writePng(path, img);
  const Image back = readPng(path);
  ASSERT_EQ(back.width, 123);
  ASSERT_EQ(back.height, 77);
  for (size_t k = 0; k < img.rgba.size(); ++k) ASSERT_EQ(back.rgba[k], img.rgba[k]) << "byte " << k;
  EXPECT_THROW(writePng(::testing::TempDir() + "/no/such/folder/x.png", img), InputError);
  EXPECT_THROW(readPng(::testing::TempDir() + "/render-missing.png"), InputError);
}

// ---- camber render ---------------------------------------------------------------------------

using camber::test::CliRun;
using camber::test::run;

TEST(RenderCli, WritesTheImageAndFrames) {
  ASSERT_TRUE(fs::exists(camber::test::kCamber)) << "build the camber executable first";
  const std::string dir = ::testing::TempDir() + "/render-cli";
  fs::create_directories(dir);
  CliRun r = run("render " + kCoach + " --maneuver " + kStepSteer + " --time 2 --size 320x180 --camera iso --forces --out " +
                 dir + "/one.png");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("1 m = 20 kN"), std::string::npos) << r.out;
  const Image one = readPng(dir + "/one.png");
  EXPECT_EQ(one.width, 320);
  EXPECT_EQ(one.height, 180);
  r = run("render " + kCoach + " --maneuver " + kStepSteer + " --frames 3 --size 64x48 --out " + dir + "/f.png");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"/f-000.png", "/f-001.png", "/f-002.png"}) {
    const Image im = readPng(dir + f);
    EXPECT_EQ(im.width, 64);
    EXPECT_EQ(im.height, 48);
  }
  EXPECT_FALSE(fs::exists(dir + "/f-003.png"));
  EXPECT_NE(r.out.find("t = 6 s"), std::string::npos) << "the last frame at the end of the run: " << r.out;
  // A project's maneuver by index; a mechanism as assembled
  r = run("render " + kSource + "/models/projects/quickstart.json --maneuver 0 --time 1 --size 64x48 --out " + dir + "/p.png");
  ASSERT_EQ(r.code, 0) << r.out;
  r = run("render " + kSource + "/models/benchmarks/a02-four-bar-n2.json --camera side --size 64x48 --out " + dir + "/m.png");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(dir + "/m.png"));
}

TEST(RenderCli, BadInputIsExit2NamingTheOptionOrFile) {
  const std::string dir = ::testing::TempDir() + "/render-cli-bad";
  fs::create_directories(dir);
  const std::string out = dir + "/x.png";
  const std::string base = "render " + kCoach + " --maneuver " + kStepSteer;
  CliRun r = run(base + " --size 10x10 --out " + out);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--size"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("16..8192"), std::string::npos) << r.out;
  r = run(base + " --size 640by480 --out " + out);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--size"), std::string::npos) << r.out;
  r = run(base + " --camera fisheye --out " + out);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--camera"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fisheye"), std::string::npos) << r.out;
  r = run("render " + dir + "/missing-model.json --out " + out);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("missing-model.json"), std::string::npos) << r.out;
  r = run("render " + kCoach + " --maneuver " + dir + "/missing-maneuver.json --out " + out);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("missing-maneuver.json"), std::string::npos) << r.out;
  r = run(base + " --out " + dir + "/x.jpg");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(".png"), std::string::npos) << r.out;
  r = run(base + " --time 7 --out " + out);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--time"), std::string::npos) << r.out;
  r = run(base + " --frames 0 --out " + out);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--frames"), std::string::npos) << r.out;
  r = run("render " + kSource + "/models/projects/quickstart.json --maneuver nosuch --out " + out);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--maneuver"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out)) << "nothing written on bad input";
}

TEST(RenderCli, HelpDescribesTheCommand) {
  const CliRun r = run("render --help");
  EXPECT_EQ(r.code, 0) << r.out;
  for (const char* s : {"--frames", "FILE-000.png", "--size", "WxH", "chase", "iso", "--forces", "OSMesa"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << " in\n" << r.out;
}

}  // namespace
