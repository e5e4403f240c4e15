// File: eval/representation.h
//
// Analysis of an inferred context representation z (paper §5.5, Fig. 3;
// docs/experiments.md):
//
//   * LinearProbeR2: how much of the true context a linear map of z explains —
//     ordinary least squares with an intercept, fitted and scored on the same samples,
//     R^2 averaged uniformly over the context dimensions (scikit-learn's
//     LinearRegression().fit(z, c).score(z, c));
//   * Tsne: exact t-SNE (van der Maaten & Hinton 2008) to 2-D, with scikit-learn's
//     optimisation schedule, for scatter plots coloured by context;
//   * KnnAccuracy: leave-one-out k-nearest-neighbour accuracy, to check that an
//     embedding keeps labelled groups apart.
//
// Matrices are row-major sample tables: one row per sample.
//
//   CTXRL_ASSIGN_OR_RETURN(LinearProbe probe, LinearProbeR2(z, contexts));
//   CTXRL_ASSIGN_OR_RETURN(Eigen::MatrixXd embedding, Tsne(z, TsneOptions{}));
#ifndef CTXRL_EVAL_REPRESENTATION_H_
#define CTXRL_EVAL_REPRESENTATION_H_

#include <cstdint>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace ctxrl::eval {

// Result of a linear probe from z to the true context.
struct LinearProbe {
  // Uniform average of r2_per_output (scikit-learn's r2_score default).
  double r2 = 0.0;
  // 1 - SS_res / SS_tot for each context dimension, [context_dim]. A constant
  // dimension scores 1 if predicted exactly and 0 otherwise (scikit-learn's
  // force_finite rule).
  std::vector<double> r2_per_output;
};

// Fits context ≈ z * W + b by least squares (minimum-norm solution when z is rank
// deficient) and returns the in-sample R^2.
// `z`: [num_samples, z_dim]; `context`: [num_samples, context_dim].
// InvalidArgument if the row counts differ, there are fewer than 2 samples, either
// matrix has no columns, or a value is not finite.
absl::StatusOr<LinearProbe> LinearProbeR2(const Eigen::MatrixXd& z, const Eigen::MatrixXd& context);

struct TsneOptions {
  // Effective number of neighbours; each point's Gaussian bandwidth is found by binary
  // search so that its conditional distribution has this perplexity. In (0, num_points).
  double perplexity = 30.0;
  // Total gradient-descent iterations, including the early-exaggeration phase.
  int iterations = 1000;
  // Iterations at the start with P multiplied by early_exaggeration and the initial
  // momentum; the rest use exaggeration 1 and the final momentum.
  int exaggeration_iterations = 250;
  double early_exaggeration = 12.0;
  double initial_momentum = 0.5;
  double final_momentum = 0.8;
  // Step size. <= 0 selects scikit-learn's "auto": max(N / early_exaggeration / 4, 50).
  double learning_rate = 0.0;
  // Lower bound of the per-coordinate adaptive gains (delta-bar-delta).
  double min_gain = 0.01;
  // Seed of the initial embedding, N(0, 1e-4^2) per coordinate.
  uint64_t seed = 0;
  // Worker threads for the O(N^2) loops, >= 1.
  int num_threads = 2;
};

// Embeds `points` ([num_points, dim]) in 2-D by exact t-SNE: Gaussian conditional
// affinities on squared Euclidean distances, symmetrised P = (P_j|i + P_i|j) / 2N,
// Student-t (one degree of freedom) Q, KL(P || Q) minimised by gradient descent with
// momentum and gains as scikit-learn's _gradient_descent. Time O(N^2) per iteration
// (every pair's repulsion is computed exactly); P is kept sparse, leaving out entries
// below 1e-12 (scikit-learn floors them at 2.2e-16 instead; the dropped mass is < N^2 *
// 1e-12). Memory: 4 N^2 bytes while P is built (100 MB for N = 5000), then O(nnz(P)). Deterministic
// for a given seed and num_threads (float sums are grouped per thread). Returns [num_points, 2].
// InvalidArgument if num_points < 2, perplexity is not in (0, num_points), a value is
// not finite, or an option is out of range.
absl::StatusOr<Eigen::MatrixXd> Tsne(const Eigen::MatrixXd& points, const TsneOptions& options);

// Fraction of points whose label equals the majority label of their k nearest other
// points (Euclidean; a tied vote goes to the label that reached the winning count first, scanning
// neighbours from the nearest).
// `points`: [num_points, dim]; `labels`: [num_points].
// REQUIRES: labels.size() == points.rows(); 1 <= k < num_points.
double KnnAccuracy(const Eigen::MatrixXd& points, absl::Span<const int> labels, int k);

}  // namespace ctxrl::eval

#endif  // CTXRL_EVAL_REPRESENTATION_H_
