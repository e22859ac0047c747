#pragma once
// Small 3D and 6D vector algebra used by the recursive kinematics.
//
// Notation (García de Jalón's semi-recursive formulation): the velocity of a body is the
// 6-vector Z = [ṡ; ω], ṡ the velocity of the body point that momentarily sits at the ground
// origin and ω the angular velocity, both in ground axes. A point P of the body moves with
// v_P = ṡ + ω × P. A joint axis fixed in a body moving with Z changes as ḃ = Z ×m b.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace camber {

template <class S> using Vec3 = Eigen::Matrix<S, 3, 1>;
template <class S> using Vec6 = Eigen::Matrix<S, 6, 1>;
template <class S> using Mat3 = Eigen::Matrix<S, 3, 3>;
template <class S> using Mat6 = Eigen::Matrix<S, 6, 6>;
template <class S> using VecX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <class S> using MatX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;

// The 6-vector [top; bottom] of two 3-vectors (expressions allowed). Fixed-size halves: a comma
// initializer writes through dynamic-size blocks, whose vectorised path GCC 12 flags with false
// -Warray-bounds warnings under AVX (and which cost a size test per half).
template <class S, class A, class B>
Vec6<S> stack(const A& top, const B& bottom) {
  Vec6<S> v;
  v.template head<3>() = top;
  v.template tail<3>() = bottom;
  return v;
}

// Skew-symmetric matrix: skew(a) b = a × b.
template <class S>
Mat3<S> skew(const Vec3<S>& a) {
  Mat3<S> m;
  m << S(0), -a(2), a(1), a(2), S(0), -a(0), -a(1), a(0), S(0);
  return m;
}

// Rotation by angle q about the unit axis a (Rodrigues): a constant axis (A = double) or one in
// the scalar type (a joint axis that depends on parameters).
template <class S, class A>
Mat3<S> rotationAbout(const Vec3<A>& a, const S& q) {
  using std::cos;
  using std::sin;
  const S c = cos(q), s = sin(q);
  const S v = S(1) - c;
  Mat3<S> r;
  r << c + a(0) * a(0) * v, a(0) * a(1) * v - a(2) * s, a(0) * a(2) * v + a(1) * s,
       a(1) * a(0) * v + a(2) * s, c + a(1) * a(1) * v, a(1) * a(2) * v - a(0) * s,
       a(2) * a(0) * v - a(1) * s, a(2) * a(1) * v + a(0) * s, c + a(2) * a(2) * v;
  return r;
}

// Motion cross product V ×m b for V = [v; ω], b = [b_v; b_ω]:
// [ω × b_v + v × b_ω; ω × b_ω].
template <class S>
Vec6<S> crossMotion(const Vec6<S>& V, const Vec6<S>& b) {
  const Vec3<S> v = V.template head<3>(), w = V.template tail<3>();
  const Vec3<S> bv = b.template head<3>(), bw = b.template tail<3>();
  Vec6<S> r;
  r.template head<3>() = w.cross(bv) + v.cross(bw);
  r.template tail<3>() = w.cross(bw);
  return r;
}

// Cast a double vector/matrix to scalar S.
template <class S, class Derived>
auto cast(const Eigen::MatrixBase<Derived>& m) {
  return m.template cast<S>();
}

}  // namespace camber
