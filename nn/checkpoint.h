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

#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "nn/adam.h"
#include "nn/parameter_set.h"

namespace ctxrl::nn {

// Writes every parameter of `parameters` and the state of each named optimizer to `path`.
// Errors (nothing at `path` changes): the errno of the failing call through
// absl::ErrnoToStatus (e.g. NotFound for a missing directory, ResourceExhausted for a full
// disk, PermissionDenied), naming the file; InvalidArgument for two optimizers with one name.
absl::Status SaveCheckpoint(
    const std::string& path, const ParameterSet& parameters,
    const std::vector<std::pair<std::string, const Adam*>>& optimizers = {});

// Restores what SaveCheckpoint wrote into `parameters` and the named optimizers. Errors, with
// nothing modified:
//   errno-based codes when the file cannot be read;
//   DataLoss when it is not a checkpoint, is truncated or fails its checksum;
//   FailedPrecondition when it does not fit the destination — the message names the first
//     mismatch (a parameter name, a shape, a missing or extra parameter or optimizer).
// Optimizers in the file that are not asked for are ignored; asked-for ones must be present.
absl::Status LoadCheckpoint(const std::string& path, const ParameterSet& parameters,
                            const std::vector<std::pair<std::string, Adam*>>& optimizers = {});

// The bytes of a checkpoint file around `contents` (a serialised nn.Checkpoint, or any bytes):
// the format header and the checksum SaveCheckpoint writes and LoadCheckpoint checks. For
// building files by hand, as the checkpoint fuzzer does.
std::string CheckpointFileBytes(std::string contents);


}  // namespace ctxrl::nn

#endif  // CTXRL_NN_CHECKPOINT_H_
