// Identities of the semi-recursive formulation: every quantity computed two ways.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>
#include <string>

#include "engine/core/adolc_eigen.hpp"
#include "engine/core/row_kernels.hpp"
#include "engine/forces/force_elements.hpp"
#include "engine/multibody/partition.hpp"
#include "test_support.hpp"

namespace camber {
namespace {

// A state away from the assembly: independent coordinates shifted, random rates.
void randomState(Data<double>& d, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  assemble(d);
  for (int k : d.part.indep) {
    d.z(k) += 0.1 * U(gen);
    d.zd(k) = U(gen);
  }
  solvePosition(d, 0.3);
  solveVelocity(d);
  biasAccelerations(d);
  computeForces(d);
  solveDynamics(d);
}

class Formulation : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model_ = loadModel(test::benchmarkModel(GetParam()));
  }
  Model model_;
};
class ClosedLoop : public Formulation {};     // models with closure constraints
class Conservative : public Formulation {};   // models without dissipation or drivers

// M̂ = Rᵀ M R against Σ_b J_bᵀ diag(m I, J_G) J_b, with J_b the Jacobian of the body's centre
// velocity and angular velocity with respect to ż_i, obtained column by column from the velocity
// problem with unit independent rates.
TEST_P(Formulation, ProjectedMassMatrixEqualsBruteForce) {
  Data<double> d(model_);
  randomState(d, 1);
  const Eigen::Index ni = static_cast<Eigen::Index>(d.part.indep.size());
  const size_t nb = model_.bodies.size();
  std::vector<MatX<double>> Jb(nb, MatX<double>::Zero(6, ni));
  const VecX<double> zd0 = d.zd;
  for (Eigen::Index c = 0; c < ni; ++c) {
    for (int k : d.part.indep) d.zd(k) = 0;
    for (int k : d.part.driven) d.zd(k) = 0;
    d.zd(d.part.indep[static_cast<size_t>(c)]) = 1;
    solveVelocity(d);
    for (size_t b = 0; b < nb; ++b) {
      const int n = model_.bodies[b].node;
      if (n < 0) continue;
      const Vec6<double>& Z = d.Z[static_cast<size_t>(n)];
      Jb[b].block<3, 1>(0, c) = Z.head<3>() + Z.tail<3>().cross(d.c[b]);  // v_G
      Jb[b].block<3, 1>(3, c) = Z.tail<3>();                             // ω
    }
  }
  MatX<double> M = MatX<double>::Zero(ni, ni);
  for (size_t b = 0; b < nb; ++b) {
    Mat6<double> D = Mat6<double>::Zero();
    D.topLeftCorner<3, 3>() = d.mass[b] * Mat3<double>::Identity();
    D.bottomRightCorner<3, 3>() = d.J[b];
    M += Jb[b].transpose() * D * Jb[b];
  }
  EXPECT_LT((M - d.Mhat).norm(), 1e-10 * (1 + M.norm())) << "brute force\n" << M << "\nMaggi\n" << d.Mhat;
  (void)zd0;
}

// Φ_z z̈ + Φ̈(z̈ = 0) = 0 for every closure equation, the redundant ones included.
TEST_P(ClosedLoop, AccelerationsSatisfyAccelerationConstraints) {
  Data<double> d(model_);
  randomState(d, 2);
  ASSERT_GT(d.phi.size(), 0);
  const VecX<double> r = d.phi_z * d.zdd + d.phi_bias;
  EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-9 * (1 + d.zdd.cwiseAbs().maxCoeff()));
}

// Maggi's reduced equations against the augmented Lagrangian system
// [M Φᵀ; Φ 0] [z̈; λ] = [Q; -Φ̈₀] on the independent constraint rows.
TEST_P(Formulation, MaggiMatchesLagrangeMultipliers) {
  Data<double> d(model_);
  randomState(d, 3);
  const Eigen::Index n = model_.nq(), r = static_cast<Eigen::Index>(d.part.rows.size());
  const Eigen::Index nk = static_cast<Eigen::Index>(d.part.driven.size());
  MatX<double> A = MatX<double>::Zero(n + r + nk, n + r + nk);
  VecX<double> b = VecX<double>::Zero(n + r + nk);
  A.topLeftCorner(n, n) = d.Mz;
  b.head(n) = d.Qz;
  for (Eigen::Index i = 0; i < r; ++i) {
    const Eigen::Index row = d.part.rows[static_cast<size_t>(i)];
    A.block(n + i, 0, 1, n) = d.phi_z.row(row);
    A.block(0, n + i, n, 1) = d.phi_z.row(row).transpose();
    b(n + i) = -d.phi_bias(row);
  }
  for (Eigen::Index i = 0; i < nk; ++i) {  // driven coordinates: z̈_k = f̈(t)
    const int k = d.part.driven[static_cast<size_t>(i)];
    A(n + r + i, k) = 1;
    A(k, n + r + i) = 1;
    b(n + r + i) = d.zdd(k);
  }
  const VecX<double> x = A.fullPivLu().solve(b);
  EXPECT_LT((x.head(n) - d.zdd).cwiseAbs().maxCoeff(), 1e-8 * (1 + d.zdd.cwiseAbs().maxCoeff()));
}

// Φ_z against central differences of Φ.
TEST_P(ClosedLoop, ConstraintJacobianMatchesFiniteDifferences) {
  Data<double> d(model_);
  randomState(d, 4);
  ASSERT_GT(d.phi.size(), 0);
  const MatX<double> J = d.phi_z;
  const VecX<double> z0 = d.z;
  const double h = 1e-6;
  for (Eigen::Index k = 0; k < z0.size(); ++k) {
    d.z = z0;
    d.z(k) += h;
    positionKinematics(d);
    evaluateConstraints(d, false);
    const VecX<double> fp = d.phi;
    d.z(k) -= 2 * h;
    positionKinematics(d);
    evaluateConstraints(d, false);
    const VecX<double> fd = (fp - d.phi) / (2 * h);
    EXPECT_LT((fd - J.col(k)).cwiseAbs().maxCoeff(), 1e-7) << "column " << model_.coordName(static_cast<int>(k));
  }
}

// partitionPattern lists, for the workspace's partition, exactly the entries of Φ_z at its rows
// that are not structural zeros, and every entry it leaves out is an exact zero of Φ_z at a
// state away from the assembly (the loops that use the lists skip them).
void expectPatternOfPartition(const Data<double>& d, const char* what) {
  const PartitionPattern& pp = partitionPattern(d);
  const Partition& P = d.part;
  ASSERT_EQ(pp.rows, P.rows) << what;
  ASSERT_EQ(pp.dep, P.dep) << what;
  ASSERT_EQ(pp.indep, P.indep) << what;
  ASSERT_EQ(pp.driven, P.driven) << what;
  auto used = [&](int row, int k) { return d.row_uses[static_cast<size_t>(row)][static_cast<size_t>(k)] != 0; };
  auto contains = [](const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); };
  for (size_t r = 0; r < P.rows.size(); ++r) {
    const int row = P.rows[r];
    for (size_t k = 0; k < P.dep.size(); ++k) {
      EXPECT_EQ(contains(pp.dep_of_row[r], static_cast<int>(k)), used(row, P.dep[k])) << what << " row " << row;
      EXPECT_EQ(contains(pp.rows_of_dep[k], static_cast<int>(r)), used(row, P.dep[k])) << what << " row " << row;
    }
    for (size_t c = 0; c < P.indep.size(); ++c) {
      EXPECT_EQ(contains(pp.indep_of_row[r], P.indep[c]), used(row, P.indep[c])) << what << " row " << row;
      EXPECT_EQ(contains(pp.rows_of_indep[c], static_cast<int>(r)), used(row, P.indep[c])) << what << " row " << row;
    }
    for (int k : P.driven) EXPECT_EQ(contains(pp.driven_of_row[r], k), used(row, k)) << what << " row " << row;
    for (Eigen::Index k = 0; k < d.phi_z.cols(); ++k)
      if (!used(row, static_cast<int>(k))) {
        EXPECT_EQ(d.phi_z(row, k), 0.0) << what << " row " << row << " coordinate " << k;
      }
    // The lists keep the partition's order (the sums they drive add in that order).
    EXPECT_TRUE(std::is_sorted(pp.dep_of_row[r].begin(), pp.dep_of_row[r].end())) << what;
  }
  for (const auto& l : pp.rows_of_dep) EXPECT_TRUE(std::is_sorted(l.begin(), l.end())) << what;
}

void expectPatternFollowsThePartition(const Model& m) {
  Data<double> d(m);
  randomState(d, 11);
  ASSERT_FALSE(d.part.rows.empty());
  expectPatternOfPartition(d, "assembled partition");
  // Another partition of the same workspace: the rows in reverse order and the first dependent
  // coordinate exchanged with the first independent one. The lists are made again.
  std::reverse(d.part.rows.begin(), d.part.rows.end());
  std::swap(d.part.dep.front(), d.part.indep.front());
  expectPatternOfPartition(d, "changed partition");
  // A copied workspace keeps lists that describe its own partition.
  Data<double> e = d;
  expectPatternOfPartition(e, "copied workspace");
}

TEST_P(ClosedLoop, PartitionPatternListsTheUsedEntriesOfEachPartition) { expectPatternFollowsThePartition(model_); }

TEST(Coach, PartitionPatternListsTheUsedEntriesOfEachPartition) {
  const Model m = loadModel(std::string(CAMBER_SOURCE_DIR) + "/models/coach/coach.json");
  expectPatternFollowsThePartition(m);
  // The coach's suspension loops do not involve ground: their rows have structural zeros in
  // the chassis coordinates, so the lists are shorter than the partition's rows.
  Data<double> d(m);
  assemble(d);
  const PartitionPattern& pp = partitionPattern(d);
  size_t listed = 0;
  for (const auto& l : pp.indep_of_row) listed += l.size();
  EXPECT_LT(listed, d.part.rows.size() * d.part.indep.size());
}

// Body velocities Z = [ṡ; ω] against central differences of the poses along ż, and the bias
// accelerations Φ̈(z̈ = 0) against differences of Φ_z ż along ż.
TEST_P(Formulation, VelocitiesAndBiasMatchFiniteDifferences) {
  Data<double> d(model_);
  randomState(d, 5);
  const VecX<double> z0 = d.z, zd = d.zd;
  const auto Z = d.Z;
  const VecX<double> bias = d.phi_bias;
  const double h = 1e-6;
  auto at = [&](double s) {
    Data<double> e(model_);
    e.part = d.part;
    e.z = z0 + s * zd;
    positionKinematics(e);
    evaluateConstraints(e, true);
    return e;
  };
  const Data<double> p = at(h), q = at(-h);
  for (size_t k = 0; k < model_.nodes.size(); ++k) {
    // Velocity of the node point at the ground origin: d/dt (p_k) - ω × p_k ... evaluated as
    // the velocity of the body point currently at the origin: ṗ_k + ω × (0 - p_k).
    const Vec3<double> pdot = (p.p[k] - q.p[k]) / (2 * h);
    const Mat3<double> Rdot = (p.R[k] - q.R[k]) / (2 * h);
    const Mat3<double> W = Rdot * d.R[k].transpose();  // skew(ω)
    const Vec3<double> w(W(2, 1), W(0, 2), W(1, 0));
    EXPECT_LT((w - Z[k].tail<3>()).norm(), 1e-6) << "ω of node " << k;
    EXPECT_LT((pdot - w.cross(d.p[k]) - Z[k].head<3>()).norm(), 1e-6) << "ṡ of node " << k;
  }
  if (bias.size() > 0) {
    const VecX<double> fd = (p.phi_z * zd - q.phi_z * zd) / (2 * h);
    EXPECT_LT((fd - bias).cwiseAbs().maxCoeff(), 1e-5 * (1 + bias.cwiseAbs().maxCoeff()));
  }
}

// Power balance: d/dt (T + V) equals the power of the non-conservative forces (here: none, or
// dampers), checked as dT/dt from the accelerations against -dV/dt from the velocities.
TEST_P(Conservative, EnergyRateMatchesForcePower) {
  Data<double> d(model_);
  randomState(d, 6);
  bool conservative = model_.drivers.empty();
  for (const auto& e : model_.forces) conservative = conservative && e.damping.value == 0 && e.damper_v.empty();
  ASSERT_TRUE(conservative);
  // dT/dt = żᵀ (M z̈ + ½ Ṁ ż) = żᵀ Q_applied, so d(T+V)/dt = 0: differentiate numerically.
  const double h = 1e-6;
  auto energyAt = [&](double s) {
    Data<double> e(model_);
    e.part = d.part;
    e.z = d.z + s * d.zd + 0.5 * s * s * d.zdd;
    e.zd = d.zd + s * d.zdd;
    solvePosition(e, 0.3);  // removes the O(s³) drift of the Taylor step from the closure
    solveVelocity(e);
    return kineticEnergy(e) + potentialEnergy(e);
  };
  const double dE = (energyAt(h) - energyAt(-h)) / (2 * h);
  const double scale = std::abs(kineticEnergy(d)) + 1.0;
  EXPECT_LT(std::abs(dE), 1e-5 * scale);
}

std::string testName(const ::testing::TestParamInfo<std::string>& info) {
  std::string s = info.param;
  for (char& c : s)
    if (c == '-') c = '_';
  return s;
}
INSTANTIATE_TEST_SUITE_P(Benchmarks, Formulation,
                         ::testing::Values("a01-pendulum", "a02-four-bar-n2", "a04-bricard",
                                           "a05-flyball-governor", "slider-crank", "free-body",
                                           "spring-mass"),
                         testName);
INSTANTIATE_TEST_SUITE_P(Benchmarks, ClosedLoop,
                         ::testing::Values("a02-four-bar-n2", "a04-bricard", "slider-crank"), testName);
INSTANTIATE_TEST_SUITE_P(Benchmarks, Conservative,
                         ::testing::Values("a01-pendulum", "a02-four-bar-n2", "a04-bricard", "slider-crank",
                                           "free-body"),
                         testName);

// The same right-hand side evaluated with ADOL-C's traceless and taping scalars equals the double
// one; the traceless directional derivative with respect to a parameter matches central
// differences.
TEST(Scalars, AdolcTypesReproduceDoubleAndDifferentiate) {
  const Model m = loadModel(test::benchmarkModel("a05-flyball-governor"));
  Data<double> d(m);
  randomState(d, 7);
  const size_t ni = d.part.indep.size();
  std::vector<double> zi(ni), zdi(ni);
  for (size_t i = 0; i < ni; ++i) {
    zi[i] = d.z(d.part.indep[i]);
    zdi[i] = d.zd(d.part.indep[i]);
  }
  evaluateMotion(d, 0.3, zi.data(), zdi.data());
  const VecX<double> ref = d.zdd_i;

  // Traceless forward mode, one direction: d/dK.
  adtl::setNumDir(1);
  Data<adtl::adouble> a(m);
  a.part = d.part;
  for (Eigen::Index k = 0; k < d.z.size(); ++k) a.z(k) = d.z(k);
  const int pK = m.findParameter("K");
  ASSERT_GE(pK, 0);
  a.params[static_cast<size_t>(pK)].setADValue(0, 1.0);
  resolveConstants(a);
  std::vector<adtl::adouble> azi(zi.begin(), zi.end()), azdi(zdi.begin(), zdi.end());
  evaluateMotion(a, 0.3, azi.data(), azdi.data());
  for (size_t i = 0; i < ni; ++i)
    EXPECT_NEAR(a.zdd_i(static_cast<Eigen::Index>(i)).getValue(), ref(static_cast<Eigen::Index>(i)),
                1e-10 * (1 + std::abs(ref(static_cast<Eigen::Index>(i)))));
  // Central difference in K.
  const double K = m.parameters[static_cast<size_t>(pK)].value, hK = 1e-3 * K;
  auto zddFor = [&](double Kv) {
    Model mk = loadModel(test::benchmarkModel("a05-flyball-governor"), {{"K", Kv}});
    Data<double> e(mk);
    e.part = d.part;
    e.z = d.z;
    evaluateMotion(e, 0.3, zi.data(), zdi.data());
    return VecX<double>(e.zdd_i);
  };
  const VecX<double> fd = (zddFor(K + hK) - zddFor(K - hK)) / (2 * hK);
  for (size_t i = 0; i < ni; ++i) {
    const double ad = a.zdd_i(static_cast<Eigen::Index>(i)).getADValue(0);
    EXPECT_NEAR(ad, fd(static_cast<Eigen::Index>(i)), 1e-6 * (std::abs(fd(static_cast<Eigen::Index>(i))) + 1e-6))
        << "dz̈/dK, coordinate " << i;
  }

  // Taping scalar (evaluated outside a tape: plain operator overloading).
  Data<adouble> t(m);
  t.part = d.part;
  for (Eigen::Index k = 0; k < d.z.size(); ++k) t.z(k) = d.z(k);
  std::vector<adouble> tzi(ni), tzdi(ni);
  for (size_t i = 0; i < ni; ++i) {
    tzi[i] = zi[i];
    tzdi[i] = zdi[i];
  }
  evaluateMotion(t, 0.3, tzi.data(), tzdi.data());
  for (size_t i = 0; i < ni; ++i)
    EXPECT_NEAR(t.zdd_i(static_cast<Eigen::Index>(i)).getValue(), ref(static_cast<Eigen::Index>(i)),
                1e-10 * (1 + std::abs(ref(static_cast<Eigen::Index>(i)))));
}

// A closed-loop mechanism through the AD path too (position problem in AD scalars).
TEST(Scalars, AdolcClosedLoopMatchesDouble) {
  const Model m = loadModel(test::benchmarkModel("slider-crank"));
  Data<double> d(m);
  randomState(d, 8);
  const size_t ni = d.part.indep.size();
  std::vector<double> zi(ni), zdi(ni);
  for (size_t i = 0; i < ni; ++i) {
    zi[i] = d.z(d.part.indep[i]);
    zdi[i] = d.zd(d.part.indep[i]);
  }
  evaluateMotion(d, 0.0, zi.data(), zdi.data());
  adtl::setNumDir(1);
  Data<adtl::adouble> a(m);
  a.part = d.part;
  for (Eigen::Index k = 0; k < d.z.size(); ++k) a.z(k) = d.z(k);
  std::vector<adtl::adouble> azi(zi.begin(), zi.end()), azdi(zdi.begin(), zdi.end());
  azi[0].setADValue(0, 1.0);  // derivative with respect to the independent coordinate
  evaluateMotion(a, 0.0, azi.data(), azdi.data());
  EXPECT_NEAR(a.zdd_i(0).getValue(), d.zdd_i(0), 1e-9 * (1 + std::abs(d.zdd_i(0))));
  // Dependent coordinates: dz_d/dz_i from AD equals -Φ_d⁻¹ Φ_i (column of R).
  for (size_t j = 0; j < d.part.dep.size(); ++j)
    EXPECT_NEAR(a.z(d.part.dep[j]).getADValue(0), d.RtT(0, d.part.dep[j]), 1e-9);
}

// Eigen's triangular solve skips right-hand-side entries that compare equal to zero; with
// ADOL-C's value-only comparison that dropped the derivatives of a zero-valued entry (the
// converged closure residual of a slider-crank had derivatives left undivided). The AD
// solve must differentiate x = A⁻¹ b exactly when b's value is zero.
TEST(Scalars, AdolcSolveOfZeroValuedRightHandSideDifferentiates) {
  adtl::setNumDir(1);
  using AD = adtl::adouble;
  MatX<AD> A(3, 3);  // dynamic size: the blocked solver path used by the engine
  A << 4.0, 1.0, 0.5, 1.0, 3.0, 0.25, 0.5, 0.25, 2.0;
  VecX<AD> b = VecX<AD>::Zero(3);
  const Eigen::Vector3d db(1.0, -2.0, 0.5);
  for (int i = 0; i < 3; ++i) b(i).setADValue(0, db(i));
  const Eigen::Matrix3d Av = A.unaryExpr([](const AD& x) { return x.getValue(); });
  const Eigen::Vector3d expect = Av.inverse() * db;  // dx = A⁻¹ db since b = 0
  const VecX<AD> xlu = A.partialPivLu().solve(b);
  const VecX<AD> xllt = A.llt().solve(b);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(xlu(i).getValue(), 0.0);
    EXPECT_NEAR(xlu(i).getADValue(0), expect(i), 1e-14);
    EXPECT_NEAR(xllt(i).getADValue(0), expect(i), 1e-14);
  }
}

}  // namespace
}  // namespace camber

namespace camber {
namespace {

// The bits of a matrix's or vector's entries, for comparisons that must be exact (the sign of
// a zero and a NaN's payload included).
template <class M>
std::vector<std::uint64_t> bitsOf(const M& m) {
  std::vector<std::uint64_t> v(static_cast<size_t>(m.size()));
  std::memcpy(v.data(), m.data(), sizeof(double) * v.size());
  return v;
}

// A random matrix that is block diagonal after random row and column permutations (blocks of
// the given sizes), so that BlockLU splits it.
MatX<double> permutedBlocks(const std::vector<int>& sizes, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int n = 0;
  for (int s : sizes) n += s;
  MatX<double> a = MatX<double>::Zero(n, n);
  int at = 0;
  for (int s : sizes) {
    for (int i = 0; i < s; ++i)
      for (int j = 0; j < s; ++j) a(at + i, at + j) = U(gen) + (i == j ? 2.0 : 0.0);
    at += s;
  }
  std::vector<int> pr(static_cast<size_t>(n)), pc(static_cast<size_t>(n));
  std::iota(pr.begin(), pr.end(), 0);
  std::iota(pc.begin(), pc.end(), 0);
  std::shuffle(pr.begin(), pr.end(), gen);
  std::shuffle(pc.begin(), pc.end(), gen);
  MatX<double> p(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) p(i, j) = a(pr[static_cast<size_t>(i)], pc[static_cast<size_t>(j)]);
  return p;
}

// The loop-by-loop factorisation against one LU of the whole matrix: solves (vectors, several
// right-hand sides, transposed) to rounding, the condition estimate against the exact 1-norm
// condition, over several block patterns; a matrix without blocks and a singular pattern stay whole.
TEST(BlockLU, SolvesAsTheWholeLUAndEstimatesTheCondition) {
  // (Factors and solves are our own in double: against Eigen's LU of the whole matrix, also for
  // blocks past 16 unknowns, where Eigen's LU is blocked.)
  const std::vector<std::vector<int>> patterns = {{5, 6, 5, 5}, {1, 1, 3}, {2, 7}, {4, 4, 4, 4, 4}, {9}, {70, 3}, {80}};
  for (size_t c = 0; c < patterns.size(); ++c) {
    const MatX<double> a = permutedBlocks(patterns[c], 11u + static_cast<unsigned>(c));
    const Eigen::Index n = a.rows();
    BlockLU<double> lu;
    lu.compute(a);
    EXPECT_EQ(lu.blocks(), static_cast<int>(patterns[c].size())) << "pattern " << c;
    const Eigen::PartialPivLU<MatX<double>> whole(a);
    const VecX<double> b = VecX<double>::LinSpaced(n, -1.0, 2.0);
    const MatX<double> B = MatX<double>::Random(n, 4);
    const double scale = whole.inverse().cwiseAbs().colwise().sum().maxCoeff() * 10;
    EXPECT_LT((lu.solve(b) - whole.solve(b)).norm(), 1e-13 * scale) << c;
    VecX<double> x = b;
    lu.solveInPlace(x);
    EXPECT_EQ(x, lu.solve(b)) << c;  // the same substitution in place
    EXPECT_LT((lu.solve(B) - whole.solve(B)).norm(), 1e-13 * scale) << c;
    const VecX<double> yt = whole.transpose().solve(b);
    EXPECT_LT((lu.solveTransposed(b) - yt).norm(), 1e-13 * scale) << c;
    EXPECT_LT((a * lu.solve(B) - B).norm(), 1e-13 * scale) << c;
    const double exact = 1.0 / (a.cwiseAbs().colwise().sum().maxCoeff() * whole.inverse().cwiseAbs().colwise().sum().maxCoeff());
    EXPECT_GE(lu.rcond(), exact * (1 - 1e-12)) << c;  // the estimate bounds ‖A⁻¹‖ from below
    if (lu.blocks() == 1 && n <= 16) {  // Eigen's estimator on our factors: Eigen's own figure
      EXPECT_NEAR(lu.rcond(), whole.rcond(), 1e-10 * whole.rcond()) << c;
    }
    EXPECT_LE(lu.rcond(), 10 * exact) << c;
  }
  // A full row couples everything: one block. A zero column: a non-square component, one block.
  MatX<double> coupled = permutedBlocks({3, 3}, 5);
  coupled.row(0).setConstant(0.5);
  BlockLU<double> lu;
  lu.compute(coupled);
  EXPECT_EQ(lu.blocks(), 1);
  MatX<double> singular = permutedBlocks({3, 3}, 6);
  singular.col(2).setZero();
  lu.compute(singular);
  EXPECT_EQ(lu.blocks(), 1);
  EXPECT_LT(lu.rcond(), 1e-12);
}

// The row-major solves (several right-hand sides, one unknown's values along a row: forward AD
// tangents, the dynamics stage's R_d) give the vector solve's results column by column bit for
// bit, A⁻¹ and A⁻ᵀ, for column counts with and without a vector tail, right-hand sides with exact
// zeros of both signs (the vector solve skips a zero: the sign of a zero result is part of the
// result) and a NaN; so do a column-major matrix's solves and the block solve of the dynamics.
TEST(BlockLU, RowMajorSolvesEqualTheColumnSolvesBitForBit) {
  std::mt19937 gen(2026);
  std::uniform_int_distribution<int> pick(0, 5);
  const std::vector<std::vector<int>> patterns = {{11, 10}, {1, 1, 3}, {2, 7}, {9}, {70, 3}};
  for (size_t c = 0; c < patterns.size(); ++c) {
    const MatX<double> a = permutedBlocks(patterns[c], 31u + static_cast<unsigned>(c));
    const Eigen::Index n = a.rows();
    BlockLU<double> lu;
    lu.compute(a);
    for (Eigen::Index cols : {1, 3, 4, 7, 20, 21}) {
      MatX<double> B = MatX<double>::Random(n, cols);
      for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j < cols; ++j) {
          const int k = pick(gen);
          if (k == 0) B(i, j) = 0.0;
          if (k == 1) B(i, j) = -0.0;
        }
      if (c == 1 && cols > 2) B(n - 1, 2) = std::numeric_limits<double>::quiet_NaN();
      for (bool transposed : {false, true}) {
        MatX<double> want(n, cols);
        for (Eigen::Index j = 0; j < cols; ++j) {
          VecX<double> v = B.col(j);
          if (transposed) v = lu.solveTransposed(v);
          else lu.solveInPlace(v);
          want.col(j) = v;
        }
        rowops::RowMatrix got = B;
        lu.solveRowsInPlace(got.data(), cols, transposed);
        const std::string what = "pattern " + std::to_string(c) + ", " + std::to_string(cols) + " columns, transposed " + std::to_string(transposed);
        EXPECT_EQ(bitsOf(MatX<double>(got)), bitsOf(want)) << what;
        MatX<double> colmajor = B;  // the public solves of a column-major matrix
        if (transposed) colmajor = lu.solveTransposed(B);
        else lu.solveInPlace(colmajor);
        EXPECT_EQ(bitsOf(colmajor), bitsOf(want)) << what;
      }
      // Block by block, as the dynamics stage solves R_d: block k's equations gathered into a
      // row-major matrix, its unknowns scattered back.
      MatX<double> blockwise(n, cols);
      for (int k = 0; k < lu.blocks(); ++k) {
        const auto& br = lu.blockRows(k);
        const auto& bc = lu.blockCols(k);
        rowops::RowMatrix x(static_cast<Eigen::Index>(br.size()), cols);
        for (size_t i = 0; i < br.size(); ++i) x.row(static_cast<Eigen::Index>(i)) = B.row(br[i]);
        lu.solveBlockInPlace(k, x);
        for (size_t i = 0; i < bc.size(); ++i) blockwise.row(bc[i]) = x.row(static_cast<Eigen::Index>(i));
      }
      EXPECT_EQ(bitsOf(blockwise), bitsOf(lu.solve(B))) << "pattern " << c << ", " << cols << " columns, block by block";
    }
  }
}

// The paired substitution (rowops::luSubstituteInPlace: two factor columns per pass over y)
// gives the column-by-column loop's result bit for bit: odd and even sizes, right-hand sides with
// exact zeros of both signs (a zero y_j skips its column), zeros that arise during the solve, a
// NaN.
TEST(RowKernels, PairedSubstitutionEqualsTheColumnLoopBitForBit) {
  auto columnLoop = [](const MatX<double>& a, VecX<double> y) {
    const Eigen::Index n = a.rows();
    for (Eigen::Index j = 0; j < n; ++j)
      if (y(j) != 0.0)
        for (Eigen::Index i = j + 1; i < n; ++i) y(i) -= y(j) * a(i, j);
    for (Eigen::Index j = n; j-- > 0;) {
      y(j) /= a(j, j);
      if (y(j) != 0.0)
        for (Eigen::Index i = 0; i < j; ++i) y(i) -= y(j) * a(i, j);
    }
    return y;
  };
  std::mt19937 gen(11);
  std::uniform_int_distribution<int> pick(0, 4);
  for (Eigen::Index n : {1, 2, 3, 4, 5, 8, 10, 11, 21, 31, 40}) {
    for (int trial = 0; trial < 20; ++trial) {
      MatX<double> a = MatX<double>::Random(n, n) + 3.0 * MatX<double>::Identity(n, n);
      // A factor column that zeroes the next unknown: y_1 = y_1 - l y_0 = 0 exactly.
      VecX<double> y = VecX<double>::Random(n);
      if (n > 2 && trial % 4 == 1) {
        a(1, 0) = 0.5;
        y(1) = 0.5 * y(0);
      }
      for (Eigen::Index i = 0; i < n; ++i) {
        const int k = pick(gen);
        if (k == 0) y(i) = 0.0;
        if (k == 1) y(i) = -0.0;
      }
      if (trial == 7) y(n - 1) = std::numeric_limits<double>::quiet_NaN();
      VecX<double> got = y;
      rowops::luSubstituteInPlace(a.data(), n, got.data());
      EXPECT_EQ(bitsOf(got), bitsOf(columnLoop(a, y))) << "n " << n << ", trial " << trial;
    }
  }
}

// The substitution kernels against Eigen's own solves with the same factors: the integrator's
// Newton solve (partial-pivoting LU, one right-hand side, exact zeros in it) and the Cholesky
// solve of many right-hand sides stored row by row, to rounding (relative to the condition).
TEST(RowKernels, SolvesEqualEigensToRounding) {
  std::mt19937 gen(7);
  std::uniform_int_distribution<int> pick(0, 3);
  for (Eigen::Index n : {1, 2, 5, 15, 31, 40}) {
    const MatX<double> a = MatX<double>::Random(n, n) + 3.0 * MatX<double>::Identity(n, n);
    const Eigen::PartialPivLU<MatX<double>> lu(a);
    const double cond = (a.cwiseAbs().colwise().sum().maxCoeff()) * lu.inverse().cwiseAbs().colwise().sum().maxCoeff();
    VecX<double> b = VecX<double>::Random(n);
    for (Eigen::Index i = 0; i < n; ++i)
      if (pick(gen) == 0) b(i) = 0.0;
    const VecX<double> want = lu.solve(b);
    VecX<double> x = b, work(n);
    rowops::luSolveInPlace(lu, x.data(), work.data());
    EXPECT_LE((x - want).cwiseAbs().maxCoeff(), 1e-14 * cond * want.cwiseAbs().maxCoeff()) << n;
    EXPECT_LE((a * x - b).cwiseAbs().maxCoeff(), 1e-13 * a.cwiseAbs().maxCoeff() * x.cwiseAbs().maxCoeff()) << n;
    const MatX<double> spd = a * a.transpose() + MatX<double>::Identity(n, n);
    const Eigen::LLT<MatX<double>> llt(spd);
    for (Eigen::Index cols : {1, 3, 4, 20, 21}) {
      const MatX<double> B = MatX<double>::Random(n, cols);
      const MatX<double> W = llt.solve(B);
      rowops::RowMatrix X = B;
      rowops::lltSolveRowsInPlace(llt.matrixLLT(), X.data(), cols);
      const double c2 = spd.norm() * llt.solve(MatX<double>::Identity(n, n)).norm();
      EXPECT_LE((MatX<double>(X) - W).cwiseAbs().maxCoeff(), 1e-14 * c2 * W.cwiseAbs().maxCoeff()) << n << " " << cols;
    }
  }
}

// The coach's dependent block splits into its front and rear, and the partition quality is the same
// figure as one LU of the whole block gives (within the estimator's factor).
TEST(BlockLU, CoachDependentBlockSplitsIntoItsLoops) {
  const Model m = loadModel(std::string(CAMBER_SOURCE_DIR) + "/models/coach/coach.json");
  Data<double> d(m);
  assemble(d);
  // The front (both double wishbones and the steering linkage, 11 equations) and the rear (the
  // axle's links, 10): each small enough for Eigen's unblocked LU (at most 16).
  ASSERT_EQ(d.lu_dep.blocks(), 2);
  EXPECT_EQ(d.lu_dep.blockSize(0) + d.lu_dep.blockSize(1), static_cast<int>(d.part.rows.size()));
  for (int k = 0; k < 2; ++k) EXPECT_LE(d.lu_dep.blockSize(k), 16);
  const Eigen::Index nr = static_cast<Eigen::Index>(d.part.rows.size());
  MatX<double> Jd(nr, nr);
  for (Eigen::Index i = 0; i < nr; ++i)
    for (Eigen::Index j = 0; j < nr; ++j) Jd(i, j) = d.phi_z(d.part.rows[static_cast<size_t>(i)], d.part.dep[static_cast<size_t>(j)]);
  const double whole = Eigen::PartialPivLU<MatX<double>>(Jd).rcond();
  EXPECT_GT(partitionQuality(d), 0.1 * whole);
  EXPECT_LT(partitionQuality(d), 10 * whole);
}

}  // namespace
}  // namespace camber
