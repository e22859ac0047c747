#pragma once
// Implementation of the semi-recursive stages (see semi_recursive.hpp for the notation).
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "engine/core/adolc_eigen.hpp"
#include "engine/core/errors.hpp"
#include "engine/core/forward_ad.hpp"
#include "engine/core/scalar.hpp"
#include "engine/forces/force_elements.hpp"
#include "engine/model/lane_path.hpp"
#include "engine/model/time_function.hpp"
#include "engine/multibody/semi_recursive.hpp"

namespace camber {

template <class S>
Data<S>::Data(const Model& m) : model(&m) {
  const size_t n = m.nodes.size(), nb = m.bodies.size();
  const Eigen::Index ni = static_cast<Eigen::Index>(n), mc = static_cast<Eigen::Index>(m.rows.size());
  z = VecX<S>::Zero(ni);
  zd = VecX<S>::Zero(ni);
  zdd = VecX<S>::Zero(ni);
  R.assign(n, Mat3<S>::Identity());
  p.assign(n, Vec3<S>::Zero());
  b.assign(n, Vec6<S>::Zero());
  Z.assign(n, Vec6<S>::Zero());
  A0.assign(n, Vec6<S>::Zero());
  Mbar.assign(n, CompositeInertia{S(0), Vec3<S>::Zero(), Mat3<S>::Zero()});
  Fbar.assign(n, Vec6<S>::Zero());
  c.assign(nb, Vec3<S>::Zero());
  J.assign(nb, Mat3<S>::Zero());
  F.assign(nb, Vec6<S>::Zero());
  Qjoint = VecX<S>::Zero(ni);
  tires.assign(m.forces.size(), TireReport<S>{});
  const Eigen::Index nc = static_cast<Eigen::Index>(m.controllers.size());
  xc = VecX<S>::Zero(m.extraStates());
  xc_dot = VecX<S>::Zero(m.extraStates());
  controller_torque = VecX<S>::Zero(nc);
  phi = VecX<S>::Zero(mc);
  phi_bias = VecX<S>::Zero(mc);
  phi_z = MatX<S>::Zero(mc, ni);
  Mz = MatX<S>::Zero(ni, ni);
  Qz = VecX<S>::Zero(ni);
  kvec = VecX<S>::Zero(ni);
  // Structural zeros of Φ_z (Data::row_common, row_uses).
  row_common.assign(m.rows.size(), 0);
  row_uses.assign(m.rows.size(), std::vector<char>(n, 0));
  for (size_t i = 0; i < m.rows.size(); ++i) {
    const ConstraintRow& cr = m.rows[i];
    std::vector<int> nodes = {cr.a, cr.b};
    if (cr.kind == ConstraintRow::Kind::PointAlong) nodes.push_back(cr.c);
    bool ground = false;
    for (int nd : nodes) ground = ground || nd < 0;
    if (!ground) {
      // The common suffix (root last) of the nodes' paths.
      const std::vector<int>& p0 = m.nodes[static_cast<size_t>(nodes[0])].path;
      size_t common = p0.size();
      for (int nd : nodes) {
        const std::vector<int>& pk = m.nodes[static_cast<size_t>(nd)].path;
        size_t c = 0;
        while (c < common && c < pk.size() && pk[pk.size() - 1 - c] == p0[p0.size() - 1 - c]) ++c;
        common = c;
      }
      row_common[i] = static_cast<int>(common);
    }
    for (int nd : nodes) {
      if (nd < 0) continue;
      const std::vector<int>& pk = m.nodes[static_cast<size_t>(nd)].path;
      for (size_t q = 0; q + static_cast<size_t>(row_common[i]) < pk.size(); ++q) row_uses[i][static_cast<size_t>(pk[q])] = 1;
    }
  }
  row_used_cols.assign(m.rows.size(), {});
  for (size_t i = 0; i < m.rows.size(); ++i) {
    for (size_t k = 0; k < n; ++k)
      if (row_uses[i][k]) row_used_cols[i].push_back(static_cast<int>(k));
  }
  resetParameters(*this);
  // Default partition: every non-driven coordinate independent, no constraint rows.
  for (int k = 0; k < m.nq(); ++k) {
    if (m.driven[static_cast<size_t>(k)] >= 0) part.driven.push_back(k);
    else part.indep.push_back(k);
  }
}

template <class S>
void resetParameters(Data<S>& d) {
  d.params.clear();
  for (const Parameter& p : d.model->parameters) d.params.push_back(S(p.value));
  resolveConstants(d);
}

template <class S>
void resolveConstants(Data<S>& d) {
  const Model& m = *d.model;
  d.mass.clear();
  d.com_local.clear();
  d.inertia_local.clear();
  for (const Body& bd : m.bodies) {
    d.mass.push_back(d.val(bd.mass));
    d.com_local.push_back(d.val(bd.com));
    const auto& I = bd.inertia;
    Mat3<S> J;
    J << d.val(I[0]), d.val(I[3]), d.val(I[4]), d.val(I[3]), d.val(I[1]), d.val(I[5]), d.val(I[4]),
        d.val(I[5]), d.val(I[2]);
    d.inertia_local.push_back(J);
  }
  d.gravity = d.val(m.gravity_real);
  // Hardpoints, and whether each is live (see Data::node_live).
  // (Called for every seeded sensitivity evaluation: only the parametric entries are written.)
  auto resolve = [&d](std::vector<Vec3<S>>& out, size_t n, auto parametric, auto point) {
    if (out.size() != n) out.assign(n, Vec3<S>::Zero());
    for (size_t i = 0; i < n; ++i)
      if (parametric(i)) out[i] = d.val(point(i));
  };
  resolve(d.node_point, m.nodes.size(), [&](size_t i) { return m.nodes[i].parametric; },
          [&](size_t i) -> const Real3& { return m.nodes[i].point_r; });
  resolve(d.row_pa, m.rows.size(), [&](size_t i) { return m.rows[i].parametric; },
          [&](size_t i) -> const Real3& { return m.rows[i].pa_r; });
  resolve(d.row_pb, m.rows.size(), [&](size_t i) { return m.rows[i].parametric; },
          [&](size_t i) -> const Real3& { return m.rows[i].pb_r; });
  resolve(d.force_pa, m.forces.size(), [&](size_t i) { return m.forces[i].parametric; },
          [&](size_t i) -> const Real3& { return m.forces[i].pa_r; });
  resolve(d.force_pb, m.forces.size(), [&](size_t i) { return m.forces[i].parametric; },
          [&](size_t i) -> const Real3& { return m.forces[i].pb_r; });
  auto live = [](const Vec3<S>& v, const Eigen::Vector3d& model) {
    for (int i = 0; i < 3; ++i)
      if (carriesDerivatives(v(i)) || value(v(i)) != model(i)) return true;
    return false;
  };
  if (d.node_axis.size() != m.nodes.size()) d.node_axis.assign(m.nodes.size(), Vec3<S>::Zero());
  d.node_axis_live.assign(m.nodes.size(), 0);
  for (size_t i = 0; i < m.nodes.size(); ++i) {
    if (!m.nodes[i].axis_parametric) continue;
    using std::sqrt;
    const Vec3<S> a = d.val(m.nodes[i].axis_r);
    d.node_axis[i] = a / S(sqrt(a.dot(a)));
    d.node_axis_live[i] = live(d.node_axis[i], m.nodes[i].axis);
  }
  d.node_live.assign(m.nodes.size(), 0);
  d.row_live.assign(m.rows.size(), 0);
  d.force_live.assign(m.forces.size(), 0);
  d.geometry_live = false;
  for (size_t i = 0; i < m.nodes.size(); ++i) {
    d.node_live[i] = m.nodes[i].parametric && live(d.node_point[i], m.nodes[i].point);
    d.geometry_live = d.geometry_live || d.node_live[i] || d.node_axis_live[i];
  }
  if (d.row_length.size() != m.rows.size()) d.row_length.assign(m.rows.size(), S(0));
  for (size_t i = 0; i < m.rows.size(); ++i) {
    const ConstraintRow& cr = m.rows[i];
    d.row_live[i] = cr.parametric && (live(d.row_pa[i], cr.pa) || live(d.row_pb[i], cr.pb));
    d.geometry_live = d.geometry_live || d.row_live[i];
    if (cr.kind != ConstraintRow::Kind::Distance) continue;
    d.row_length[i] = d.val(cr.length);
    const bool length_live = cr.length.parametric() && carriesDerivatives(d.row_length[i]);
    d.geometry_live = d.geometry_live || length_live;
  }
  for (size_t i = 0; i < m.forces.size(); ++i)
    d.force_live[i] = m.forces[i].parametric && (live(d.force_pa[i], m.forces[i].pa) || live(d.force_pb[i], m.forces[i].pb));
}

// The ground position of a constraint row's point a (b: false) or b (true): from the model's
// double geometry, or from its hardpoint in the scalar type when the row is parametric.
template <class S>
Vec3<S> rowPoint(const Data<S>& d, size_t i, bool b) {
  const ConstraintRow& cr = d.model->rows[i];
  const int n = b ? cr.b : cr.a;
  if (d.row_live[i]) return worldPoint(d, n, b ? d.row_pb[i] : d.row_pa[i]);
  return worldPoint(d, n, b ? cr.pb : cr.pa);
}

// ---------------------------------------------------------------------------------------------
// Position stage
// ---------------------------------------------------------------------------------------------
template <class S>
void positionKinematics(Data<S>& d) {
  nodeFrames(d);
  bodyFrames(d);
}

template <class S>
void nodeFrames(Data<S>& d) {
  const Model& m = *d.model;
  for (size_t k = 0; k < m.nodes.size(); ++k) {
    const Node& nd = m.nodes[k];
    // Parent pose (ground: identity).
    const bool root = nd.parent < 0;
    const size_t pk = root ? 0 : static_cast<size_t>(nd.parent);
    const Mat3<S> Rp = root ? Mat3<S>::Identity() : d.R[pk];
    const Vec3<S> pp = root ? Vec3<S>::Zero() : d.p[pk];
    const S& q = d.z(static_cast<Eigen::Index>(k));
    if (d.node_axis_live[k] || (nd.kind == Node::Kind::Revolute && d.node_live[k])) {
      // An axis or a point that depends on parameters (a hardpoint): both in the scalar type.
      const Vec3<S> a = d.node_axis_live[k] ? d.node_axis[k] : Vec3<S>(cast<S>(nd.axis));
      const Vec3<S> u = Rp * a;
      if (nd.kind == Node::Kind::Revolute) {
        const Vec3<S> r = d.node_live[k] ? d.node_point[k] : Vec3<S>(cast<S>(nd.point));
        d.R[k] = Rp * rotationAbout<S>(a, q);
        const Vec3<S> rg = Rp * r + pp;
        d.p[k] = rg - d.R[k] * r;
        d.b[k] = stack<S>(rg.cross(u), u);
      } else {
        d.R[k] = Rp;
        d.p[k] = pp + u * q;
        d.b[k] = stack<S>(u, Vec3<S>::Zero());
      }
      continue;
    }
    const Vec3<S> u = timesConstant(Rp, nd.axis);  // joint axis in ground
    if (nd.kind == Node::Kind::Revolute) {
      // Rotation about the axis through `point`: x_parent = Rot (x - r) + r.
      const Mat3<S> Rot = rotationAbout<S>(nd.axis, q);
      const Eigen::Vector3d& r = nd.point;
      d.R[k] = Rp * Rot;
      const Vec3<S> rg = timesConstant(Rp, r) + pp;  // the joint point in ground
      d.p[k] = rg - timesConstant(d.R[k], r);
      d.b[k] = stack<S>(rg.cross(u), u);  // b = [r × u; u]
    } else {
      d.R[k] = Rp;
      d.p[k] = pp + u * q;
      d.b[k] = stack<S>(u, Vec3<S>::Zero());  // b = [u; 0]
    }
  }
}

template <class S>
void bodyFrames(Data<S>& d) {
  const Model& m = *d.model;
  // Body centres of mass and inertias in ground axes.
  for (size_t i = 0; i < m.bodies.size(); ++i) {
    const int n = m.bodies[i].node;
    d.c[i] = worldPoint(d, n, d.com_local[i]);
    d.J[i] = n < 0 ? d.inertia_local[i]
                   : Mat3<S>(d.R[static_cast<size_t>(n)] * d.inertia_local[i] *
                             d.R[static_cast<size_t>(n)].transpose());
  }
}

// Adds j · b_k to row r of Φ_z for every node k on the path of node n to the root, but for the
// row's common ancestors (Data::row_common: their terms cancel exactly; left out, the entries
// are exact zeros instead of rounding noise, and Rᵀ has fewer nonzeros).
template <class S>
void addJacobianRow(Data<S>& d, Eigen::Index r, int n, const Vec6<S>& j) {
  if (n < 0) return;
  const std::vector<int>& path = d.model->nodes[static_cast<size_t>(n)].path;
  const size_t end = path.size() - static_cast<size_t>(d.row_common[static_cast<size_t>(r)]);
  for (size_t q = 0; q < end; ++q) {
    const int k = path[q];
    d.phi_z(r, k) += j.dot(d.b[static_cast<size_t>(k)]);
  }
}

// Whether Φ_z(row, k) is not a structural zero (Data::row_uses). Structural zeros are never
// written (addJacobianRow), so products with them can be left out: in AD scalars each such term
// is a product of exactly zero tangents, in double an exact zero.
template <class S>
bool usesEntry(const Data<S>& d, Eigen::Index row, Eigen::Index k) {
  return d.row_uses[static_cast<size_t>(row)][static_cast<size_t>(k)] != 0;
}

// Data::part_pattern for the current partition, made again when the partition changed.
template <class S>
const PartitionPattern& partitionPattern(const Data<S>& d) {
  PartitionPattern& pp = d.part_pattern;
  const Partition& P = d.part;
  if (pp.built && pp.rows == P.rows && pp.dep == P.dep && pp.indep == P.indep && pp.driven == P.driven) return pp;
  pp.rows = P.rows;
  pp.dep = P.dep;
  pp.indep = P.indep;
  pp.driven = P.driven;
  const size_t nr = P.rows.size();
  pp.dep_of_row.assign(nr, {});
  pp.indep_of_row.assign(nr, {});
  pp.driven_of_row.assign(nr, {});
  pp.rows_of_dep.assign(P.dep.size(), {});
  pp.rows_of_indep.assign(P.indep.size(), {});
  // One pass over the rows fills each list and its transpose (rows in increasing order).
  for (size_t r = 0; r < nr; ++r) {
    const Eigen::Index row = P.rows[r];
    for (size_t k = 0; k < P.dep.size(); ++k)
      if (usesEntry(d, row, P.dep[k])) {
        pp.dep_of_row[r].push_back(static_cast<int>(k));
        pp.rows_of_dep[k].push_back(static_cast<int>(r));
      }
    for (size_t c = 0; c < P.indep.size(); ++c)
      if (usesEntry(d, row, P.indep[c])) {
        pp.indep_of_row[r].push_back(P.indep[c]);
        pp.rows_of_indep[c].push_back(static_cast<int>(r));
      }
    for (int k : P.driven)
      if (usesEntry(d, row, k)) pp.driven_of_row[r].push_back(k);
  }
  pp.built = true;
  return pp;
}

// s += Σ_k Φ_z(row, k) x(k) over the coordinates `cols` (a list of partitionPattern(): the
// entries of `row` that are not structural zeros, in the partition's order).
template <class S, class X>
void addRowTimes(const Data<S>& d, Eigen::Index row, const std::vector<int>& cols, const X& x, S& s) {
  for (int k : cols) s += d.phi_z(row, k) * x(k);
}

template <class S>
void evaluateConstraints(Data<S>& d, bool jacobian) {
  const Model& m = *d.model;
  if (jacobian) {
    // Only the entries addJacobianRow writes (the structural zeros stay zero from the
    // construction on): for AD scalars the whole matrix is 20 doubles per entry, and in double
    // the coach's used entries are a fraction of its 21 × 37.
    for (size_t i = 0; i < m.rows.size(); ++i)
      for (int k : d.row_used_cols[i]) d.phi_z(static_cast<Eigen::Index>(i), k) = S(0);
  }
  for (size_t i = 0; i < m.rows.size(); ++i) {
    const ConstraintRow& cr = m.rows[i];
    const Eigen::Index r = static_cast<Eigen::Index>(i);
    Vec6<S> ja, jb, jc;
    switch (cr.kind) {
      case ConstraintRow::Kind::PointAlong: {
        // Φ = (P_b - P_a) · n_c;  Φ̇ = (v_b - v_a)·n + d·(ω_c × n).
        const Vec3<S> Pa = rowPoint(d, i, false);
        const Vec3<S> Pb = rowPoint(d, i, true);
        const Vec3<S> n = worldVector(d, cr.c, cr.u);
        const Vec3<S> dv = Pb - Pa;
        d.phi(r) = dv.dot(n);
        if (!jacobian) break;
        ja = stack<S>(-n, -Pa.cross(n));
        jb = stack<S>(n, Pb.cross(n));
        jc = stack<S>(Vec3<S>::Zero(), n.cross(dv));
        addJacobianRow(d, r, cr.a, ja);
        addJacobianRow(d, r, cr.b, jb);
        addJacobianRow(d, r, cr.c, jc);
        break;
      }
      case ConstraintRow::Kind::Dot: {
        // Φ = u_a · v_b - value;  Φ̇ = ω_a·(u × v) + ω_b·(v × u).
        const Vec3<S> u = worldVector(d, cr.a, cr.u);
        const Vec3<S> v = worldVector(d, cr.b, cr.v);
        d.phi(r) = u.dot(v) - S(cr.value);
        if (!jacobian) break;
        ja = stack<S>(Vec3<S>::Zero(), u.cross(v));
        jb = stack<S>(Vec3<S>::Zero(), v.cross(u));
        addJacobianRow(d, r, cr.a, ja);
        addJacobianRow(d, r, cr.b, jb);
        break;
      }
      case ConstraintRow::Kind::Distance: {
        // Φ = ½(|P_b - P_a|² - L²);  Φ̇ = d · (v_b - v_a).
        const Vec3<S> Pa = rowPoint(d, i, false);
        const Vec3<S> Pb = rowPoint(d, i, true);
        const Vec3<S> dv = Pb - Pa;
        const S& L = d.row_length[i];
        d.phi(r) = S(0.5) * (dv.dot(dv) - L * L);
        if (!jacobian) break;
        ja = stack<S>(-dv, -Pa.cross(dv));
        jb = stack<S>(dv, Pb.cross(dv));
        addJacobianRow(d, r, cr.a, ja);
        addJacobianRow(d, r, cr.b, jb);
        break;
      }
    }
  }
}

template <class S>
void setDriven(Data<S>& d, double t) {
  const Model& m = *d.model;
  for (int k : d.part.driven) {
    const Driver& dr = m.drivers[static_cast<size_t>(m.driven[static_cast<size_t>(k)])];
    if (dr.follower && dr.state >= 0) {
      // Closed loop (Model::PathFollower): the actuator's states, its acceleration from the
      // preview command; the bodywork pose from its free joint's coordinates (independent,
      // already set).
      using std::cos;
      using std::sin;
      const PathFollower& f = *dr.follower;
      const Eigen::Index s = dr.state;
      const S delta = d.xc(s), rate = d.xc(s + 1), psi = d.z(f.cyaw);
      const S c = cos(psi), sn = sin(psi);
      const double arm = f.eye_x - f.joint_point.x();
      // The path's lateral offset across the heading at `ahead` metres ahead of the driver's point.
      auto offset = [&](double ahead) {
        const S px = S(d.z(f.cx) + f.joint_point.x() + c * (arm + ahead));
        const S py = S(d.z(f.cy) + f.joint_point.y() + sn * (arm + ahead));
        return S(c * (laneOffset(f.path, px).y - py));
      };
      S cmd = S(f.gain * offset(f.preview));
      if (f.near_gain != 0.0) cmd = S(cmd + f.near_gain * offset(f.near_preview));
      const S acc = S(f.wn * f.wn * (cmd - delta) - 2.0 * f.zeta * f.wn * rate);
      d.z(k) = delta;
      d.zd(k) = rate;
      d.zdd(k) = acc;
      d.xc_dot(s) = rate;
      d.xc_dot(s + 1) = acc;
      continue;
    }
    const TimeValue<S> v = evaluate<S>(dr.f, t, [&](const Real& r) { return d.val(r); });
    d.z(k) = v.f;
    d.zd(k) = v.df;
    d.zdd(k) = v.ddf;
  }
}

// All directions of a forward AD scalar as one Eigen column: the fixed-width types' own
// vector (a reference), a copy for ADOL-C's traceless type.
template <class S>
decltype(auto) tangentOf(const S& x) {
  if constexpr (ForwardAD<S>::fixed_width) {
    return (x.derivatives());
  } else {
    VecX<double> t(ForwardAD<S>::directions());
    for (Eigen::Index j = 0; j < t.size(); ++j) t(j) = derivative(x, static_cast<int>(j));
    return t;
  }
}

// An AD scalar of value v and directions t (a column of ForwardAD<S>::directions()).
template <class S, class T>
S withTangent(double v, const T& t) {
  if constexpr (ForwardAD<S>::fixed_width) {
    return S(v, t);
  } else {
    S x = v;
    for (Eigen::Index j = 0; j < t.size(); ++j) setDerivative(x, static_cast<int>(j), t(j));
    return x;
  }
}

// x = Φ_d⁻¹ b (or Φ_d⁻ᵀ b). With a double factorization of Φ_d's values (d.lu_value, forward
// AD), values and derivatives are solved in double: dx = A⁻¹ (db - dA x), dA from d.phi_z, on
// whole tangent columns, every direction in one solve with as many right-hand sides.
template <class S>
VecX<S> depSolve(const Data<S>& d, const VecX<S>& b, bool transposed = false) {
  if constexpr (ForwardAD<S>::is) {
    if (d.lu_value) {
      const auto& rows = d.part.rows;
      const auto& dep = d.part.dep;
      const Eigen::Index nr = b.size();
      const int nd = ForwardAD<S>::directions();
      VecX<double> bv(nr);
      for (Eigen::Index i = 0; i < nr; ++i) bv(i) = value(b(i));
      const VecX<double> xv = transposed ? VecX<double>(d.lu_value->solveTransposed(bv)) : VecX<double>(d.lu_value->solve(bv));
      // r_i = db_i - Σ_k x_k dA_ik (x passive), structural zeros left out; r row-major, row i
      // direction by direction as a tangent is, for the solve along whole rows.
      using Tangent = std::decay_t<decltype(tangentOf(b(0)))>;
      const PartitionPattern& pp = partitionPattern(d);
      const auto& used = transposed ? pp.rows_of_dep : pp.dep_of_row;
      rowops::RowMatrix r(nr, nd);
      for (Eigen::Index i = 0; i < nr; ++i) {
        Tangent acc = Tangent::Zero(nd);
        for (int k : used[static_cast<size_t>(i)]) {
          const int row = rows[static_cast<size_t>(transposed ? k : i)];
          const int col = dep[static_cast<size_t>(transposed ? i : k)];
          acc += tangentOf(d.phi_z(row, col)) * xv(k);
        }
        r.row(i) = (tangentOf(b(i)) - acc).transpose();
      }
      d.lu_value->solveRowsInPlace(r.data(), nd, transposed);
      VecX<S> x(nr);
      for (Eigen::Index i = 0; i < nr; ++i) x(i) = withTangent<S>(xv(i), r.row(i).transpose());
      return x;
    }
  }
  if (transposed) return d.lu_dep.solveTransposed(b);
  return d.lu_dep.solve(b);
}

template <class S>
VecX<double> constraintRoundingScales(const Data<S>& d) {
  const Model& m = *d.model;
  VecX<double> sigma(static_cast<Eigen::Index>(m.rows.size()));
  auto mag = [](const Vec3<S>& v) {
    return std::sqrt(value(v(0)) * value(v(0)) + value(v(1)) * value(v(1)) + value(v(2)) * value(v(2)));
  };
  for (size_t i = 0; i < m.rows.size(); ++i) {
    const ConstraintRow& cr = m.rows[i];
    double s = 1.0;
    switch (cr.kind) {
      case ConstraintRow::Kind::PointAlong: {
        // (P_b - P_a)·n: the rounding of both ground points and of their difference.
        const Vec3<S> Pa = rowPoint(d, i, false), Pb = rowPoint(d, i, true);
        s = mag(Pa) + mag(Pb) + mag(Vec3<S>(Pb - Pa));
        break;
      }
      case ConstraintRow::Kind::Dot:
        s = 1.0;  // products of unit vectors
        break;
      case ConstraintRow::Kind::Distance: {
        // ½(|d|² - L²), d = P_b - P_a: |d| times the rounding of d, plus that of the squares.
        const Vec3<S> Pa = rowPoint(d, i, false), Pb = rowPoint(d, i, true);
        const double dl = mag(Vec3<S>(Pb - Pa)), L = value(d.row_length[i]);
        s = dl * (mag(Pa) + mag(Pb)) + dl * dl + L * L;
        break;
      }
    }
    sigma(static_cast<Eigen::Index>(i)) = std::max(s, 1e-300);
  }
  return sigma;
}

template <class S>
double positionResidualScale(const Data<S>& d) {
  const VecX<double> sigma = constraintRoundingScales(d);
  double worst = 0;
  for (int r : d.part.rows) worst = std::max(worst, sigma(static_cast<Eigen::Index>(r)));
  return worst * std::numeric_limits<double>::epsilon();
}

template <class S>
bool positionStalledAtRounding(const Data<S>& d, double err, double err_prev, double step_prev,
                               const SolverOptions& o) {
  // Newton has stopped making progress: the last correction removed less than half of the
  // residual, or it was at the rounding level of the coordinates themselves.
  double zmax = 1.0;
  for (int k : d.part.dep) zmax = std::max(zmax, std::abs(value(d.z(k))));
  const double eps = std::numeric_limits<double>::epsilon();
  const bool no_progress = err > 0.5 * err_prev || step_prev <= o.position_rounding * eps * zmax;
  if (!no_progress) return false;
  // ... and every independent row is at its rounding level.
  const VecX<double> sigma = constraintRoundingScales(d);
  for (int r : d.part.rows)
    if (std::abs(value(d.phi(static_cast<Eigen::Index>(r)))) > o.position_rounding * eps * sigma(static_cast<Eigen::Index>(r)))
      return false;
  return true;
}

template <class S>
void solvePosition(Data<S>& d, double t, const SolverOptions& o) {
  d.t = t;
  setDriven(d, t);
  const auto& rows = d.part.rows;
  const auto& dep = d.part.dep;
  const Eigen::Index nr = static_cast<Eigen::Index>(rows.size());
  if (nr == 0) {
    positionKinematics(d);
    return;
  }
  constexpr bool plain = std::is_same_v<S, double>;
  MatX<S> Jd(plain ? 0 : nr, plain ? 0 : nr);  // AD scalars: the dependent block, copied
  VecX<S> res(nr);
  // Newton–Raphson on the dependent coordinates. For AD scalars, o.ad_corrections more
  // corrections (default 1) are taken in S once the values have converged: whatever derivatives the starting point carried, that
  // step sets dz_d = -Φ_d⁻¹ (Φ_i dz_i + Φ_b) at the converged configuration (the implicit
  // function theorem), with an error proportional to the closure residual only. The constraint
  // Jacobian and its factorization are then re-evaluated so the velocity stage differentiates
  // the Jacobian of the final configuration.
  int corrections_left = -1;  // AD scalars: corrections still to take after convergence
  if constexpr (ForwardAD<S>::is) {
    // Explicit parameter dependence of Φ: a distance length or a hardpoint (of a row or of a
    // tree node) that carries derivatives of the differentiated parameters (Data::geometry_live).
    const bool param_free = !d.geometry_live;
    if (d.lu_value && d.phi_z_value && param_free) {
      // Converged values from the double evaluation; derivatives by the implicit function
      // theorem with the double Jacobian (Φ has no explicit parameter dependence here).
      // r = Φ_(i,k) dz_(i,k) over every direction: the independent and driven columns of the
      // dependent rows times those coordinates' tangents, one dense product.
      const MatX<double>& J = *d.phi_z_value;
      const int nd = ForwardAD<S>::directions();
      const std::vector<int>& ind = d.part.indep;
      const std::vector<int>& drv = d.part.driven;
      const Eigen::Index nk = static_cast<Eigen::Index>(ind.size() + drv.size());
      MatX<double> Jk(nr, nk), dzk(nk, nd);
      for (Eigen::Index c = 0; c < nk; ++c) {
        const size_t cc = static_cast<size_t>(c);
        const int k = cc < ind.size() ? ind[cc] : drv[cc - ind.size()];
        for (Eigen::Index i = 0; i < nr; ++i) Jk(i, c) = J(rows[static_cast<size_t>(i)], k);
        for (int j = 0; j < nd; ++j) dzk(c, j) = derivative(d.z(k), j);
      }
      // (The product into a column-major matrix, as before: Eigen's product kernel, and so its
      // rounding, depend on the destination's layout.)
      const MatX<double> dzc = Jk * dzk;
      rowops::RowMatrix dz = dzc;
      d.lu_value->solveRowsInPlace(dz.data(), nd);
      for (int j = 0; j < nd; ++j)
        for (Eigen::Index i = 0; i < nr; ++i) setDerivative(d.z(dep[static_cast<size_t>(i)]), j, -dz(i, j));
      positionKinematics(d);
      evaluateConstraints(d, true);
      d.newton_iterations = 0;
      return;
    }
    if (d.lu_value) {
      // The dependent values are converged already (the double evaluation at this state):
      // one correction with the double factorization gives dz_d = -Φ_d⁻¹ (Φ_i dz_i + Φ_b).
      positionKinematics(d);
      evaluateConstraints(d, true);
      for (Eigen::Index i = 0; i < nr; ++i) res(i) = d.phi(rows[static_cast<size_t>(i)]);
      const VecX<S> dz = depSolve(d, res);
      for (Eigen::Index j = 0; j < nr; ++j) d.z(dep[static_cast<size_t>(j)]) -= dz(j);
      positionKinematics(d);
      evaluateConstraints(d, true);
      d.newton_iterations = 1;
      return;
    }
  }
  // Stopping test (docs/formulation.md, "Solvers and their stopping tests"): ‖Φ‖∞ ≤ position_tol,
  // or — when that absolute level is below what rounding permits at this configuration (bodies
  // far from the origin, large coordinates) — every row at its rounding level and Newton no
  // longer making progress.
  double err_prev = std::numeric_limits<double>::infinity(), step_prev = err_prev;
  // A start that meets the tolerance without a correction (an excellent predictor) must meet
  // it by a margin: the residual left is noise in every later stage, and a corrected solution
  // (quadratic convergence) is typically that far below the tolerance. Without the margin the
  // coach's difference-quotient Jacobians saw 1e-12-level noise and its run took 4 % more steps.
  const double first_tol = 1e-2 * o.position_tol;
  // (The constraints need the node frames only: the bodies' frames follow once, at the solution.)
  for (int it = 0;; ++it) {
    nodeFrames(d);
    evaluateConstraints(d, true);
    double err = 0;
    for (Eigen::Index i = 0; i < nr; ++i) {
      res(i) = d.phi(rows[static_cast<size_t>(i)]);
      err = std::max(err, std::abs(value(res(i))));
    }
    if constexpr (plain) {
      d.lu_dep.computeFrom(nr, [&](Eigen::Index i, Eigen::Index j) -> const double& {
        return d.phi_z(rows[static_cast<size_t>(i)], dep[static_cast<size_t>(j)]);
      });
    } else {
      for (Eigen::Index i = 0; i < nr; ++i)
        for (Eigen::Index j = 0; j < nr; ++j) Jd(i, j) = d.phi_z(rows[static_cast<size_t>(i)], dep[static_cast<size_t>(j)]);
      d.lu_dep.compute(Jd);
    }
    d.newton_iterations = it;
    if (corrections_left == 0) {
      bodyFrames(d);
      break;
    }
    if (corrections_left > 0) {
      --corrections_left;
    } else if (err <= (it == 0 ? first_tol : o.position_tol) ||
               (it > 0 && positionStalledAtRounding(d, err, err_prev, step_prev, o))) {
      if (plain) {
        bodyFrames(d);
        break;
      }
      corrections_left = std::max(0, o.ad_corrections - 1);
    }
    if (!std::isfinite(err) || it >= o.position_max_iter)
      throw NumericalError(t, "position problem did not converge: closure residual " +
                                  formatNumber(err) + " (rounding level " +
                                  formatNumber(o.position_rounding * positionResidualScale(d)) +
                                  ") after " + std::to_string(it) +
                                  " Newton iterations (configuration near a lock-up or a branch "
                                  "point of the mechanism)");
    d.lu_dep.solveInPlace(res);  // the correction, in place of the residual
    const VecX<S>& dz = res;
    double step = 0;
    for (Eigen::Index j = 0; j < nr; ++j) {
      d.z(dep[static_cast<size_t>(j)]) -= dz(j);
      step = std::max(step, std::abs(value(dz(j))));
    }
    err_prev = err;
    step_prev = step;
  }
}

// ---------------------------------------------------------------------------------------------
// Velocity stage
// ---------------------------------------------------------------------------------------------
template <class S>
void solveVelocity(Data<S>& d) {
  const auto& rows = d.part.rows;
  const auto& dep = d.part.dep;
  const Eigen::Index nr = static_cast<Eigen::Index>(rows.size());
  if (nr > 0) {
    // Φ_d ż_d = -(Φ_i ż_i + Φ_k ż_k): everything but the dependent columns on the right.
    const PartitionPattern& pp = partitionPattern(d);
    VecX<S> rhs = VecX<S>::Zero(nr);
    for (Eigen::Index i = 0; i < nr; ++i) {
      S s = S(0);
      addRowTimes(d, rows[static_cast<size_t>(i)], pp.indep_of_row[static_cast<size_t>(i)], d.zd, s);
      addRowTimes(d, rows[static_cast<size_t>(i)], pp.driven_of_row[static_cast<size_t>(i)], d.zd, s);
      rhs(i) = -s;
    }
    const VecX<S> zdd = depSolve(d, rhs);
    for (Eigen::Index j = 0; j < nr; ++j) d.zd(dep[static_cast<size_t>(j)]) = zdd(j);
  }
  bodyVelocities(d);
}

template <class S>
void bodyVelocities(Data<S>& d) {
  const Model& m = *d.model;
  // First velocity transformation, base to tip: Z_k = Z_parent + b_k ż_k.
  for (size_t k = 0; k < m.nodes.size(); ++k) {
    const int pa = m.nodes[k].parent;
    const Vec6<S> Zp = pa < 0 ? Vec6<S>::Zero() : d.Z[static_cast<size_t>(pa)];
    d.Z[k] = Zp + d.b[k] * d.zd(static_cast<Eigen::Index>(k));
  }
}

template <class S>
void biasAccelerations(Data<S>& d) {
  const Model& m = *d.model;
  // Node accelerations with z̈ = 0: A0_k = A0_parent + (Z_parent ×m b_k) ż_k.
  for (size_t k = 0; k < m.nodes.size(); ++k) {
    const int pa = m.nodes[k].parent;
    if (pa < 0) {
      d.A0[k].setZero();
    } else {
      const size_t ps = static_cast<size_t>(pa);
      d.A0[k] = d.A0[ps] + crossMotion(d.Z[ps], d.b[k]) * d.zd(static_cast<Eigen::Index>(k));
    }
  }
  // Φ̈ at z̈ = 0 for every constraint row.
  auto vec_state = [&](int n, const Vec3<double>& u_ref, Vec3<S>& u, Vec3<S>& ud, Vec3<S>& udd) {
    u = worldVector(d, n, u_ref);
    if (n < 0) {
      ud.setZero();
      udd.setZero();
      return;
    }
    const Vec3<S> w = d.Z[static_cast<size_t>(n)].template tail<3>();
    const Vec3<S> al = d.A0[static_cast<size_t>(n)].template tail<3>();
    ud = w.cross(u);
    udd = al.cross(u) + w.cross(ud);
  };
  auto point_state = [&](size_t row, bool second, Vec3<S>& P, Vec3<S>& v, Vec3<S>& a) {
    const int n = second ? m.rows[row].b : m.rows[row].a;
    P = rowPoint(d, row, second);
    if (n < 0) {
      v.setZero();
      a.setZero();
      return;
    }
    const Vec6<S>& Z = d.Z[static_cast<size_t>(n)];
    const Vec6<S>& A = d.A0[static_cast<size_t>(n)];
    const Vec3<S> w = Z.template tail<3>();
    v = Z.template head<3>() + w.cross(P);
    a = A.template head<3>() + A.template tail<3>().cross(P) + w.cross(v);
  };
  for (size_t i = 0; i < m.rows.size(); ++i) {
    const ConstraintRow& cr = m.rows[i];
    const Eigen::Index r = static_cast<Eigen::Index>(i);
    Vec3<S> Pa, va, aa, Pb, vb, ab, n, nd, ndd, u, ud, udd, v, vd, vdd;
    switch (cr.kind) {
      case ConstraintRow::Kind::PointAlong:
        point_state(i, false, Pa, va, aa);
        point_state(i, true, Pb, vb, ab);
        vec_state(cr.c, cr.u, n, nd, ndd);
        d.phi_bias(r) = (ab - aa).dot(n) + S(2) * (vb - va).dot(nd) + (Pb - Pa).dot(ndd);
        break;
      case ConstraintRow::Kind::Dot:
        vec_state(cr.a, cr.u, u, ud, udd);
        vec_state(cr.b, cr.v, v, vd, vdd);
        d.phi_bias(r) = udd.dot(v) + S(2) * ud.dot(vd) + u.dot(vdd);
        break;
      case ConstraintRow::Kind::Distance:
        point_state(i, false, Pa, va, aa);
        point_state(i, true, Pb, vb, ab);
        d.phi_bias(r) = (vb - va).dot(vb - va) + (Pb - Pa).dot(ab - aa);
        break;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Dynamics stage
// ---------------------------------------------------------------------------------------------
// Inertia of a body in the ground-origin representation, for Z = [ṡ; ω]:
//   M = [ m I, -m c̃ ; m c̃, J_G - m c̃ c̃ ].
template <class S>
Mat6<S> bodyInertia(const S& mass, const Vec3<S>& c, const Mat3<S>& JG) {
  const Mat3<S> cx = skew(c);
  Mat6<S> M;
  M.template topLeftCorner<3, 3>() = mass * Mat3<S>::Identity();
  M.template topRightCorner<3, 3>() = -mass * cx;
  M.template bottomLeftCorner<3, 3>() = mass * cx;
  M.template bottomRightCorner<3, 3>() = JG - mass * cx * cx;
  return M;
}

// M A for the body inertia above without forming M: with A = [a; α] (acceleration of the point
// at the ground origin, angular acceleration), f = m (a + α × c) and M A = [f; c × f + J_G α].
template <class S>
Vec6<S> bodyInertiaTimes(const S& mass, const Vec3<S>& c, const Mat3<S>& JG, const Vec6<S>& A) {
  const Vec3<S> al = A.template tail<3>();
  const Vec3<S> f = mass * (A.template head<3>() + al.cross(c));
  return stack<S>(f, c.cross(f) + JG * al);
}

// Velocity terms of body i about the ground origin, h = [m ω×v_G; c × (m ω×v_G) + ω × J_G ω]
// (the inertia forces at zero acceleration besides M A0).
template <class S>
Vec6<S> velocityTerms(const Data<S>& d, size_t i) {
  const size_t k = static_cast<size_t>(d.model->bodies[i].node);
  const Vec3<S> w = d.Z[k].template tail<3>();
  const Vec3<S> vG = d.Z[k].template head<3>() + w.cross(d.c[i]);
  const Vec3<S> fi = d.mass[i] * w.cross(vG);
  return stack<S>(fi, d.c[i].cross(fi) + w.cross(d.J[i] * w));
}

// Composite inertias tip to base and the tree mass matrix M_ij = b_iᵀ M̄_j b_j for i on the
// path of j (positions only).
template <class S>
void compositeMass(Data<S>& d) {
  const Model& m = *d.model;
  const size_t n = m.nodes.size();
  for (size_t k = 0; k < n; ++k) {
    auto& ci = d.Mbar[k];
    ci.m = S(0);
    ci.h.setZero();
    ci.I.setZero();
  }
  for (size_t i = 0; i < m.bodies.size(); ++i) {
    const int nd = m.bodies[i].node;
    if (nd < 0) continue;
    // The body's inertia in the ten-number form (bodyInertia's 6 × 6 matrix).
    auto& ci = d.Mbar[static_cast<size_t>(nd)];
    const S& mass = d.mass[i];
    const Vec3<S>& c = d.c[i];
    const Vec3<S> h = mass * c;
    const S hc = h.dot(c);
    ci.m += mass;
    ci.h += h;
    Mat3<S> Io = d.J[i];
    for (int r = 0; r < 3; ++r) {
      Io(r, r) += hc;
      for (int q = 0; q < 3; ++q) Io(r, q) -= h(r) * c(q);
    }
    ci.I += Io;
  }
  for (size_t kk = n; kk-- > 0;) {
    const int pa = m.nodes[kk].parent;
    if (pa < 0) continue;
    auto& to = d.Mbar[static_cast<size_t>(pa)];
    const auto& from = d.Mbar[kk];
    to.m += from.m;
    to.h += from.h;
    to.I += from.I;
  }
  for (size_t j = 0; j < n; ++j) {
    // w = M̄_j b_j = [m b_v - h × b_ω; h × b_v + I_O b_ω].
    const auto& ci = d.Mbar[j];
    const Vec3<S> bv = d.b[j].template head<3>(), bw = d.b[j].template tail<3>();
    const Vec6<S> w = stack<S>(ci.m * bv - ci.h.cross(bw), ci.h.cross(bv) + ci.I * bw);
    for (int i : m.nodes[j].path) {
      const S mij = d.b[static_cast<size_t>(i)].dot(w);
      d.Mz(i, static_cast<Eigen::Index>(j)) = mij;
      d.Mz(static_cast<Eigen::Index>(j), i) = mij;
    }
  }
}

// Effective forces per node, tip to base: a body's is F - h - M A0, h = [m ω×v_G;
// c × (m ω×v_G) + ω × J_G ω] its velocity terms; Q_k = b_kᵀ F̄_k + Qjoint_k.
template <class S>
void compositeForces(Data<S>& d) {
  const Model& m = *d.model;
  const size_t n = m.nodes.size();
  for (size_t k = 0; k < n; ++k) d.Fbar[k].setZero();
  for (size_t i = 0; i < m.bodies.size(); ++i) {
    const int nd = m.bodies[i].node;
    if (nd < 0) continue;
    const size_t k = static_cast<size_t>(nd);
    d.Fbar[k] += d.F[i] - velocityTerms(d, i) - bodyInertiaTimes(d.mass[i], d.c[i], d.J[i], d.A0[k]);
  }
  for (size_t kk = n; kk-- > 0;) {
    const int pa = m.nodes[kk].parent;
    if (pa >= 0) d.Fbar[static_cast<size_t>(pa)] += d.Fbar[kk];
  }
  for (size_t j = 0; j < n; ++j)
    d.Qz(static_cast<Eigen::Index>(j)) = d.b[j].dot(d.Fbar[j]) + d.Qjoint(static_cast<Eigen::Index>(j));
}

template <class S>
void treeDynamics(Data<S>& d) {
  compositeMass(d);
  compositeForces(d);
}

template <class S>
void massStage(Data<S>& d) {
  const Model& m = *d.model;
  const size_t n = m.nodes.size();
  compositeMass(d);
  // Second velocity transformation z' = R z'_i + k, built as Rᵀ: unit columns for the
  // independent coordinates, the dependent ones from Φ_d R_d = -Φ_i (k: forceStage). Φ_d is
  // solved block by block (BlockLU: one block per set of loops that share no dependent
  // coordinate), each block for the independent coordinates its equations involve only: the
  // other columns of its R_d rows are zero. The pattern (rt_rows) then drives the products
  // below, so their cost follows the nonzeros of R.
  const auto& P = d.part;
  const Eigen::Index nz = static_cast<Eigen::Index>(n);
  const Eigen::Index ni = static_cast<Eigen::Index>(P.indep.size());
  const Eigen::Index nr = static_cast<Eigen::Index>(P.rows.size());
  d.RtT.setZero(ni, nz);
  d.rt_rows.resize(n);
  for (auto& r : d.rt_rows) r.clear();
  for (Eigen::Index c = 0; c < ni; ++c) {
    const int k = P.indep[static_cast<size_t>(c)];
    d.RtT(c, k) = S(1);
    d.rt_rows[static_cast<size_t>(k)].push_back(static_cast<int>(c));
  }
  if (nr > 0) {
    const auto& lu = d.lu_dep;
    for (int bk = 0; bk < lu.blocks(); ++bk) {
      const auto& brows = lu.blockRows(bk);  // positions in P.rows
      const auto& bcols = lu.blockCols(bk);  // positions in P.dep
      const Eigen::Index mb = static_cast<Eigen::Index>(brows.size());
      auto& cols = d.block_cols;
      cols.clear();
      // Double: the nonzero entries; AD scalars: every entry that is not a structural zero (an
      // entry whose value is zero may carry a derivative).
      for (Eigen::Index c = 0; c < ni; ++c) {
        bool used = false;
        for (Eigen::Index r = 0; !used && r < mb; ++r) {
          const Eigen::Index row = P.rows[static_cast<size_t>(brows[static_cast<size_t>(r)])];
          const int k = P.indep[static_cast<size_t>(c)];
          used = std::is_same_v<S, double> ? value(d.phi_z(row, k)) != 0.0 : usesEntry(d, row, k);
        }
        if (used) cols.push_back(static_cast<int>(c));
      }
      const Eigen::Index nc = static_cast<Eigen::Index>(cols.size());
      for (Eigen::Index q = 0; q < mb; ++q)
        d.rt_rows[static_cast<size_t>(P.dep[static_cast<size_t>(bcols[static_cast<size_t>(q)])])] = cols;
      if (nc == 0) continue;
      d.dep_rhs.resize(mb, nc);
      for (Eigen::Index r = 0; r < mb; ++r) {
        const Eigen::Index row = P.rows[static_cast<size_t>(brows[static_cast<size_t>(r)])];
        for (Eigen::Index c = 0; c < nc; ++c) d.dep_rhs(r, c) = -d.phi_z(row, P.indep[static_cast<size_t>(cols[static_cast<size_t>(c)])]);
      }
      lu.solveBlockInPlace(bk, d.dep_rhs);
      for (Eigen::Index q = 0; q < mb; ++q) {
        const Eigen::Index k = P.dep[static_cast<size_t>(bcols[static_cast<size_t>(q)])];
        for (Eigen::Index c = 0; c < nc; ++c) d.RtT(cols[static_cast<size_t>(c)], k) = d.dep_rhs(q, c);
      }
    }
  }
  // Maggi's matrix Rᵀ M R. Rᵀ M uses the tree sparsity of M (M_ij ≠ 0 only when one of i, j
  // is on the other's path) and the pattern of Rᵀ.
  d.MRT.setZero(ni, nz);
  for (size_t j = 0; j < n; ++j) {
    const Eigen::Index jj = static_cast<Eigen::Index>(j);
    const auto& rows_j = d.rt_rows[j];
    for (int i : m.nodes[j].path) {
      const S& mij = d.Mz(i, jj);
      for (int c : d.rt_rows[static_cast<size_t>(i)]) d.MRT(c, jj) += mij * d.RtT(c, i);
      if (i != static_cast<int>(j))
        for (int c : rows_j) d.MRT(c, i) += mij * d.RtT(c, jj);
    }
  }
  // M̂ = (Rᵀ M) R over the pattern of Rᵀ. (In double as plain loops over contiguous columns:
  // Eigen's expressions on dynamic-size columns of 16 cost several times the arithmetic here;
  // the lower triangle, then its mirror.)
  d.Mhat.setZero(ni, ni);
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Index kk = static_cast<Eigen::Index>(k);
    for (int c : d.rt_rows[k]) {
      if constexpr (std::is_same_v<S, double>) {
        const double r = d.RtT(c, kk);
        const double* src = d.MRT.col(kk).data();
        double* dst = d.Mhat.col(c).data();
        for (Eigen::Index i = c; i < ni; ++i) dst[i] += r * src[i];
      } else {
        d.Mhat.col(c) += d.RtT(c, kk) * d.MRT.col(kk);
      }
    }
  }
  if constexpr (std::is_same_v<S, double>)
    for (Eigen::Index c = 1; c < ni; ++c)
      for (Eigen::Index i = 0; i < c; ++i) d.Mhat(i, c) = d.Mhat(c, i);
  d.llt.compute(d.Mhat);
  if (d.llt.info() != Eigen::Success)
    throw NumericalError(d.t, "reduced mass matrix RᵀMR is not positive definite (a body "
                              "without mass on an independent coordinate, or a singular "
                              "coordinate partition)");
}

template <class S>
void forceStage(Data<S>& d) {
  const size_t n = d.model->nodes.size();
  compositeForces(d);
  // k of z' = R z'_i + k: the driven accelerations and, for the dependent coordinates,
  // Φ_d k_d = -(Φ̈_bias + Φ_k z̈_k) (BlockLU::solve goes block by block).
  const auto& P = d.part;
  const Eigen::Index ni = static_cast<Eigen::Index>(P.indep.size());
  const Eigen::Index nr = static_cast<Eigen::Index>(P.rows.size());
  d.kvec.setZero();
  for (int k : P.driven) d.kvec(k) = d.zdd(k);
  if (nr > 0) {
    const PartitionPattern& pp = partitionPattern(d);
    VecX<S> rhs(nr);
    for (Eigen::Index r = 0; r < nr; ++r) {
      const Eigen::Index row = P.rows[static_cast<size_t>(r)];
      S s = d.phi_bias(row);
      addRowTimes(d, row, pp.driven_of_row[static_cast<size_t>(r)], d.zdd, s);
      rhs(r) = -s;
    }
    d.lu_dep.solveInPlace(rhs);
    for (Eigen::Index r = 0; r < nr; ++r) d.kvec(P.dep[static_cast<size_t>(r)]) = rhs(r);
  }
  // Maggi's equations: Rᵀ M R z̈_i = Rᵀ (Q - M k).
  d.Qhat.setZero(ni);
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Index kk = static_cast<Eigen::Index>(k);
    for (int c : d.rt_rows[k]) d.Qhat(c) += d.RtT(c, kk) * d.Qz(kk);
    if constexpr (std::is_same_v<S, double>) {
      const double kv = d.kvec(kk);
      if (kv == 0.0) continue;
      const double* src = d.MRT.col(kk).data();
      double* dst = d.Qhat.data();
      for (Eigen::Index i = 0; i < ni; ++i) dst[i] -= kv * src[i];
    } else {
      d.Qhat -= d.MRT.col(kk) * d.kvec(kk);
    }
  }
  d.zdd_i = d.llt.solve(d.Qhat);
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Index kk = static_cast<Eigen::Index>(k);
    S a = d.kvec(kk);
    for (int c : d.rt_rows[k]) a += d.RtT(c, kk) * d.zdd_i(c);
    d.zdd(kk) = a;
  }
}

template <class S>
void solveDynamics(Data<S>& d) {
  massStage(d);
  forceStage(d);
}

template <class S>
void accelerationsFrom(Data<S>& d, const VecX<S>& zdd_i) {
  const auto& P = d.part;
  d.zdd_i = zdd_i;
  for (size_t c = 0; c < P.indep.size(); ++c) d.zdd(P.indep[c]) = zdd_i(static_cast<Eigen::Index>(c));
  const Eigen::Index nr = static_cast<Eigen::Index>(P.rows.size());
  if (nr == 0) return;
  const PartitionPattern& pp = partitionPattern(d);
  VecX<S> rhs(nr);
  for (Eigen::Index r = 0; r < nr; ++r) {
    const Eigen::Index row = P.rows[static_cast<size_t>(r)];
    S s = d.phi_bias(row);
    addRowTimes(d, row, pp.indep_of_row[static_cast<size_t>(r)], d.zdd, s);
    addRowTimes(d, row, pp.driven_of_row[static_cast<size_t>(r)], d.zdd, s);
    rhs(r) = -s;
  }
  const VecX<S> zdd_d = depSolve(d, rhs);
  for (Eigen::Index r = 0; r < nr; ++r) d.zdd(P.dep[static_cast<size_t>(r)]) = zdd_d(r);
}

template <class S>
VecX<S> maggiResidual(Data<S>& d) {
  const Model& m = *d.model;
  const size_t n = m.nodes.size();
  // Per body: Mb (A0 + Σ_path b_j z̈_j) + h - F, accumulated tip to base; then
  // (M z̈ - Q)_k = b_kᵀ Ē_k - Qjoint_k.
  for (size_t k = 0; k < n; ++k) d.Fbar[k].setZero();
  std::vector<Vec6<S>> A(n);
  for (size_t k = 0; k < n; ++k) {
    const int pa = m.nodes[k].parent;
    A[k] = d.A0[k] + d.b[k] * d.zdd(static_cast<Eigen::Index>(k));
    if (pa >= 0) A[k] += A[static_cast<size_t>(pa)] - d.A0[static_cast<size_t>(pa)];
  }
  for (size_t i = 0; i < m.bodies.size(); ++i) {
    const int nd = m.bodies[i].node;
    if (nd < 0) continue;
    const size_t k = static_cast<size_t>(nd);
    d.Fbar[k] += bodyInertiaTimes(d.mass[i], d.c[i], d.J[i], A[k]) + velocityTerms(d, i) - d.F[i];
  }
  for (size_t kk = n; kk-- > 0;) {
    const int pa = m.nodes[kk].parent;
    if (pa >= 0) d.Fbar[static_cast<size_t>(pa)] += d.Fbar[kk];
  }
  VecX<S> res(static_cast<Eigen::Index>(n));
  for (size_t k = 0; k < n; ++k)
    res(static_cast<Eigen::Index>(k)) = d.b[k].dot(d.Fbar[k]) - d.Qjoint(static_cast<Eigen::Index>(k));
  const auto& P = d.part;
  const Eigen::Index ni = static_cast<Eigen::Index>(P.indep.size());
  const Eigen::Index nr = static_cast<Eigen::Index>(P.rows.size());
  VecX<S> G(ni);
  for (Eigen::Index c = 0; c < ni; ++c) G(c) = res(P.indep[static_cast<size_t>(c)]);
  if (nr > 0) {
    VecX<S> rd(nr);
    for (Eigen::Index r = 0; r < nr; ++r) rd(r) = res(P.dep[static_cast<size_t>(r)]);
    const VecX<S> lam = depSolve(d, rd, true);  // Φ_d⁻ᵀ v_d
    const PartitionPattern& pp = partitionPattern(d);
    for (Eigen::Index c = 0; c < ni; ++c) {
      S s = S(0);
      const int k = P.indep[static_cast<size_t>(c)];
      for (int r : pp.rows_of_indep[static_cast<size_t>(c)]) s += d.phi_z(P.rows[static_cast<size_t>(r)], k) * lam(r);
      G(c) -= s;
    }
  }
  return G;
}

template <class S>
void evaluateMotion(Data<S>& d, double t, const S* z_indep, const S* zd_indep,
                    const SolverOptions& o) {
  const auto& ind = d.part.indep;
  for (size_t i = 0; i < ind.size(); ++i) {
    d.z(ind[i]) = z_indep[i];
    d.zd(ind[i]) = zd_indep[i];
  }
  solvePosition(d, t, o);
  solveVelocity(d);
  biasAccelerations(d);
  computeForces(d);
  solveDynamics(d);
}

template <class S>
S kineticEnergy(const Data<S>& d) {
  S T = S(0);
  const Model& m = *d.model;
  for (size_t i = 0; i < m.bodies.size(); ++i) {
    const int n = m.bodies[i].node;
    if (n < 0) continue;
    const Vec6<S>& Z = d.Z[static_cast<size_t>(n)];
    T += S(0.5) * Z.dot(bodyInertia(d.mass[i], d.c[i], d.J[i]) * Z);
  }
  return T;
}

// Explicit instantiation of everything above for scalar S (semi_recursive.cpp,
// semi_recursive_forward.cpp).
#define CAMBER_INSTANTIATE_SEMI_RECURSIVE(S)                                                 \
  template struct Data<S>;                                                                 \
  template void resetParameters<S>(Data<S>&);                                              \
  template void resolveConstants<S>(Data<S>&);                                             \
  template void positionKinematics<S>(Data<S>&);                                           \
  template void nodeFrames<S>(Data<S>&);                                                   \
  template void bodyFrames<S>(Data<S>&);                                                   \
  template void evaluateConstraints<S>(Data<S>&, bool);                                    \
  template VecX<double> constraintRoundingScales<S>(const Data<S>&);                       \
  template const PartitionPattern& partitionPattern<S>(const Data<S>&);                    \
  template void solvePosition<S>(Data<S>&, double, const SolverOptions&);                  \
  template void solveVelocity<S>(Data<S>&);                                                \
  template void biasAccelerations<S>(Data<S>&);                                            \
  template void solveDynamics<S>(Data<S>&);                                                \
  template void massStage<S>(Data<S>&);                                                    \
  template void forceStage<S>(Data<S>&);                                                   \
  template void treeDynamics<S>(Data<S>&);                                                 \
  template void bodyVelocities<S>(Data<S>&);                                               \
  template void setDriven<S>(Data<S>&, double);                                            \
  template void accelerationsFrom<S>(Data<S>&, const VecX<S>&);                            \
  template VecX<S> maggiResidual<S>(Data<S>&);                                              \
  template void evaluateMotion<S>(Data<S>&, double, const S*, const S*, const SolverOptions&); \
  template S kineticEnergy<S>(const Data<S>&);                                             \
  template Mat6<S> bodyInertia<S>(const S&, const Vec3<S>&, const Mat3<S>&);               \
  template void computeForces<S>(Data<S>&);                                                \
  template ElementState<S> elementState<S>(const Data<S>&, size_t);                        \
  template S potentialEnergy<S>(const Data<S>&);


}  // namespace camber
