#pragma once
// Mutable workspace of one evaluation of the equations of motion, templated on the scalar.
// Everything an evaluation writes lives here; the Model stays constant. One Data per thread.
#include <vector>

#include <Eigen/LU>

#include "engine/model/model.hpp"
#include "engine/multibody/block_lu.hpp"
#include "engine/multibody/spatial.hpp"

namespace camber {

// Partition of the joint coordinates for the second velocity transformation:
// driven (prescribed by a function of time), dependent (solved from the closure constraints)
// and independent (integrated). `rows` are the linearly independent constraint rows;
// the others are redundant and left out (Bricard's mechanism).
struct Partition {
  std::vector<int> indep, dep, driven, rows;
  double rcond = 1.0;  // reciprocal condition estimate of Φ_d when chosen
};

// Where Φ_z's entries at a partition's rows are not structural zeros (Data::row_uses), listed
// for the loops over Φ_z's blocks that run at every evaluation (velocities, accelerations, the
// solves with Φ_d in AD scalars, the Maggi residual), so they visit only those entries, in the
// partition's order. Made by partitionPattern() (semi_recursive.hxx) for the partition it
// records, and made again when the partition changes.
struct PartitionPattern {
  bool built = false;
  std::vector<int> indep, dep, driven, rows;  // the partition listed
  // By row position r (in rows): the positions k in dep, and the coordinates of indep and of
  // driven, whose entry in row rows[r] is used.
  std::vector<std::vector<int>> dep_of_row, indep_of_row, driven_of_row;
  // By position in dep and in indep: the row positions r whose entry in that column is used.
  std::vector<std::vector<int>> rows_of_dep, rows_of_indep;
};

// Per-tire results of the force stage (for output channels and checks).
template <class S>
struct TireReport {
  S fx = S(0), fy = S(0), fz = S(0), mx = S(0), my = S(0), mz = S(0);
  S kappa = S(0), alpha = S(0), gamma = S(0), depth = S(0);
  bool contact = false;
};

template <class S>
struct Data {
  explicit Data(const Model& m);

  const Model* model;
  std::vector<S> params;  // current parameter values (AD: the independent variables)
  Partition part;

  // Resolved per-body constants (from Reals), set by resolveConstants().
  std::vector<S> mass;
  std::vector<Vec3<S>> com_local;
  std::vector<Mat3<S>> inertia_local;
  Vec3<S> gravity;
  // Hardpoints in the scalar type (resolveConstants()): the points of parametric nodes,
  // constraint rows and spring-dampers, indexed like Model::nodes, rows and forces (entries of
  // non-parametric ones are not used: those take the model's double geometry).
  std::vector<Vec3<S>> node_point, row_pa, row_pb, force_pa, force_pb;
  // Whether each of them must be used in the scalar type ("live"): it carries derivatives (a
  // differentiated hardpoint; always when taping) or its value differs from the model's double
  // geometry. Not live: the double geometry serves, with products by constants only (what a
  // run that differentiates no hardpoint costs, as before hardpoints existed).
  std::vector<char> node_live, row_live, force_live;
  // Joint axes that depend on parameters (Node::axis_parametric), normalised, and whether each is
  // live in the same sense.
  std::vector<Vec3<S>> node_axis;
  std::vector<char> node_axis_live;
  std::vector<S> row_length;   // distance rows' lengths L (resolved once, like the masses)
  bool geometry_live = false;  // any node or constraint row live, or a live distance length

  // Joint coordinates, their rates and accelerations (all n of them).
  double t = 0.0;
  VecX<S> z, zd, zdd;

  // Position stage: node poses (x_ground = R x_ref + p) and joint screw axes b = [r × u; u].
  std::vector<Mat3<S>> R;
  std::vector<Vec3<S>> p;
  std::vector<Vec6<S>> b;
  // Velocity stage: node velocities Z = [ṡ; ω]; accelerations with z̈ = 0 (bias).
  std::vector<Vec6<S>> Z, A0;
  // Body quantities at the current position: com and inertia about it, ground axes.
  std::vector<Vec3<S>> c;
  std::vector<Mat3<S>> J;
  // Constraints: values, Jacobian Φ_z, and Φ̈ at z̈ = 0 (the acceleration bias).
  VecX<S> phi, phi_bias;
  MatX<S> phi_z;
  // Structural zeros of Φ_z: a row is invariant under a rigid motion of all the nodes it
  // involves together, so its derivative along a coordinate that every one of them descends
  // from (the coach's chassis coordinates for every suspension loop) is identically zero, for
  // any geometry and parameter values. row_common[r]: how many trailing entries (root last) of
  // the paths of row r's nodes are such common ancestors (0 when the row involves ground);
  // row_uses[r][k]: whether Φ_z(r, k) is not a structural zero. (Set at construction.)
  std::vector<int> row_common;
  std::vector<std::vector<char>> row_uses;
  std::vector<std::vector<int>> row_used_cols;  // row_uses[r] as the list of its used k
  // row_uses listed for the current partition (partitionPattern(); kept while `part` is the
  // same, so mutable: reading it from a const workspace may make it).
  mutable PartitionPattern part_pattern;
  BlockLU<S> lu_dep;  // factorization of Φ_d (selected rows × dependent), loop by loop
  // Traceless AD only: the factorization of Φ_d's values from a double evaluation at the same
  // state. When set, solves with Φ_d use x = A⁻¹ b, dx = A⁻¹ (db - dA x) in double arithmetic
  // instead of an LU in AD scalars, and the position problem takes its single AD correction
  // with it (see depSolve in semi_recursive.hxx).
  const BlockLU<double>* lu_value = nullptr;
  // With lu_value: the double constraint Jacobian Φ_z at the same state. When no constraint
  // depends on a parameter, the position stage then gets its derivatives without evaluating
  // the constraints in AD first: dz_d = -Φ_d⁻¹ (Φ_i dz_i + Φ_k dz_k).
  const MatX<double>* phi_z_value = nullptr;
  int newton_iterations = 0;

  // Force stage: Cartesian forces per body [f; n_O] (moment about the ground origin), and
  // generalized forces applied directly to joint coordinates.
  std::vector<Vec6<S>> F;
  VecX<S> Qjoint;
  std::vector<TireReport<S>> tires;  // indexed like Model::forces (used for tire elements)
  // Controller states (integrals of the speed error) and their rates; controller torques.
  VecX<S> xc, xc_dot, controller_torque;

  // Dynamics stage: tree mass matrix and force vector, velocity transformation z' = R z'_i + k,
  // and Maggi's reduced system M̂ z̈_i = Q̂. The composite inertia of the subtree of each node in
  // the ground-origin representation [m I, -h̃; h̃, I_O] as its ten numbers: mass, first moment
  // h = m c and the inertia tensor about the ground origin I_O = J_G + m (|c|² I - c cᵀ).
  struct CompositeInertia {
    S m;
    Vec3<S> h;
    Mat3<S> I;
  };
  std::vector<CompositeInertia> Mbar;
  std::vector<Vec6<S>> Fbar;
  MatX<S> Mz, Mhat;
  // The second transformation as Rᵀ (independent × all; R itself is RtT.transpose()) and Rᵀ M,
  // and the dependent block's right-hand sides, row-major for BlockLU's solve along whole rows
  // and solved in place (kept to avoid allocation per evaluation).
  MatX<S> RtT, MRT;
  Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> dep_rhs;
  // The nonzero pattern of Rᵀ by coordinate: rt_rows[k] lists the independent coordinates (rows
  // of RtT) whose column k may be nonzero: {c} for independent coordinate c, the independent
  // coordinates its closure block involves for a dependent one, none for a driven one.
  std::vector<std::vector<int>> rt_rows;
  std::vector<int> block_cols;  // scratch: one block's independent coordinates
  VecX<S> Qz, kvec, Qhat, zdd_i;
  Eigen::LLT<MatX<S>> llt;

  S val(const Real& r) const {
    if (r.expr) return evaluate(*r.expr, params);
    return r.param >= 0 ? params[static_cast<size_t>(r.param)] : S(r.value);
  }
  Vec3<S> val(const Real3& r) const { return Vec3<S>(val(r[0]), val(r[1]), val(r[2])); }
};

// Copy the model's parameter values into data.params and resolve per-body constants. After
// changing data.params or the model's values, call resolveConstants(): the workspace keeps masses,
// inertias, distance lengths and hardpoints resolved in its scalar type.
template <class S> void resetParameters(Data<S>& d);
template <class S> void resolveConstants(Data<S>& d);

}  // namespace camber
