#pragma once
// PAC2002 Magic Formula tire: steady-state forces and moments at the contact point.
//
// Equation numbers (4.Exx) refer to H. B. Pacejka, Tire and Vehicle Dynamics, 2nd ed. (2006),
// Section 4.3.2 (full set of Magic Formula equations), in the PAC2002 / MF-Tyre 5.2 form that
// Adams/Car PAC2002 and Project Chrono ChPac02Tire use: camber γ enters directly (scaled by
// LGAX/LGAY/LGAZ) instead of sin γ, slip angle α instead of tan α, and the aligning-moment
// equivalent slips use atan(sqrt(tan²α + (Kxk/Kya)² κ²)).
//
// Axes and signs: ISO / TYDEX W axes (x forward along the wheel heading in the road plane,
// z along the road normal, up; y = z × x, to the left). Inputs: κ = -(vx - Ω Re)/|vx|
// (negative braking), α = atan(vy/|vx|) (positive when the contact point slides to the left),
// γ inclination (positive = wheel top leans to -y, to the right seen from behind), vx the
// longitudinal speed of the contact point [m/s]. Outputs in N and N m, acting on the tire at
// the contact point, in W axes. Units SI, angles in rad.
//
// All physics is templated on the scalar type S (double, ADOL-C adouble, adtl::adouble).
// Branches read camber::value(x); the discontinuous sgn(.) of the curvature factors Ex, Ey only
// switches terms that vanish to third order at zero slip, so forces stay C2 there.
#include <cmath>
#include <optional>

#include "engine/core/scalar.hpp"
#include "engine/tires/tir_file.hpp"

namespace camber {

template <class S>
struct TireForces {
  S fx, fy, fz, mx, my, mz;
};

// Pure-slip characteristic values at a load and camber, in the file's own side convention.
template <class S>
struct Pac2002Coefficients {
  S fz;        // load used by the Magic Formula (min(Fz, FZMAX))
  S dfz;       // normalised load increment (4.E2a)
  S kxk;       // longitudinal slip stiffness dFx0/dκ at κx = 0 (4.E15) [N]
  S kya;       // cornering stiffness dFy0/dα at αy = 0 (4.E25) [N/rad]
  S mux, muy;  // peak friction coefficients (4.E13, 4.E23)
  S dx, dy;    // peak factors (4.E12, 4.E22) [N]
  S cx, cy;    // shape factors (4.E11, 4.E21)
  S shx, svx;  // longitudinal horizontal [-] and vertical [N] shifts (4.E17, 4.E18)
  S shy, svy;  // lateral horizontal [rad] and vertical [N] shifts (4.E27, 4.E28)
};

namespace pac2002_detail {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDenEps = 1e-6;    // εx, εy of (4.E16), (4.E26) [N]
inline constexpr double kSqrtEps = 1e-24;  // keeps sqrt differentiable at 0 (equivalent slips)

// |x| by branch (kinks only where PAC2002 itself has |.|).
template <class S>
S absOf(const S& x) {
  if (value(x) < 0) return S(-x);
  return x;
}

// sgn(x) as a constant (0 at 0).
template <class S>
double signOf(const S& x) {
  const double v = value(x);
  return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0);
}

// min(x, hi) by branch.
template <class S>
S upperLimit(const S& x, double hi) {
  if (value(x) > hi) return S(hi);
  return x;
}

// Hard clamp to [lo, hi] (derivative 0 outside the range).
template <class S>
S clampTo(const S& x, double lo, double hi) {
  if (value(x) < lo) return S(lo);
  if (value(x) > hi) return S(hi);
  return x;
}

// Denominator guard of (4.E16)/(4.E26): c + ε sgn(c).
template <class S>
S guardDen(const S& c) {
  if (value(c) < 0) return S(c - kDenEps);
  return S(c + kDenEps);
}

// Inner argument of the Magic Formula: B x - E (B x - atan(B x)) (4.E9).
template <class S>
S mfArg(const S& b, const S& e, const S& x) {
  using std::atan;
  const S bx = b * x;
  return S(bx - e * (bx - atan(bx)));
}

// Low-speed fade factor: 1 for |vx| >= VXLOW, 0.5 (1 - cos(pi vx / VXLOW)) below
// (the raised-cosine VXLOW weighting of MF-Tyre evaluators; C1 at ±VXLOW, even and C-infinity
// at vx = 0, where it is 0 with zero slope).
template <class S>
S lowSpeedWeight(const S& vx, double vxlow) {
  using std::cos;
  if (std::fabs(value(vx)) >= vxlow) return S(1.0);
  return S(0.5 * (1.0 - cos(kPi * vx / vxlow)));
}

// Smooth sign of vx: ±1 beyond ±VXLOW, sin(pi/2 vx / VXLOW) between (C1, odd, 0 at 0).
template <class S>
S smoothSign(const S& vx, double vxlow) {
  using std::sin;
  if (value(vx) >= vxlow) return S(1.0);
  if (value(vx) <= -vxlow) return S(-1.0);
  return S(sin(0.5 * kPi * vx / vxlow));
}

// Magic Formula load: Fz limited to FZMAX, Fz0' (4.E1) and dfz (4.E2a).
template <class S>
struct Load {
  S fz, dfz;
  double fz0p;
};

template <class S>
Load<S> loadTerms(const TireProperties& p, const S& fz) {
  Load<S> l;
  l.fz0p = p.FNOMIN * p.LFZO;                      // (4.E1)
  l.fz = upperLimit(fz, p.FZMAX);                  // FZMAX: documented hard limit
  l.dfz = S((l.fz - l.fz0p) / l.fz0p);             // (4.E2a)
  return l;
}

// Longitudinal pure-slip coefficients (4.E11)-(4.E18); lmux includes the road scale.
template <class S>
void longitudinalCoefficients(const TireProperties& p, const Load<S>& l, const S& gamma,
                              double lmux, Pac2002Coefficients<S>& c) {
  using std::exp;
  const S gx = gamma * p.LGAX;
  c.cx = S(p.PCX1 * p.LCX);                                                  // (4.E11)
  c.mux = S((p.PDX1 + p.PDX2 * l.dfz) * (1.0 - p.PDX3 * gx * gx) * lmux);    // (4.E13)
  c.dx = S(c.mux * l.fz);                                                    // (4.E12)
  c.kxk = S(l.fz * (p.PKX1 + p.PKX2 * l.dfz) * exp(p.PKX3 * l.dfz) * p.LKX); // (4.E15)
  c.shx = S((p.PHX1 + p.PHX2 * l.dfz) * p.LHX);                              // (4.E17)
  c.svx = S(l.fz * (p.PVX1 + p.PVX2 * l.dfz) * p.LVX * lmux);                // (4.E18)
}

// Lateral pure-slip coefficients (4.E21)-(4.E28); lmuy includes the road scale.
template <class S>
void lateralCoefficients(const TireProperties& p, const Load<S>& l, const S& gamma,
                         double lmuy, Pac2002Coefficients<S>& c) {
  using std::atan;
  using std::sin;
  const S gy = gamma * p.LGAY;
  c.cy = S(p.PCY1 * p.LCY);                                                  // (4.E21)
  c.muy = S((p.PDY1 + p.PDY2 * l.dfz) * (1.0 - p.PDY3 * gy * gy) * lmuy);    // (4.E23)
  c.dy = S(c.muy * l.fz);                                                    // (4.E22)
  const S load_shape = sin(2.0 * atan(l.fz / (p.PKY2 * l.fz0p)));
  c.kya = S(p.PKY1 * l.fz0p * load_shape * (1.0 - p.PKY3 * absOf(gy)) * p.LKY);  // (4.E25)
  c.shy = S((p.PHY1 + p.PHY2 * l.dfz) * p.LHY + p.PHY3 * gy * p.LKYG);       // (4.E27)
  c.svy = S(l.fz * ((p.PVY1 + p.PVY2 * l.dfz) * p.LVY +
                    (p.PVY3 + p.PVY4 * l.dfz) * gy * p.LKYG) * lmuy);        // (4.E28)
}

// Pure longitudinal force Fx0 (4.E9), (4.E10), (4.E14), (4.E16).
template <class S>
S pureFx(const TireProperties& p, const Load<S>& l, const Pac2002Coefficients<S>& c,
         const S& kappa) {
  using std::atan;
  using std::sin;
  const S kx = kappa + c.shx;                                                // (4.E10)
  const S ex = upperLimit(S((p.PEX1 + p.PEX2 * l.dfz + p.PEX3 * l.dfz * l.dfz) *
                            (1.0 - p.PEX4 * signOf(kx)) * p.LEX), 1.0);      // (4.E14)
  const S bx = c.kxk / guardDen(S(c.cx * c.dx));                             // (4.E16)
  return S(c.dx * sin(c.cx * atan(mfArg(bx, ex, kx))) + c.svx);              // (4.E9)
}

// Pure lateral force Fy0 (4.E19), (4.E20), (4.E24), (4.E26).
template <class S>
S pureFy(const TireProperties& p, const Load<S>& l, const Pac2002Coefficients<S>& c,
         const S& alpha, const S& gamma) {
  using std::atan;
  using std::sin;
  const S gy = gamma * p.LGAY;
  const S ay = alpha + c.shy;                                                // (4.E20)
  const S ey = upperLimit(S((p.PEY1 + p.PEY2 * l.dfz) *
                            (1.0 - (p.PEY3 + p.PEY4 * gy) * signOf(ay)) * p.LEY), 1.0);  // (4.E24)
  const S by = c.kya / guardDen(S(c.cy * c.dy));                             // (4.E26)
  return S(c.dy * sin(c.cy * atan(mfArg(by, ey, ay))) + c.svy);              // (4.E19)
}

// Aligning-moment factors: pneumatic trail (Bt..Et, αt) and residual moment (Br, Dr, αr).
template <class S>
struct Aligning {
  S bt, ct, dt, et, at, br, dr, ar;
};

template <class S>
Aligning<S> aligningFactors(const TireProperties& p, const Load<S>& l,
                            const Pac2002Coefficients<S>& c, const S& alpha, const S& gamma,
                            const S& sgn_vx, double lmuy) {
  using std::atan;
  Aligning<S> a;
  const S gz = gamma * p.LGAZ;
  const double r0 = p.UNLOADED_RADIUS;
  const S sht = S(p.QHZ1 + p.QHZ2 * l.dfz + (p.QHZ3 + p.QHZ4 * l.dfz) * gz);   // (4.E35)
  S shf = c.shy;                                                               // (4.E38)
  if (value(c.kya) != 0) shf = S(c.shy + c.svy / c.kya);
  a.at = S(alpha + sht);                                                       // (4.E34)
  a.ar = S(alpha + shf);                                                       // (4.E37)
  a.bt = S((p.QBZ1 + p.QBZ2 * l.dfz + p.QBZ3 * l.dfz * l.dfz) *
           (1.0 + p.QBZ4 * gz + p.QBZ5 * absOf(gz)) * p.LKY / lmuy);           // (4.E40)
  a.ct = S(p.QCZ1);                                                            // (4.E41)
  a.dt = S(l.fz * (p.QDZ1 + p.QDZ2 * l.dfz) * (1.0 + p.QDZ3 * gz + p.QDZ4 * gz * gz) *
           (r0 / l.fz0p) * p.LTR * sgn_vx);                                    // (4.E42)
  a.et = upperLimit(S((p.QEZ1 + p.QEZ2 * l.dfz + p.QEZ3 * l.dfz * l.dfz) *
                      (1.0 + (p.QEZ4 + p.QEZ5 * gz) * (2.0 / kPi) *
                                 atan(a.bt * a.ct * a.at))), 1.0);             // (4.E43)
  a.br = S(p.QBZ9 * p.LKY / lmuy + p.QBZ10 * (c.kya / guardDen(S(c.cy * c.dy))) * c.cy);  // (4.E44)
  a.dr = S(l.fz * ((p.QDZ6 + p.QDZ7 * l.dfz) * p.LRES + (p.QDZ8 + p.QDZ9 * l.dfz) * gz) *
           r0 * lmuy * sgn_vx);                                                // (4.E47)
  return a;
}

// Pneumatic trail t(x) (4.E33 / 4.E73), even in x.
template <class S>
S trail(const Aligning<S>& a, const S& x, const S& alpha) {
  using std::atan;
  using std::cos;
  return S(a.dt * cos(a.ct * atan(mfArg(a.bt, a.et, x))) * cos(alpha));
}

// Residual moment Mzr(x) (4.E36 / 4.E75), even in x.
template <class S>
S residualMoment(const Aligning<S>& a, const S& x, const S& alpha) {
  using std::atan;
  using std::cos;
  return S(a.dr * cos(atan(a.br * x)) * cos(alpha));
}

// Combined-slip weighting cos(C atan(B x - E (B x - atan B x))) normalised at x = sh
// (Gxa (4.E51)-(4.E52), Gyk (4.E59)-(4.E60)).
template <class S>
S combinedWeight(const S& b, double cc, const S& e, const S& x, const S& sh) {
  using std::atan;
  using std::cos;
  return S(cos(cc * atan(mfArg(b, e, x))) / cos(cc * atan(mfArg(b, e, sh))));
}

// Equivalent slip of (4.E77)/(4.E78), PAC2002 form, without its sgn(.) factor: the trail and
// residual moment are even functions of it, so |.| gives the identical, continuous result.
template <class S>
S equivalentSlip(const S& a, const S& ratio, const S& kappa) {
  using std::atan;
  using std::sqrt;
  using std::tan;
  const S ta = tan(a);
  return S(atan(sqrt(ta * ta + ratio * ratio * kappa * kappa + kSqrtEps)));
}

// Overturning moment (4.E69) with the TNO QSX4..QSX11 extension.
template <class S>
S overturningMoment(const TireProperties& p, const Load<S>& l, const S& fy, const S& gamma) {
  using std::atan;
  using std::cos;
  using std::sin;
  const S fzn = l.fz / l.fz0p;
  const S fyn = fy / l.fz0p;
  const S q6 = p.QSX6 * fzn;
  const S ext = S(p.QSX4 * cos(p.QSX5 * atan(q6 * q6)) *
                      sin(p.QSX7 * gamma + p.QSX8 * atan(p.QSX9 * fyn)) +
                  p.QSX10 * atan(p.QSX11 * fzn) * gamma);
  return S(p.UNLOADED_RADIUS * l.fz *
           (p.QSX1 * p.LVMX - p.QSX2 * gamma + p.QSX3 * fyn + ext) * p.LMX);
}

// Rolling resistance moment, MF-Tyre 5.2 form (4.E70 with V0 = LONGVL), sign opposing rolling.
template <class S>
S rollingMoment(const TireProperties& p, const S& fz, const S& fx, const S& vx) {
  const S vn = vx / p.LONGVL;
  const S vn2 = vn * vn;
  const S c = S(p.QSY1 + p.QSY2 * fx / p.FNOMIN + p.QSY3 * absOf(vn) + p.QSY4 * vn2 * vn2);
  return S(-p.UNLOADED_RADIUS * fz * c * p.LMY * smoothSign(vx, p.VXLOW));
}

// Slip forces and aligning moment of one evaluation.
template <class S>
struct SlipForces {
  S fx, fy, mz;
};

// Combined slip: Fx = Gxa Fx0, Fy = Gyk Fy0 + SVyk, Mz = -t Fy' + Mzr + s Fx (4.E50)-(4.E78).
template <class S>
SlipForces<S> combinedSlip(const TireProperties& p, const Load<S>& l,
                           const Pac2002Coefficients<S>& c, const Aligning<S>& al, const S& fx0,
                           const S& fy0, const S& k, const S& a, const S& g) {
  using std::atan;
  using std::cos;
  using std::sin;
  SlipForces<S> f;
  // Longitudinal: Gxa (4.E51)-(4.E57)
  const S exa = upperLimit(S(p.REX1 + p.REX2 * l.dfz), 1.0);                          // (4.E56)
  const S bxa = S(p.RBX1 * cos(atan(p.RBX2 * k)) * p.LXAL);                           // (4.E54)
  f.fx = S(combinedWeight(bxa, p.RCX1, exa, S(a + p.RHX1), S(p.RHX1)) * fx0);         // (4.E50)

  // Lateral: Gyk and the kappa-induced side force SVyk (4.E58)-(4.E67)
  const S shyk = S(p.RHY1 + p.RHY2 * l.dfz);                                          // (4.E65)
  const S eyk = upperLimit(S(p.REY1 + p.REY2 * l.dfz), 1.0);                          // (4.E64)
  const S byk = S(p.RBY1 * cos(atan(p.RBY2 * (a - p.RBY3))) * p.LYKA);                // (4.E62)
  const S dvyk = S(c.muy * l.fz * (p.RVY1 + p.RVY2 * l.dfz + p.RVY3 * g * p.LGAY) *
                   cos(atan(p.RVY4 * a)));                                            // (4.E67)
  const S svyk = S(dvyk * sin(p.RVY5 * atan(p.RVY6 * k)) * p.LVYKA);                  // (4.E66)
  f.fy = S(combinedWeight(byk, p.RCY1, eyk, S(k + shyk), shyk) * fy0 + svyk);         // (4.E58)

  // Aligning moment at the equivalent slips, Fy' = Fy - SVyk (MF-Tyre 5.2)
  S ratio = S(0.0);
  if (value(c.kya) != 0) ratio = S(c.kxk / c.kya);
  const S at_eq = equivalentSlip(al.at, ratio, k);                                    // (4.E77)
  const S ar_eq = equivalentSlip(al.ar, ratio, k);                                    // (4.E78)
  const S s = S(p.UNLOADED_RADIUS * (p.SSZ1 + p.SSZ2 * f.fy / l.fz0p +
                                     (p.SSZ3 + p.SSZ4 * l.dfz) * g * p.LGAZ) * p.LS);  // (4.E76)
  f.mz = S(-trail(al, at_eq, a) * (f.fy - svyk) + residualMoment(al, ar_eq, a) +
           s * f.fx);                                                                 // (4.E71)
  return f;
}

}  // namespace pac2002_detail

// Pure-slip coefficients (Kxk, Kya, Dx, Dy, ...) at load fz and camber gamma, file's side
// convention, scaling factors applied, road friction scale on LMUX/LMUY. fz must be > 0.
template <class S>
Pac2002Coefficients<S> pac2002Coefficients(const TireProperties& p, const S& fz, const S& gamma,
                                           double mu_road_scale = 1.0) {
  using namespace pac2002_detail;
  const Load<S> l = loadTerms(p, fz);
  const S g = clampTo(gamma, p.CAMMIN, p.CAMMAX);
  Pac2002Coefficients<S> c;
  c.fz = l.fz;
  c.dfz = l.dfz;
  longitudinalCoefficients(p, l, g, p.LMUX * mu_road_scale, c);
  lateralCoefficients(p, l, g, p.LMUY * mu_road_scale, c);
  return c;
}

// Relaxation lengths of the PAC2002 / MF-Tyre 5.2 transient model at load fz and camber gamma,
// scaling factors applied:
//   σκ = Fz (PTX1 + PTX2 dfz) exp(-PTX3 dfz) R0 / Fz0' LSGKP          (longitudinal)
//   σα = PTY1 sin(2 atan(Fz / (PTY2 Fz0'))) (1 - PKY3 |γ|) R0 LFZO LSGAL  (lateral)
// with Fz0' = FNOMIN LFZO, dfz = (Fz - Fz0') / Fz0', R0 the unloaded radius. Both [m]; fz > 0.
template <class S>
struct RelaxationLengths {
  S kappa, alpha;
};
template <class S>
RelaxationLengths<S> pac2002RelaxationLengths(const TireProperties& p, const S& fz, const S& gamma) {
  using std::atan;
  using std::exp;
  using std::sin;
  using namespace pac2002_detail;
  const double fz0 = p.FNOMIN * p.LFZO;
  const S dfz = (fz - fz0) / fz0;
  const S g = clampTo(gamma, p.CAMMIN, p.CAMMAX);
  RelaxationLengths<S> r;
  r.kappa = S(fz * (p.PTX1 + p.PTX2 * dfz) * exp(S(-p.PTX3 * dfz)) * (p.UNLOADED_RADIUS / fz0) * p.LSGKP);
  r.alpha = S(p.PTY1 * sin(S(2.0 * atan(S(fz / (p.PTY2 * fz0))))) * (1.0 - p.PKY3 * absOf(g)) * p.UNLOADED_RADIUS *
              p.LFZO * p.LSGAL);
  return r;
}

// The file gives the transient model's coefficients (PTX1 and PTY1 positive, PTY2 not zero).
inline bool hasRelaxationLengths(const TireProperties& p) { return p.PTX1 > 0 && p.PTY1 > 0 && p.PTY2 != 0; }

// PAC2002 steady-state forces and moments (W axes, at the contact point).
//  fz     vertical load [N] (<= 0: everything zero)
//  kappa  longitudinal slip [-], clamped to [KPUMIN, KPUMAX]
//  alpha  slip angle [rad], clamped to [ALPMIN, ALPMAX]
//  gamma  inclination angle [rad], clamped to [CAMMIN, CAMMAX]
//  vx     longitudinal contact-point speed [m/s]: low-speed fade below VXLOW, sign of My / Mz
//  mu_road_scale  multiplies LMUX and LMUY (road friction relative to the test surface)
//  mounted_side   side the tire is mounted on; if it differs from the file's TYRESIDE the
//                 lateral behaviour is mirrored: F(α, γ) = mirror(F_file(-α, -γ)), i.e. Fy, Mx,
//                 Mz change sign. Default: the file's own side (no mirroring).
template <class S>
TireForces<S> pac2002Forces(const TireProperties& p, const S& fz, const S& kappa, const S& alpha,
                            const S& gamma, const S& vx, double mu_road_scale = 1.0,
                            std::optional<TireSide> mounted_side = std::nullopt) {
  using namespace pac2002_detail;
  // No contact: no force
  if (value(fz) <= 0) return {S(0.0), S(0.0), S(0.0), S(0.0), S(0.0), S(0.0)};

  // Mirror the lateral inputs for a tire mounted on the other side
  const bool mirror = mounted_side && *mounted_side != p.TYRESIDE;
  const double m = mirror ? -1.0 : 1.0;
  const S k = clampTo(kappa, p.KPUMIN, p.KPUMAX);
  const S a = clampTo(S(m * alpha), p.ALPMIN, p.ALPMAX);
  const S g = clampTo(S(m * gamma), p.CAMMIN, p.CAMMAX);

  // Load, pure-slip coefficients and pure forces
  const double lmux = p.LMUX * mu_road_scale, lmuy = p.LMUY * mu_road_scale;
  const Load<S> l = loadTerms(p, fz);
  Pac2002Coefficients<S> c;
  longitudinalCoefficients(p, l, g, lmux, c);
  lateralCoefficients(p, l, g, lmuy, c);
  const S fx0 = pureFx(p, l, c, k);
  const S fy0 = pureFy(p, l, c, a, g);
  const S sgn_vx = smoothSign(vx, p.VXLOW);
  const Aligning<S> al = aligningFactors(p, l, c, a, g, sgn_vx, lmuy);

  // Forces and aligning moment, combined or uncombined slip (USE_MODE)
  const bool combined = p.USE_MODE == 4 || p.USE_MODE == 14;
  SlipForces<S> f;
  if (combined) {
    f = combinedSlip(p, l, c, al, fx0, fy0, k, a, g);
  } else {
    // Uncombined: Mz0 = -t0 Fy0 + Mzr0 (4.E31)
    f = {fx0, fy0, S(-trail(al, al.at, a) * fy0 + residualMoment(al, al.ar, a))};
  }

  // Low-speed fade of the slip forces and aligning moment (VXLOW)
  const S w = lowSpeedWeight(vx, p.VXLOW);
  const S fx = S(w * f.fx), fy = S(w * f.fy), mz = S(w * f.mz);

  // Overturning and rolling-resistance moments, then mirror back
  const S mx = overturningMoment(p, l, fy, g);
  const S my = rollingMoment(p, fz, fx, vx);
  return {fx, S(m * fy), fz, S(m * mx), my, S(m * mz)};
}

// Friction utilisation of a tire: the force point (Fx, Fy) on the friction ellipse of the
// Magic Formula's peak coefficients at that load and camber,
//   u = sqrt((Fx / (μx Fz'))² + (Fy / (μy Fz'))²),  Fz' = min(Fz, FZMAX),
// 0 at free rolling, 1 at the peak force of pure slip (sliding beyond). 0 without load.
template <class S>
S frictionUtilisation(const TireProperties& p, const S& fz, const S& fx, const S& fy, const S& gamma,
                      double mu_road_scale = 1.0, std::optional<TireSide> mounted_side = std::nullopt) {
  using namespace pac2002_detail;
  using std::sqrt;
  if (value(fz) <= 0) return S(0.0);
  const double m = (mounted_side && *mounted_side != p.TYRESIDE) ? -1.0 : 1.0;
  const S g = clampTo(S(m * gamma), p.CAMMIN, p.CAMMAX);
  const Load<S> l = loadTerms(p, fz);
  Pac2002Coefficients<S> c;
  longitudinalCoefficients(p, l, g, p.LMUX * mu_road_scale, c);
  lateralCoefficients(p, l, g, p.LMUY * mu_road_scale, c);
  const S ux = S(fx / (c.mux * l.fz)), uy = S(fy / (c.muy * l.fz));
  return S(sqrt(S(ux * ux + uy * uy + 1e-24)));
}

}  // namespace camber
