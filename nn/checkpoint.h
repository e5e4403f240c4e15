// File: nn/checkpoint.h
//
// Saving and restoring a model's parameters and its optimizers' state, bit for bit, as a
// protobuf file (nn/checkpoint.proto). Writes are atomic: the bytes go to a temporary file
// beside the target, which is fsync'ed and renamed over it (and the directory fsync'ed), so a
// crash leaves either the old checkpoint or the new one. Loads are all-or-nothing: the whole
// file is checked against the destination (names, shapes, sizes, optimizer layout) before a
// single value is written.
//
//   CTXRL_RETURN_IF_ERROR(SaveCheckpoint(path, params, {{"critic", &critic_adam}}));
//   ...
//   CTXRL_RETURN_IF_ERROR(LoadCheckpoint(path, params, {{"critic", &critic_adam}}));
#ifndef CTXRL_NN_CHECKPOINT_H_
#define CTXRL_NN_CHECKPOINT_H_

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "base/rng.h"
#include "nn/adam.h"
#include "nn/parameter_set.h"

namespace ctxrl::nn {

// Everything a model checkpoint holds, by pointer: SaveCheckpoint reads through them,
// LoadCheckpoint writes through them. Besides parameters and optimizers, a model whose future
// depends on random streams, counters or other values (SAC's noise streams and update count,
// an exploration schedule) names them here, so that a restored model continues bit for bit.
// Names must be unique within each list.
struct CheckpointContents {
  const ParameterSet* parameters = nullptr;  // required
  std::vector<std::pair<std::string, Adam*>> optimizers;
  std::vector<std::pair<std::string, Rng*>> streams;
  std::vector<std::pair<std::string, int64_t*>> counters;
  std::vector<std::pair<std::string, std::vector<double>*>> values;
};

// The checkpoint file's bytes for `contents` (header, checksum, serialised nn.Checkpoint).
// InvalidArgument for two entries of one list with one name.
absl::StatusOr<std::string> SerializeCheckpoint(const CheckpointContents& contents);

// Restores what SerializeCheckpoint produced into `contents`, all or nothing. `where` names the
// source in errors ("checkpoint 'x.ckpt'"). Errors, with nothing modified:
//   DataLoss when the bytes are not a checkpoint, are truncated or fail their checksum;
//   FailedPrecondition when they do not fit the destination — the message names the first
//     mismatch (a parameter name, a shape, a missing or extra parameter, a missing optimizer,
//     stream, counter or values entry).
// A values entry takes the saved length (it is data, like a per-instance schedule, not a shape).
// Entries in the bytes that are not asked for are ignored, except parameters (all must match).
absl::Status RestoreCheckpoint(absl::string_view bytes, absl::string_view where,
                               const CheckpointContents& contents);

// SerializeCheckpoint written atomically to `path`. Errors (nothing at `path` changes): the
// errno of the failing call through absl::ErrnoToStatus (e.g. NotFound for a missing
// directory, ResourceExhausted for a full disk, PermissionDenied), naming the file;
// SerializeCheckpoint's.
absl::Status SaveCheckpoint(const std::string& path, const CheckpointContents& contents);
// RestoreCheckpoint from the file at `path`; errno-based codes when it cannot be read.
absl::Status LoadCheckpoint(const std::string& path, const CheckpointContents& contents);

// The same for parameters and optimizers only.
absl::Status SaveCheckpoint(
    const std::string& path, const ParameterSet& parameters,
    const std::vector<std::pair<std::string, const Adam*>>& optimizers = {});
absl::Status LoadCheckpoint(const std::string& path, const ParameterSet& parameters,
                            const std::vector<std::pair<std::string, Adam*>>& optimizers = {});

// The bytes of a checkpoint file around `contents` (a serialised nn.Checkpoint, or any bytes):
// the format header and the checksum SaveCheckpoint writes and LoadCheckpoint checks. For
// building files by hand, as the checkpoint fuzzer does.
std::string CheckpointFileBytes(std::string contents);


}  // namespace ctxrl::nn

#endif  // CTXRL_NN_CHECKPOINT_H_
