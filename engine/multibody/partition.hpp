#pragma once
// Coordinate partitioning for the second velocity transformation, chosen by a rank-revealing
// (full-pivoting LU) factorization of the constraint Jacobian's free columns: the pivot columns
// become dependent, the pivot rows the independent constraint equations; rows beyond the
// numerical rank are redundant (they are satisfied whenever the others are).
#include "engine/multibody/semi_recursive.hpp"

namespace camber {

struct PartitionInfo {
  int coordinates = 0, driven = 0, constraint_rows = 0, rank = 0;
  // Initial values and rates of the model file that assembly changed (a coordinate that became
  // dependent takes the value that closes the loops), in plain words, for the user to see.
  std::vector<std::string> notes;
  int dof() const { return coordinates - driven - rank; }
  int redundant() const { return constraint_rows - rank; }
};

// Choose a partition from Φ_z. rank < 0: determine it numerically (relative pivot
// threshold `threshold`); otherwise keep the given rank (the mechanism's mobility is fixed
// at assembly even when a singular configuration momentarily lowers the rank).
// `prefer_independent` (size nq, optional) marks coordinates to keep independent where the
// constraints allow it (those whose initial values the model file gives).
Partition choosePartition(const Model& m, const MatX<double>& phi_z, int rank = -1,
                          double threshold = 1e-9, const std::vector<bool>* prefer_independent = nullptr);

// Assemble the mechanism at t: initial coordinates from the model, a partition, the position
// problem solved, and initial rates consistent with the constraints, as close as possible (least
// squares) to the rates the model file gives. Throws InputError when a loop cannot be closed.
PartitionInfo assemble(Data<double>& d, double t = 0.0, const SolverOptions& o = {});

// Reciprocal condition estimate of the current Φ_d factorization (1 = perfect, 0 = singular).
double partitionQuality(const Data<double>& d);

}  // namespace camber
