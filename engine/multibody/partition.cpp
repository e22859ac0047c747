#include "engine/multibody/partition.hpp"

#include <Eigen/LU>
#include <Eigen/QR>

#include "engine/core/errors.hpp"

namespace camber {

Partition choosePartition(const Model& m, const MatX<double>& phi_z, int rank, double threshold,
                          const std::vector<bool>* prefer_independent) {
  Partition P;
  std::vector<int> free_cols;
  for (int k = 0; k < m.nq(); ++k) {
    if (m.driven[static_cast<size_t>(k)] >= 0) P.driven.push_back(k);
    else free_cols.push_back(k);
  }
  const Eigen::Index nr = phi_z.rows(), nf = static_cast<Eigen::Index>(free_cols.size());
  if (nr == 0 || nf == 0) {
    P.indep = free_cols;
    return P;
  }
  MatX<double> A(nr, nf);
  for (Eigen::Index j = 0; j < nf; ++j) A.col(j) = phi_z.col(free_cols[static_cast<size_t>(j)]);
  Eigen::FullPivLU<MatX<double>> lu(A);
  lu.setThreshold(threshold);
  const int r = rank >= 0 ? rank : static_cast<int>(lu.rank());
  if (prefer_independent) {
    // Shrink preferred columns so that full pivoting picks them last (as dependent), keeping
    // the rank found on the unscaled matrix.
    for (Eigen::Index j = 0; j < nf; ++j)
      if ((*prefer_independent)[static_cast<size_t>(free_cols[static_cast<size_t>(j)])]) A.col(j) *= 1e-3;
    lu.compute(A);
  }
  // P A Q = L U: position i of P A holds row Pinv(i) of A; column j of A Q is column Q(j).
  const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic> Pinv = lu.permutationP().inverse();
  const auto& Q = lu.permutationQ().indices();
  std::vector<bool> is_dep(static_cast<size_t>(nf), false);
  for (int i = 0; i < r; ++i) {
    P.rows.push_back(Pinv.indices()(i));
    is_dep[static_cast<size_t>(Q(i))] = true;
  }
  for (Eigen::Index j = 0; j < nf; ++j) {
    const int col = free_cols[static_cast<size_t>(j)];
    (is_dep[static_cast<size_t>(j)] ? P.dep : P.indep).push_back(col);
  }
  // Keep dependent columns and rows in pivot order pairs sorted for cache-friendly access.
  std::sort(P.rows.begin(), P.rows.end());
  MatX<double> Jd(r, r);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < r; ++j) Jd(i, j) = phi_z(P.rows[static_cast<size_t>(i)], P.dep[static_cast<size_t>(j)]);
  BlockLU<double> dep_lu;  // as the dependent block will be factored (partitionQuality)
  if (r > 0) dep_lu.compute(Jd);
  P.rcond = r > 0 ? dep_lu.rcond() : 1.0;
  return P;
}

double partitionQuality(const Data<double>& d) {
  if (d.part.rows.empty()) return 1.0;
  return d.lu_dep.rcond();
}

PartitionInfo assemble(Data<double>& d, double t, const SolverOptions& o) {
  const Model& m = *d.model;
  // Initial coordinates and rates as given by the model file.
  std::vector<bool> rate_given(static_cast<size_t>(m.nq()), false);
  std::vector<bool> value_given(static_cast<size_t>(m.nq()), false);
  for (const Joint& j : m.joints) {
    for (size_t i = 0; i < j.coords.size(); ++i) {
      d.z(j.coords[i]) = d.val(j.initial[i]);
      d.zd(j.coords[i]) = d.val(j.initial_rate[i]);
      rate_given[static_cast<size_t>(j.coords[i])] = j.initial_rate[i].parametric() || j.initial_rate[i].value != 0.0;
      value_given[static_cast<size_t>(j.coords[i])] = j.initial[i].parametric() || j.initial[i].value != 0.0;
    }
  }
  PartitionInfo info;
  info.coordinates = m.nq();
  info.constraint_rows = m.ncons();
  // Partition at the initial guess, position problem, then re-partition at the solution.
  d.part = Partition{};
  for (int k = 0; k < m.nq(); ++k) {
    if (m.driven[static_cast<size_t>(k)] >= 0) d.part.driven.push_back(k);
  }
  info.driven = static_cast<int>(d.part.driven.size());
  positionKinematics(d);
  evaluateConstraints(d, true);
  d.part = choosePartition(m, d.phi_z, -1, 1e-9, &value_given);
  info.rank = static_cast<int>(d.part.rows.size());
  try {
    solvePosition(d, t, o);
  } catch (const NumericalError& e) {
    throw InputError(m.file, "/joints (initial coordinates)",
                     std::string("the kinematic loops cannot be closed at the initial "
                                 "configuration: ") + e.what());
  }
  // Redundant rows must be satisfied too, or the loop is not closable.
  double worst = 0;
  for (Eigen::Index i = 0; i < d.phi.size(); ++i) worst = std::max(worst, std::abs(d.phi(i)));
  if (worst > 1e-6)
    throw InputError(m.file, "/joints (initial coordinates)",
                     "the kinematic loops cannot be closed at the initial configuration: "
                     "closure residual " + formatNumber(worst) +
                     " in an equation the solver found redundant");
  d.part = choosePartition(m, d.phi_z, info.rank, 1e-9, &rate_given);
  solvePosition(d, t, o);
  // Initial rates: ż = R ż_i + k0, with ż_i fitting the rates the file gives (least squares on
  // the given ones; all given when none is).
  const Eigen::Index n = m.nq(), ni = static_cast<Eigen::Index>(d.part.indep.size());
  const VecX<double> given = d.zd;
  solveVelocity(d);  // sets driven rates; dependent from the independent values as given
  if (ni > 0 && !d.part.rows.empty()) {
    MatX<double> Rm = MatX<double>::Zero(n, ni);
    VecX<double> k0 = VecX<double>::Zero(n);
    const Eigen::Index nr = static_cast<Eigen::Index>(d.part.rows.size());
    MatX<double> rhs(nr, ni + 1);
    for (Eigen::Index r = 0; r < nr; ++r) {
      const Eigen::Index row = d.part.rows[static_cast<size_t>(r)];
      for (Eigen::Index c = 0; c < ni; ++c) rhs(r, c) = -d.phi_z(row, d.part.indep[static_cast<size_t>(c)]);
      double s = 0;
      for (int k : d.part.driven) s += d.phi_z(row, k) * d.zd(k);
      rhs(r, ni) = -s;
    }
    const MatX<double> sol = d.lu_dep.solve(rhs);
    for (Eigen::Index c = 0; c < ni; ++c) Rm(d.part.indep[static_cast<size_t>(c)], c) = 1.0;
    for (Eigen::Index r = 0; r < nr; ++r) {
      Rm.row(d.part.dep[static_cast<size_t>(r)]) = sol.row(r).head(ni);
      k0(d.part.dep[static_cast<size_t>(r)]) = sol(r, ni);
    }
    for (int k : d.part.driven) k0(k) = d.zd(k);
    std::vector<int> sel;
    for (int k = 0; k < n; ++k)
      if (rate_given[static_cast<size_t>(k)] && m.driven[static_cast<size_t>(k)] < 0) sel.push_back(k);
    if (!sel.empty()) {
      MatX<double> A(static_cast<Eigen::Index>(sel.size()), ni);
      VecX<double> bv(static_cast<Eigen::Index>(sel.size()));
      for (size_t i = 0; i < sel.size(); ++i) {
        A.row(static_cast<Eigen::Index>(i)) = Rm.row(sel[i]);
        bv(static_cast<Eigen::Index>(i)) = given(sel[i]) - k0(sel[i]);
      }
      const VecX<double> zi = A.colPivHouseholderQr().solve(bv);
      for (Eigen::Index c = 0; c < ni; ++c) d.zd(d.part.indep[static_cast<size_t>(c)]) = zi(c);
    }
    solveVelocity(d);
  }
  // Say which given initial values and rates the assembly did not keep.
  for (const Joint& j : m.joints)
    for (size_t i = 0; i < j.coords.size(); ++i) {
      const int k = j.coords[i];
      const double q0 = d.val(j.initial[i]), v0 = d.val(j.initial_rate[i]);
      if (value_given[static_cast<size_t>(k)] && std::abs(d.z(k) - q0) > 1e-9 * (1 + std::abs(q0)))
        info.notes.push_back("the initial value " + formatNumber(q0) + " of " + m.coordName(k) +
                             " was changed to " + formatNumber(d.z(k)) + " to close the loops (it was a dependent coordinate of the position problem)");
      if (rate_given[static_cast<size_t>(k)] && std::abs(d.zd(k) - v0) > 1e-9 * (1 + std::abs(v0)))
        info.notes.push_back("the initial rate " + formatNumber(v0) + " of " + m.coordName(k) + " was changed to " +
                             formatNumber(d.zd(k)) + " to satisfy the constraints (least squares over the given rates)");
    }
  return info;
}

}  // namespace camber
