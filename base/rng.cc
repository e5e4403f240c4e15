#include "base/rng.h"

#include <algorithm>
#include <cmath>

#include "base/check.h"

namespace ctxrl {
namespace {

constexpr uint64_t kGolden = 0x9e3779b97f4a7c15ULL;
constexpr double kTwoPi = 6.283185307179586476925286766559;

}  // namespace

uint64_t MixBits(uint64_t x) {
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

Rng::Rng(uint64_t seed, uint64_t stream)
    : key_(MixBits(MixBits(seed + kGolden) ^ MixBits(stream * 0xd1b54a32d192ed03ULL + 1))) {}

Rng Rng::Fork(uint64_t stream) const {
  return Rng(MixBits(key_ ^ MixBits(stream + 0x2545f4914f6cdd1dULL)), 0, true);
}

uint64_t Rng::NextU64() { return MixBits(key_ + (++counter_) * kGolden); }

double Rng::UniformDouble() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

float Rng::UniformFloat() { return static_cast<float>(NextU64() >> 40) * 0x1.0p-24f; }

double Rng::Uniform(double lo, double hi) {
  CTXRL_CHECK_LE(lo, hi) << "Uniform bounds";
  return lo + (hi - lo) * UniformDouble();
}

double Rng::Normal() {
  // u1 in (0, 1] so that log(u1) is finite
  const double u1 = 1.0 - UniformDouble();
  const double u2 = UniformDouble();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

uint64_t Rng::UniformInt(uint64_t n) {
  CTXRL_CHECK_GT(n, 0u) << "UniformInt needs a non-empty range";
  // Lemire (2019): multiply-shift with rejection of the biased low fraction
  unsigned __int128 m = static_cast<unsigned __int128>(NextU64()) * n;
  uint64_t low = static_cast<uint64_t>(m);
  if (low < n) {
    const uint64_t threshold = (0 - n) % n;
    while (low < threshold) {
      m = static_cast<unsigned __int128>(NextU64()) * n;
      low = static_cast<uint64_t>(m);
    }
  }
  return static_cast<uint64_t>(m >> 64);
}

bool Rng::Bernoulli(double p) { return UniformDouble() < std::clamp(p, 0.0, 1.0); }

std::vector<int> Rng::Permutation(int n) {
  CTXRL_CHECK_GE(n, 0) << "Permutation size";
  std::vector<int> values(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) values[static_cast<size_t>(i)] = i;
  Shuffle(absl::MakeSpan(values));
  return values;
}

void Rng::Shuffle(absl::Span<int> values) {
  for (size_t i = values.size(); i > 1; --i) {
    std::swap(values[i - 1], values[UniformInt(i)]);
  }
}

void Rng::FillUniform(absl::Span<float> out, float lo, float hi) {
  for (float& x : out) x = lo + (hi - lo) * UniformFloat();
}

void Rng::FillNormal(absl::Span<float> out, float mean, float stddev) {
  for (float& x : out) x = mean + stddev * static_cast<float>(Normal());
}

void Rng::FillBernoulli(absl::Span<float> out, double p) {
  for (float& x : out) x = Bernoulli(p) ? 1.0f : 0.0f;
}

}  // namespace ctxrl
