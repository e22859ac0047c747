#pragma once
// Orbit camera of the 3D scene and its presets (no GL, no Qt).
//
// The camera looks at `target` from `distance`, from the direction given by `azimuth` (from the
// scene's forward axis towards its left axis, about up) and `elevation` (above the ground plane),
// in the scene's world frame (Scene::frame: ISO 8855 forward x, left y, up z for a vehicle).
// view() and projection() are the OpenGL matrices (right-handed eye space, clip z in [-1, 1]).
//
// Presets, framed on the bounds of the bodies at a pose so that all of them fit the image:
//   chase  behind the bodywork, 18 deg above, following its heading (yaw), with room around
//   side   from the vehicle's right (-y), 4 deg above: forward is to the right of the image
//   top    from above, forward up in the image
//   iso    from the front right, 30 deg above
// Only chase turns with the vehicle; side, top and iso keep their directions in ground axes.
#include <optional>
#include <string>

#include <Eigen/Core>

#include "engine/render/scene.hpp"

namespace camber::render {

struct OrbitCamera {
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  double distance = 10.0;  // [m]
  double azimuth = 0.0;    // [rad]
  double elevation = 0.3;  // [rad], clamped to [-pi/2, pi/2]
  double fov = 0.6981317;  // vertical field of view [rad] (40 deg)
  double near_clip = 0.1, far_clip = 1000.0;  // [m]
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();  // forward, left, up (Scene::frame)

  Eigen::Vector3d eye() const;
  Eigen::Vector3d viewDirection() const;  // unit, from the eye to the target
  Eigen::Vector3d upVector() const;       // unit, perpendicular to the view direction
  Eigen::Vector3d rightVector() const;    // unit
  Eigen::Matrix4d view() const;
  Eigen::Matrix4d projection(double aspect) const;  // aspect = width / height
  // Pixel coordinates (x to the right, y down, origin at the top left corner, pixel centres at
  // k + 0.5) of a ground point in a width x height image; nothing when it is behind the eye.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p, int width, int height) const;

  // Mouse-style edits: orbit by angles [rad], pan by a fraction of the view height, zoom by a
  // factor (< 1 closer). Clipping planes follow the distance (fitClipping).
  void orbit(double d_azimuth, double d_elevation);
  void pan(double right_fraction, double up_fraction);
  void zoom(double factor);
  // near/far planes for a scene of the given extent around the target.
  void fitClipping(const Eigen::AlignedBox3d& scene_extent);
};

enum class CameraPreset { Chase, Side, Top, Iso };
const char* presetName(CameraPreset p);
// "chase", "side", "top", "iso" (exactly); nothing otherwise.
std::optional<CameraPreset> parsePreset(const std::string& name);

// Heading of the scene's bodywork at a pose: yaw of its x axis about up [rad] (0 without one).
double bodyworkHeading(const Scene& s, const Pose& p);

// The preset camera for a width / height aspect ratio, framed on the bodies at this pose.
OrbitCamera presetCamera(const Scene& s, const Pose& p, CameraPreset preset, double aspect);

// Moves a camera framed at pose `from` along with the vehicle to pose `to`: the target follows
// the bounds' centre (chase: also the heading), distance and angles unchanged (the GUI's
// playback with a user-adjusted view).
OrbitCamera followCamera(const OrbitCamera& c, const Scene& s, const Pose& from, const Pose& to, CameraPreset preset);

}  // namespace camber::render
