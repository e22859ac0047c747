#pragma once
// Linearized vibration modes about the current state (normally steady straight running):
// eigenvalues of the state Jacobian ∂f/∂y of the equations of motion on the independent
// coordinates, by central differences. Used to check ride frequencies (body bounce, pitch,
// roll, wheel hop) against their design ranges.
#include <complex>
#include <string>
#include <vector>

#include "engine/integration/simulation.hpp"

namespace camber {

struct LinearMode {
  std::complex<double> eigenvalue;  // [1/s]
  double frequency_hz = 0.0;        // undamped natural frequency |λ| / 2π [Hz]
  double damped_hz = 0.0;           // Im λ / 2π [Hz]
  double damping_ratio = 0.0;       // -Re λ / |λ|
  std::string body;                 // body with the largest share of the modal kinetic energy
  double body_share = 0.0;          // that share (0..1)
  std::string motion;               // its main motion in its own axes: x, y, z, roll, pitch, yaw
};

// Oscillatory modes (Im λ > 0), sorted by frequency. Each is described by the body that carries
// most of its kinetic energy (ż = R v for the eigenvector's position part v, body twists from the
// tree's screw axes) and that body's main motion (velocity of its centre of mass and angular
// velocity in its own axes, rotations with a 1 m lever). `d` is left evaluated at its state.
std::vector<LinearMode> linearModes(Data<double>& d, const SolverOptions& so, double t = 0.0);

}  // namespace camber
