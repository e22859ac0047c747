#pragma once
// Suspension kinematics: the curves a suspension engineer checks, over wheel travel, with the
// bodywork held at its reference pose and the steering at its reference (driven) angle. One
// joint coordinate that moves the wheel (a wishbone angle, an axle's height) is swept; the
// loops are closed at every point by the model's own position problem, and the rates by its
// velocity transformation, so that slopes are exact, not differenced:
//   travel      wheel-centre height relative to the reference, bodywork axes [m];
//   steer (toe) the wheel's steer angle relative to the bodywork (bump steer) [rad];
//   camber      the wheel plane's inclination from the bodywork's vertical, positive with the
//               wheel's top leaning outwards [rad];
//   half track  the contact point's distance from the bodywork's x-z plane [m]; contact x [m];
//   wheel path  the wheel centre's fore-aft motion per unit travel (side view) [m/m];
//   roll centre the height above the contact point where the line through the contact point,
//               perpendicular to its path in the front view (its velocity under travel), meets
//               the centre plane y = 0: the roll centre of a symmetric suspension [m];
//   kingpin     when the wheel carrier hangs on two spherical joints (the ball joints of a
//               double wishbone): their axis's inclination in the front view (positive with
//               its top inboard) and in the side view (caster, positive with its top rearward)
//               [rad], and the kingpin offset at the ground (the axis's ground point to the
//               contact point, positive outboard) [m]; a pair of ball joints whose line is more
//               than 45° from the vertical (a rigid axle's links) is not taken for a kingpin.
// The other independent coordinates are held: meaningful for an independent suspension. For a
// rigid axle, sweeping one of its coordinates holds the rest (roll, the stabilizer arms), which
// is not the parallel wheel travel a kinematics rig applies.
#include <string>
#include <vector>

#include "engine/model/model.hpp"

namespace camber {

struct KinematicsOptions {
  std::string coordinate;  // "<joint>.<coordinate>", kept independent and swept
  std::string tire;        // the tire whose wheel is reported
  double from = 0, to = 0; // the coordinate's range [its unit: rad or m]
  int points = 21;
  // Parameters (hardpoints) to differentiate the characteristics with respect to, at the design
  // position (KinematicsResult::derivatives) and along the curve at fixed travel
  // (curve_derivatives): exact, by forward AD through the position and velocity problems.
  std::vector<int> params;
};

struct KinematicsPoint {
  double q = 0;                 // the swept coordinate [rad or m]
  double travel = 0;            // [m]
  double steer = 0, camber = 0; // [rad]
  double half_track = 0, contact_x = 0;  // [m]
  double roll_centre = 0;       // [m] above the contact point (NaN where the path is horizontal)
  double dsteer_dtravel = 0;    // [rad/m] bump steer gradient
  double dcamber_dtravel = 0;   // [rad/m] camber gain
  // [m/m] the wheel centre's fore-aft motion per unit travel (side view, positive forward): the
  // tangent of its path's inclination, the anti-dive / anti-lift geometry of the suspension
  double dx_dtravel = 0;
  double kingpin = 0, caster = 0, kingpin_offset = 0;  // [rad, rad, m]; NaN without ball joints
};

struct KinematicsResult {
  std::string coordinate, tire, coordinate_unit;
  bool has_kingpin = false;
  std::string kingpin_joints[2];
  std::vector<KinematicsPoint> points;
  // With KinematicsOptions::params: derivatives[j] holds d(characteristic)/d(parameter params[j])
  // at the design position (the reference configuration, q = 0), field by field (q and travel
  // are 0 there by construction), in the field's unit per the parameter's unit.
  std::vector<int> params;
  std::vector<KinematicsPoint> derivatives;
  // And along the curve: curve_derivatives[j][i] holds d(characteristic)/d(parameter params[j])
  // at the travel of points[i] held fixed (what moves a curve plotted over travel), field by
  // field; its `q` is the swept coordinate's shift that keeps the travel, dq/db, and its
  // `travel` 0 to rounding. Exact: forward AD through the position and velocity problems at q_i, then the
  // implicit function theorem on travel(q, b) = travel_i, dq/db = -(∂travel/∂b) / (∂travel/∂q),
  // and the characteristics in AD at q_i + dq/db δb.
  std::vector<std::vector<KinematicsPoint>> curve_derivatives;
};

// InputError when the model has no vehicle block, the coordinate or tire is unknown, or the
// coordinate cannot be swept independently (the loops fix it, or it is driven); NumericalError
// (with the coordinate's value) where the loops cannot be closed.
KinematicsResult suspensionKinematics(const Model& m, const KinematicsOptions& o);

}  // namespace camber
