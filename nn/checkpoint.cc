#include "nn/checkpoint.h"

#include <cstdint>
#include <cstring>
#include <set>
#include <string>
#include <utility>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/file_io.h"
#include "base/status_macros.h"
#include "nn/checkpoint.pb.h"
#include "tensor/tensor.h"

namespace ctxrl::nn {
namespace {

constexpr char kFormat[] = "ctxrl.nn.Checkpoint/1";

uint64_t Fnv1a64(absl::string_view bytes) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

void ToProto(const std::string& name, const tensor::Tensor& t, TensorProto* out) {
  out->set_name(name);
  for (int64_t d : t.shape().dims()) out->add_shape(d);
  out->set_data(reinterpret_cast<const char*>(t.data()),
                static_cast<size_t>(t.size()) * sizeof(float));
}

std::string ShapeOf(const TensorProto& t) {
  return absl::StrCat("[", absl::StrJoin(t.shape(), ", "), "]");
}

// Whether `t` holds exactly `shape`'s values; otherwise why not.
absl::Status CheckFits(const TensorProto& t, const tensor::Shape& shape, absl::string_view what,
                       absl::string_view where) {
  bool same = t.shape_size() == shape.rank();
  for (int i = 0; same && i < shape.rank(); ++i) same = t.shape(i) == shape.dim(i);
  if (!same) {
    return absl::FailedPreconditionError(absl::StrCat(what, " has shape ", ShapeOf(t),
                                                      " in the checkpoint but ", shape.ToString(),
                                                      " here", where));
  }
  if (t.data().size() != static_cast<size_t>(shape.num_elements()) * sizeof(float)) {
    return absl::DataLossError(
        absl::StrCat(what, " has ", t.data().size(), " bytes for shape ", shape.ToString(), where));
  }
  return absl::OkStatus();
}

void CopyInto(const TensorProto& t, const tensor::Tensor& destination) {
  std::memcpy(destination.data(), t.data().data(), t.data().size());
}

absl::StatusOr<Checkpoint> ReadCheckpoint(const std::string& path) {
  CTXRL_ASSIGN_OR_RETURN(const std::string bytes, ReadFile(path));
  CheckpointFile file;
  if (!file.ParseFromString(bytes) || file.format() != kFormat) {
    return absl::DataLossError(absl::StrCat("'", path, "' is not a checkpoint (", bytes.size(),
                                            " bytes, no '", kFormat, "' header)"));
  }
  if (Fnv1a64(file.contents()) != file.checksum()) {
    return absl::DataLossError(
        absl::StrCat("checkpoint '", path, "' is corrupted (checksum mismatch)"));
  }
  Checkpoint checkpoint;
  if (!checkpoint.ParseFromString(file.contents())) {
    return absl::DataLossError(absl::StrCat("checkpoint '", path, "' does not parse"));
  }
  return checkpoint;
}

}  // namespace


absl::Status SaveCheckpoint(const std::string& path, const ParameterSet& parameters,
                            const std::vector<std::pair<std::string, const Adam*>>& optimizers) {
  Checkpoint checkpoint;
  for (const ParameterSet::Entry& e : parameters.entries()) {
    ToProto(e.name, e.var.value(), checkpoint.add_parameters());
  }
  std::set<std::string> names;
  for (const auto& [name, adam] : optimizers) {
    if (!names.insert(name).second) {
      return absl::InvalidArgumentError(absl::StrCat("two optimizers named '", name, "'"));
    }
    OptimizerState* state = checkpoint.add_optimizers();
    state->set_name(name);
    for (size_t i = 0; i < adam->state().size(); ++i) {
      const Adam::State& s = adam->state()[i];
      AdamParameterState* p = state->add_parameters();
      const std::string& pname = adam->parameters()[i].name();
      ToProto(pname, s.m, p->mutable_m());
      ToProto(pname, s.v, p->mutable_v());
      p->set_step(s.step);
    }
  }
  std::string contents;
  if (!checkpoint.SerializeToString(&contents)) {
    return absl::InternalError(absl::StrCat("cannot serialise the checkpoint for '", path, "'"));
  }
  return WriteFileAtomically(path, CheckpointFileBytes(std::move(contents)));
}

std::string CheckpointFileBytes(std::string contents) {
  CheckpointFile file;
  file.set_format(kFormat);
  file.set_checksum(Fnv1a64(contents));
  file.set_contents(std::move(contents));
  return file.SerializeAsString();
}

absl::Status LoadCheckpoint(const std::string& path, const ParameterSet& parameters,
                            const std::vector<std::pair<std::string, Adam*>>& optimizers) {
  CTXRL_ASSIGN_OR_RETURN(const Checkpoint checkpoint, ReadCheckpoint(path));
  const std::string where = absl::StrCat(" (checkpoint '", path, "')");
  // validate everything first: nothing is written unless all of it fits
  const auto& entries = parameters.entries();
  for (size_t i = 0; i < entries.size(); ++i) {
    if (i >= static_cast<size_t>(checkpoint.parameters_size())) {
      return absl::FailedPreconditionError(
          absl::StrCat("parameter '", entries[i].name, "' (#", i, ") is missing", where));
    }
    const TensorProto& t = checkpoint.parameters(static_cast<int>(i));
    if (t.name() != entries[i].name) {
      return absl::FailedPreconditionError(absl::StrCat("parameter #", i, " is '", t.name(),
                                                        "' in the checkpoint but '",
                                                        entries[i].name, "' here", where));
    }
    CTXRL_RETURN_IF_ERROR(
        CheckFits(t, entries[i].var.shape(), absl::StrCat("parameter '", t.name(), "'"), where));
  }
  if (static_cast<size_t>(checkpoint.parameters_size()) > entries.size()) {
    return absl::FailedPreconditionError(
        absl::StrCat("the checkpoint has an extra parameter '",
                     checkpoint.parameters(static_cast<int>(entries.size())).name(), "' (#",
                     entries.size(), ")", where));
  }
  std::vector<const OptimizerState*> states;
  for (const auto& [name, adam] : optimizers) {
    const OptimizerState* found = nullptr;
    for (const OptimizerState& s : checkpoint.optimizers()) {
      if (s.name() == name) found = &s;
    }
    if (found == nullptr) {
      return absl::FailedPreconditionError(
          absl::StrCat("optimizer '", name, "' is not in the checkpoint", where));
    }
    if (static_cast<size_t>(found->parameters_size()) != adam->parameters().size()) {
      return absl::FailedPreconditionError(absl::StrCat(
          "optimizer '", name, "' has state for ", found->parameters_size(),
          " parameters in the checkpoint but ", adam->parameters().size(), " here", where));
    }
    for (int i = 0; i < found->parameters_size(); ++i) {
      const AdamParameterState& p = found->parameters(i);
      const tensor::Shape& shape = adam->parameters()[static_cast<size_t>(i)].shape();
      const std::string what = absl::StrCat("optimizer '", name, "' state #", i);
      CTXRL_RETURN_IF_ERROR(CheckFits(p.m(), shape, what, where));
      CTXRL_RETURN_IF_ERROR(CheckFits(p.v(), shape, what, where));
      if (p.step() < 0) {
        return absl::DataLossError(absl::StrCat(what, " has a negative step", where));
      }
    }
    states.push_back(found);
  }
  // then copy
  for (size_t i = 0; i < entries.size(); ++i) {
    CopyInto(checkpoint.parameters(static_cast<int>(i)), entries[i].var.value());
  }
  for (size_t o = 0; o < optimizers.size(); ++o) {
    std::vector<Adam::State>& state = optimizers[o].second->mutable_state();
    for (size_t i = 0; i < state.size(); ++i) {
      const AdamParameterState& p = states[o]->parameters(static_cast<int>(i));
      CopyInto(p.m(), state[i].m);
      CopyInto(p.v(), state[i].v);
      state[i].step = p.step();
    }
  }
  return absl::OkStatus();
}

}  // namespace ctxrl::nn
