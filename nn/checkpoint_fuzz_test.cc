// Fuzzes nn::LoadCheckpoint (base/fuzzing.bzl). The first byte of an input chooses what the rest
// is: odd, a serialised Checkpoint that is given a valid header and checksum (so that inputs
// reach the checks of names, shapes, sizes and optimizer layout); even, the whole file.
// Property: a load that fails changes nothing, parameters and optimizer state alike (checked by
// saving the destination before and after and comparing the bytes).
//
// Seeds (nn/fuzz/checkpoint): text protos encoded with
//   protoc --encode=ctxrl.nn.Checkpoint nn/checkpoint.proto < seed.textproto
// prefixed with the byte 0x01, and one whole file that SaveCheckpoint wrote.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>

#include "base/check.h"
#include "base/file_io.h"
#include "nn/adam.h"
#include "nn/checkpoint.h"
#include "nn/parameter_set.h"
#include "tensor/tensor.h"

namespace {

using ::ctxrl::nn::Adam;
using ::ctxrl::nn::ParameterSet;

// The destination the inputs are loaded into: two parameters and an Adam over them.
struct Destination {
  Destination() {
    parameters.Add("w", ctxrl::tensor::Tensor::Full({2, 3}, 0.5f));
    parameters.Add("b", ctxrl::tensor::Tensor::Full({3}, -1.0f));
    adam = std::make_unique<Adam>(parameters.vars(), ctxrl::nn::AdamOptions());
  }
  ParameterSet parameters;
  std::unique_ptr<Adam> adam;
};

std::string TempPath(const char* what) {
  return (std::filesystem::temp_directory_path() /
          ("checkpoint_fuzz_" + std::to_string(getpid()) + "_" + what))
      .string();
}

std::string Saved(const Destination& d, const std::string& path) {
  CTXRL_CHECK(ctxrl::nn::SaveCheckpoint(path, d.parameters, {{"adam", d.adam.get()}}).ok());
  absl::StatusOr<std::string> bytes = ctxrl::ReadFile(path);
  CTXRL_CHECK(bytes.ok()) << bytes.status();
  return *bytes;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static Destination& destination = *new Destination();
  static const std::string input_path = TempPath("input"), state_path = TempPath("state");
  std::string file(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (data[0] & 1) file = ctxrl::nn::CheckpointFileBytes(std::move(file));
  CTXRL_CHECK(ctxrl::WriteFileAtomically(input_path, file).ok());
  const std::string before = Saved(destination, state_path);
  const absl::Status status = ctxrl::nn::LoadCheckpoint(
      input_path, destination.parameters, {{"adam", destination.adam.get()}});
  if (!status.ok()) {
    CTXRL_CHECK(!status.message().empty()) << "an error without a message";
    CTXRL_CHECK(Saved(destination, state_path) == before)
        << "a failed load changed the destination: " << status;
    return 0;
  }
  // every input starts from the same destination: restore it
  CTXRL_CHECK(ctxrl::WriteFileAtomically(state_path, before).ok());
  CTXRL_CHECK(ctxrl::nn::LoadCheckpoint(state_path, destination.parameters,
                                        {{"adam", destination.adam.get()}})
                  .ok());
  return 0;
}
