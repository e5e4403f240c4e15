#include "nn/numerics_fingerprint.h"

#include <cstdint>
#include <cstring>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "autodiff/ops/ops.h"
#include "autodiff/var.h"
#include "base/file_io.h"
#include "base/rng.h"
#include "nn/adam.h"
#include "nn/loss_step.h"
#include "nn/mlp.h"
#include "tensor/random.h"
#include "tensor/tensor.h"

namespace ctxrl::nn {
namespace {

using autodiff::Var;
using tensor::Tensor;

// FNV-1a over 32-bit words.
class Digest {
 public:
  void Add(float value) {
    uint32_t bits;
    std::memcpy(&bits, &value, sizeof(bits));
    for (int byte = 0; byte < 4; ++byte) {
      hash_ = (hash_ ^ ((bits >> (8 * byte)) & 0xffu)) * 0x100000001b3ull;
    }
  }
  std::string Hex() const { return absl::StrCat(absl::Hex(hash_, absl::kZeroPad16)); }

 private:
  uint64_t hash_ = 0xcbf29ce484222325ull;
};

}  // namespace

std::string BuiltInstructionSet() {
#if defined(__AVX512F__)
  return "x86-64-v4";
#elif defined(__AVX2__) && defined(__FMA__)
  return "x86-64-v3";
#else
  return "other";
#endif
}

std::string NumericsFingerprint() {
  Rng rng(2026);
  const Mlp net({4, 32, 32, 2}, rng, Activation::kTanh);
  Adam adam(net.parameters().vars(), AdamOptions{});
  // a regression through exp and log, and a softplus term: the transcendental kernels
  const auto loss = [&net](const std::vector<Var>& in) {
    const Var y = net.Forward(in[0]);
    const Var fit = autodiff::Mse(autodiff::Log(autodiff::AddScalar(autodiff::Exp(y), 1.0)), in[1]);
    return std::vector<Var>{fit + autodiff::MulScalar(autodiff::Mean(autodiff::Softplus(y)), 0.01)};
  };
  LossStep eager(loss, /*compiled=*/false), compiled(loss, /*compiled=*/true);
  Digest digest;
  for (int step = 0; step < 40; ++step) {
    const Tensor x = tensor::RandomNormal<float>({64, 4}, rng);
    Tensor target = Tensor::Empty({64, 2});
    for (int64_t i = 0; i < 64; ++i) {
      target.at(i, 0) = x.at(i, 0) * x.at(i, 1) + 1.0f;
      target.at(i, 1) = x.at(i, 2) > x.at(i, 3) ? 2.0f : 0.5f;
    }
    LossStep& run = step < 20 ? eager : compiled;
    digest.Add(static_cast<float>(run.Evaluate({x, target})[0]));
    run.Apply(adam);
  }
  for (const auto& entry : net.parameters().entries()) {
    const Tensor& value = entry.var.value();
    for (int64_t i = 0; i < value.size(); ++i) digest.Add(value.data()[i]);
  }
  return absl::StrCat(BuiltInstructionSet(), " ", digest.Hex());
}

absl::Status CheckNumericsFingerprint(const std::string& golden_path) {
  absl::StatusOr<std::string> golden = ReadFile(golden_path);
  if (!golden.ok()) {
    return absl::NotFoundError(
        absl::StrCat("numerics fingerprint: ", golden.status().message()));
  }
  const std::string mine = NumericsFingerprint();
  const std::string isa = BuiltInstructionSet();
  for (absl::string_view line : absl::StrSplit(*golden, '\n')) {
    line = absl::StripAsciiWhitespace(line);
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> fields = absl::StrSplit(line, ' ', absl::SkipEmpty());
    if (fields.size() != 2 || fields[0] != isa) continue;
    if (absl::StrCat(fields[0], " ", fields[1]) == mine) return absl::OkStatus();
    return absl::FailedPreconditionError(absl::StrCat(
        "this build computes other numbers than ctxrl's own: its ", isa, " fingerprint is ",
        mine.substr(isa.size() + 1), ", ctxrl's is ", fields[1], " (", golden_path,
        "); build with ctxrl's numeric flags (its .bazelrc)"));
  }
  return absl::NotFoundError(absl::StrCat("numerics fingerprint: ", golden_path,
                                          " has no line for instruction set ", isa));
}

}  // namespace ctxrl::nn
