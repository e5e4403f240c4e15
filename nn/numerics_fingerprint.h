// File: nn/numerics_fingerprint.h
//
// Whether a build computes ctxrl's numbers bit for bit. A fixed small training run touches
// what a build's numeric flags change — products (the GEMM kernels), tanh, exp, log, softplus,
// Adam's square roots and divisions, eager and compiled graphs — and its fingerprint is a hash
// of every bit it produced. ctxrl's own test and the consumer example's (another workspace,
// examples/autodiff_consumer) both compare it with nn/testdata/numerics_fingerprint.txt, which
// holds ctxrl's fingerprint for each instruction set it builds for: a workspace whose flags
// differ from ctxrl's (-O2, another -march, errno math) fails there, not in a result table.
//
//   const absl::Status same = CheckNumericsFingerprint(golden_path);  // OK: ctxrl's bits
#ifndef CTXRL_NN_NUMERICS_FINGERPRINT_H_
#define CTXRL_NN_NUMERICS_FINGERPRINT_H_

#include <string>

#include "absl/status/status.h"

namespace ctxrl::nn {

// The instruction set this translation unit was built for: "x86-64-v4" (AVX-512),
// "x86-64-v3" (AVX2 + FMA), or "other".
std::string BuiltInstructionSet();

// "<instruction set> <digest>": the digest is 16 hex digits of a hash of the run's losses and
// final parameters (an MLP [4, 32, 32, 2] fitted with Adam for 40 steps, half of them eager and
// half compiled). The same on every CPU for one build.
std::string NumericsFingerprint();

// OK if the file at `golden_path` (lines "<instruction set> <digest>"; '#' comments) holds
// this build's NumericsFingerprint(). Errors: NotFound for an unreadable file, or one without a
// line for this instruction set; FailedPrecondition naming both digests when they differ (the
// build's flags differ from ctxrl's: its .bazelrc, "numeric flags").
absl::Status CheckNumericsFingerprint(const std::string& golden_path);

}  // namespace ctxrl::nn

#endif  // CTXRL_NN_NUMERICS_FINGERPRINT_H_
