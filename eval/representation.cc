#include "eval/representation.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <thread>
#include <utility>
#include <vector>

#include "Eigen/Core"
#include "Eigen/QR"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/types/span.h"
#include "base/check.h"
#include "base/rng.h"

namespace ctxrl::eval {
namespace {

using RowMajorMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

bool AllFinite(const Eigen::MatrixXd& m) { return m.allFinite(); }

// Runs body(worker) for worker = 0 .. workers-1, on workers-1 extra threads.
void ParallelFor(int workers, const std::function<void(int)>& body) {
  std::vector<std::thread> threads;
  for (int w = 1; w < workers; ++w) threads.emplace_back(body, w);
  body(0);
  for (std::thread& t : threads) t.join();
}

// Conditional affinities p_{j|i} of one point (scikit-learn's
// _binary_search_perplexity): the precision beta is bisected until the entropy of
// p_{.|i} equals log(perplexity). Distances are shifted by their minimum, which
// cancels in the normalisation and keeps exp() from underflowing.
void ConditionalRow(const Eigen::ArrayXd& squared_distances, int self, double perplexity,
                    float* out) {
  constexpr int kMaxSteps = 100;
  constexpr double kTolerance = 1e-5;
  const Eigen::Index n = squared_distances.size();
  Eigen::ArrayXd d = squared_distances;
  d(self) = std::numeric_limits<double>::infinity();
  d -= d.minCoeff();
  d(self) = 0.0;  // its affinity is forced to 0 below
  const double target_entropy = std::log(perplexity);
  double beta = 1.0;
  double beta_min = -std::numeric_limits<double>::infinity();
  double beta_max = std::numeric_limits<double>::infinity();
  Eigen::ArrayXd p(n);
  for (int step = 0; step < kMaxSteps; ++step) {
    p = (-beta * d).exp();
    p(self) = 0.0;
    const double sum = std::max(p.sum(), 1e-8);
    // entropy of the normalised row: log(sum) + beta * E_p[d]
    const double entropy = std::log(sum) + beta * (d * p).sum() / sum;
    const double diff = entropy - target_entropy;
    if (std::abs(diff) <= kTolerance) break;
    if (diff > 0) {
      beta_min = beta;
      beta = std::isinf(beta_max) ? beta * 2.0 : (beta + beta_max) / 2.0;
    } else {
      beta_max = beta;
      beta = std::isinf(beta_min) ? beta / 2.0 : (beta + beta_min) / 2.0;
    }
  }
  p = (-beta * d).exp();
  p(self) = 0.0;
  p /= std::max(p.sum(), 1e-8);
  for (Eigen::Index j = 0; j < n; ++j) out[j] = static_cast<float>(p(j));
  out[self] = 0.0f;
}

// Joint affinities P_ij = (p_{j|i} + p_{i|j}) / 2N, i != j, in compressed sparse rows
// holding both (i, j) and (j, i). Entries below kMinAffinity are left out: scikit-learn
// floors P at 2.2e-16, and the mass dropped here is at most N^2 * 1e-12 (2.5e-5 of
// the total 1 for N = 5000; in practice orders of magnitude less).
struct SparseAffinities {
  std::vector<int64_t> row_start;  // [n + 1]
  std::vector<int> column;         // [nnz]
  std::vector<float> value;        // [nnz]
};

constexpr double kMinAffinity = 1e-12;

SparseAffinities JointAffinities(const Eigen::MatrixXd& points, double perplexity, int workers) {
  const Eigen::Index n = points.rows();
  const Eigen::VectorXd norms = points.rowwise().squaredNorm();
  RowMajorMatrixXf conditional(n, n);
  ParallelFor(workers, [&](int worker) {
    Eigen::ArrayXd d(n);
    for (Eigen::Index i = worker; i < n; i += workers) {
      // |x_i - x_j|^2 = |x_i|^2 + |x_j|^2 - 2 x_i.x_j
      d = (norms.array() + norms(i) - 2.0 * (points * points.row(i).transpose()).array()).max(0.0);
      ConditionalRow(d, static_cast<int>(i), perplexity, conditional.row(i).data());
    }
  });
  const double scale = 1.0 / (2.0 * static_cast<double>(n));
  SparseAffinities p;
  p.row_start.reserve(static_cast<size_t>(n) + 1);
  p.row_start.push_back(0);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      if (j == i) continue;
      const double joint =
          (static_cast<double>(conditional(i, j)) + static_cast<double>(conditional(j, i))) * scale;
      if (joint < kMinAffinity) continue;
      p.column.push_back(static_cast<int>(j));
      p.value.push_back(static_cast<float>(joint));
    }
    p.row_start.push_back(static_cast<int64_t>(p.column.size()));
  }
  return p;
}

// Attraction of the rows of one worker: a_i = sum_j P_ij q_ij (y_i - y_j), with
// q_ij = 1 / (1 + |y_i - y_j|^2). Rows are disjoint across workers.
void Attraction(const float* y_x, const float* y_y, const SparseAffinities& p, int64_t n,
                int worker, int workers, float* a_x, float* a_y) {
  for (int64_t i = worker; i < n; i += workers) {
    const float xi = y_x[i];
    const float yi = y_y[i];
    float sum_x = 0.0f;
    float sum_y = 0.0f;
    const int64_t end = p.row_start[static_cast<size_t>(i) + 1];
#pragma omp simd reduction(+ : sum_x, sum_y)
    for (int64_t k = p.row_start[static_cast<size_t>(i)]; k < end; ++k) {
      const int j = p.column[static_cast<size_t>(k)];
      const float dx = xi - y_x[j];
      const float dy = yi - y_y[j];
      const float w = p.value[static_cast<size_t>(k)] / (1.0f + dx * dx + dy * dy);
      sum_x += w * dx;
      sum_y += w * dy;
    }
    a_x[i] = sum_x;
    a_y[i] = sum_y;
  }
}

// Repulsion r_i = sum_j q_ij^2 (y_i - y_j) and the normaliser Z = sum_{i != j} q_ij over
// the rows of one worker. Every pair i < j is visited once and its force added to both
// ends (Newton's third law), so the O(N^2) part costs one division per pair. `r_x`,
// `r_y` are this worker's own accumulators; returns its share of Z.
double Repulsion(const float* y_x, const float* y_y, int64_t n, int worker, int workers, float* r_x,
                 float* r_y) {
  double z = 0.0;
  for (int64_t i = worker; i < n - 1; i += workers) {
    const float xi = y_x[i];
    const float yi = y_y[i];
    float z_row = 0.0f;
    float sum_x = 0.0f;
    float sum_y = 0.0f;
#pragma omp simd reduction(+ : z_row, sum_x, sum_y)
    for (int64_t j = i + 1; j < n; ++j) {
      const float dx = xi - y_x[j];
      const float dy = yi - y_y[j];
      const float q = 1.0f / (1.0f + dx * dx + dy * dy);
      const float q2 = q * q;
      z_row += q;
      sum_x += q2 * dx;
      sum_y += q2 * dy;
      r_x[j] -= q2 * dx;
      r_y[j] -= q2 * dy;
    }
    r_x[i] += sum_x;
    r_y[i] += sum_y;
    z += static_cast<double>(z_row);
  }
  return 2.0 * z;  // both (i, j) and (j, i)
}

absl::Status ValidateTsneOptions(const TsneOptions& o, Eigen::Index n) {
  if (!(o.perplexity > 0.0 && o.perplexity < static_cast<double>(n))) {
    return absl::InvalidArgumentError(
        absl::StrCat("t-SNE perplexity ", o.perplexity, " must be in (0, num_points = ", n, ")"));
  }
  if (o.iterations < 0 || o.exaggeration_iterations < 0 ||
      o.exaggeration_iterations > o.iterations) {
    return absl::InvalidArgumentError(absl::StrCat(
        "t-SNE iterations ", o.iterations, " and exaggeration_iterations ",
        o.exaggeration_iterations, " must satisfy 0 <= exaggeration_iterations <= iterations"));
  }
  if (!(o.early_exaggeration > 0.0) || !(o.min_gain > 0.0) || o.num_threads < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("t-SNE early_exaggeration ", o.early_exaggeration, ", min_gain ", o.min_gain,
                     " must be > 0 and num_threads ", o.num_threads, " >= 1"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<LinearProbe> LinearProbeR2(const Eigen::MatrixXd& z,
                                          const Eigen::MatrixXd& context) {
  if (z.rows() != context.rows()) {
    return absl::InvalidArgumentError(absl::StrCat("linear probe: z has ", z.rows(),
                                                   " samples but context has ", context.rows()));
  }
  if (z.rows() < 2 || z.cols() == 0 || context.cols() == 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("linear probe needs >= 2 samples and non-empty z and context; got ", z.rows(),
                     " x ", z.cols(), " and ", context.rows(), " x ", context.cols()));
  }
  if (!AllFinite(z) || !AllFinite(context)) {
    return absl::InvalidArgumentError("linear probe: z or context has a non-finite value");
  }
  // centring both sides fits the intercept
  const Eigen::MatrixXd zc = z.rowwise() - z.colwise().mean();
  const Eigen::MatrixXd cc = context.rowwise() - context.colwise().mean();
  const Eigen::MatrixXd weights = zc.completeOrthogonalDecomposition().solve(cc);
  const Eigen::MatrixXd residual = cc - zc * weights;
  LinearProbe probe;
  for (Eigen::Index k = 0; k < context.cols(); ++k) {
    const double ss_res = residual.col(k).squaredNorm();
    const double ss_tot = cc.col(k).squaredNorm();
    double r2;
    if (ss_tot > 0.0) {
      r2 = 1.0 - ss_res / ss_tot;
    } else {
      r2 = ss_res == 0.0 ? 1.0 : 0.0;
    }
    probe.r2_per_output.push_back(r2);
  }
  double sum = 0.0;
  for (double r2 : probe.r2_per_output) sum += r2;
  probe.r2 = sum / static_cast<double>(probe.r2_per_output.size());
  return probe;
}

absl::StatusOr<Eigen::MatrixXd> Tsne(const Eigen::MatrixXd& points, const TsneOptions& options) {
  const Eigen::Index n = points.rows();
  if (n < 2 || points.cols() == 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("t-SNE needs >= 2 points with >= 1 dimension; got ", n, " x ", points.cols()));
  }
  if (!AllFinite(points)) return absl::InvalidArgumentError("t-SNE: a point is not finite");
  if (absl::Status status = ValidateTsneOptions(options, n); !status.ok()) return status;

  const int workers = static_cast<int>(std::min<Eigen::Index>(options.num_threads, n));
  const SparseAffinities joint = JointAffinities(points, options.perplexity, workers);
  const double learning_rate =
      options.learning_rate > 0.0
          ? options.learning_rate
          : std::max(static_cast<double>(n) / options.early_exaggeration / 4.0, 50.0);

  // scikit-learn's random init: N(0, 1e-4^2) per coordinate
  Rng rng(options.seed);
  Eigen::MatrixXd y(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    y(i, 0) = 1e-4 * rng.Normal();
    y(i, 1) = 1e-4 * rng.Normal();
  }
  Eigen::MatrixXd update = Eigen::MatrixXd::Zero(n, 2);
  Eigen::MatrixXd gains = Eigen::MatrixXd::Ones(n, 2);
  Eigen::MatrixXd grad(n, 2);
  Eigen::ArrayXf y_x(n), y_y(n), a_x(n), a_y(n);
  std::vector<Eigen::ArrayXf> r_x(static_cast<size_t>(workers), Eigen::ArrayXf(n));
  std::vector<Eigen::ArrayXf> r_y(static_cast<size_t>(workers), Eigen::ArrayXf(n));
  std::vector<double> z_share(static_cast<size_t>(workers));

  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    const bool early = iteration < options.exaggeration_iterations;
    const double exaggeration = early ? options.early_exaggeration : 1.0;
    const double momentum = early ? options.initial_momentum : options.final_momentum;
    y_x = y.col(0).cast<float>().array();
    y_y = y.col(1).cast<float>().array();
    ParallelFor(workers, [&](int worker) {
      const auto w = static_cast<size_t>(worker);
      r_x[w].setZero();
      r_y[w].setZero();
      Attraction(y_x.data(), y_y.data(), joint, n, worker, workers, a_x.data(), a_y.data());
      z_share[w] =
          Repulsion(y_x.data(), y_y.data(), n, worker, workers, r_x[w].data(), r_y[w].data());
    });
    double z = 0.0;
    for (double share : z_share) z += share;
    // (van der Maaten & Hinton Eq. 5) dC/dy_i = 4 sum_j (exag P_ij - q_ij / Z) q_ij (y_i - y_j)
    grad.col(0) = exaggeration * a_x.cast<double>().matrix();
    grad.col(1) = exaggeration * a_y.cast<double>().matrix();
    for (size_t w = 0; w < r_x.size(); ++w) {
      grad.col(0) -= (r_x[w].cast<double>() / z).matrix();
      grad.col(1) -= (r_y[w].cast<double>() / z).matrix();
    }
    grad *= 4.0;
    // delta-bar-delta gains, then momentum step (scikit-learn's _gradient_descent)
    for (Eigen::Index k = 0; k < grad.size(); ++k) {
      double& gain = gains.data()[k];
      const bool flipped = update.data()[k] * grad.data()[k] < 0.0;
      gain = flipped ? gain + 0.2 : gain * 0.8;
      gain = std::max(gain, options.min_gain);
      update.data()[k] = momentum * update.data()[k] - learning_rate * gain * grad.data()[k];
    }
    y += update;
  }
  return y;
}

double KnnAccuracy(const Eigen::MatrixXd& points, absl::Span<const int> labels, int k) {
  const Eigen::Index n = points.rows();
  CTXRL_CHECK_EQ(static_cast<Eigen::Index>(labels.size()), n) << "one label per point";
  CTXRL_CHECK(k >= 1 && k < n) << "k = " << k << " with " << n << " points";
  const Eigen::VectorXd norms = points.rowwise().squaredNorm();
  int correct = 0;
  std::vector<std::pair<double, Eigen::Index>> order(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::VectorXd d =
        norms.array() + norms(i) - 2.0 * (points * points.row(i).transpose()).array();
    for (Eigen::Index j = 0; j < n; ++j) order[static_cast<size_t>(j)] = {d(j), j};
    order[static_cast<size_t>(i)].first = std::numeric_limits<double>::infinity();
    std::partial_sort(order.begin(), order.begin() + k, order.end());
    // majority vote; a tie goes to the label that reached the winning count first
    std::map<int, int> votes;
    int best_label = labels[static_cast<size_t>(order[0].second)];
    int best_votes = 0;
    for (int r = 0; r < k; ++r) {
      const int label = labels[static_cast<size_t>(order[static_cast<size_t>(r)].second)];
      const int v = ++votes[label];
      if (v > best_votes) {
        best_votes = v;
        best_label = label;
      }
    }
    if (best_label == labels[static_cast<size_t>(i)]) ++correct;
  }
  return static_cast<double>(correct) / static_cast<double>(n);
}

}  // namespace ctxrl::eval
