#include "nn/checkpoint.h"

#include <cstdint>
#include <cstring>
#include <set>
#include <string>
#include <utility>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/check.h"
#include "base/checksummed_file.h"
#include "base/file_io.h"
#include "base/status_macros.h"
#include "nn/checkpoint.pb.h"
#include "tensor/tensor.h"

namespace ctxrl::nn {
namespace {

constexpr char kFormat[] = "ctxrl.nn.Checkpoint/1";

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

absl::StatusOr<Checkpoint> ParseCheckpoint(absl::string_view bytes, absl::string_view where) {
  CheckpointFile file;
  if (!file.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())) ||
      file.format() != kFormat) {
    return absl::DataLossError(absl::StrCat(where, " holds no checkpoint (", bytes.size(),
                                            " bytes, no '", kFormat, "' header)"));
  }
  if (Fnv1a64(file.contents()) != file.checksum()) {
    return absl::DataLossError(absl::StrCat(where, " is corrupted (checksum mismatch)"));
  }
  Checkpoint checkpoint;
  if (!checkpoint.ParseFromString(file.contents())) {
    return absl::DataLossError(absl::StrCat(where, " does not parse"));
  }
  return checkpoint;
}

// InvalidArgument if two entries of `list` share a name.
template <typename T>
absl::Status CheckUniqueNames(const std::vector<std::pair<std::string, T>>& list,
                              absl::string_view kind) {
  std::set<std::string> names;
  for (const auto& entry : list) {
    if (!names.insert(entry.first).second) {
      return absl::InvalidArgumentError(absl::StrCat("two ", kind, " named '", entry.first, "'"));
    }
  }
  return absl::OkStatus();
}

// The entry of `entries` (a repeated proto field of messages with a name) called `name`, or
// FailedPrecondition naming what is missing.
template <typename Repeated>
absl::StatusOr<const typename Repeated::value_type*> Find(const Repeated& entries,
                                                          const std::string& name,
                                                          absl::string_view kind,
                                                          absl::string_view where) {
  for (const auto& entry : entries) {
    if (entry.name() == name) return &entry;
  }
  return absl::FailedPreconditionError(
      absl::StrCat(kind, " '", name, "' is not in the checkpoint (", where, ")"));
}

}  // namespace

absl::StatusOr<std::string> SerializeCheckpoint(const CheckpointContents& contents) {
  CTXRL_CHECK(contents.parameters != nullptr) << "CheckpointContents.parameters is null";
  CTXRL_RETURN_IF_ERROR(CheckUniqueNames(contents.optimizers, "optimizers"));
  CTXRL_RETURN_IF_ERROR(CheckUniqueNames(contents.streams, "streams"));
  CTXRL_RETURN_IF_ERROR(CheckUniqueNames(contents.counters, "counters"));
  CTXRL_RETURN_IF_ERROR(CheckUniqueNames(contents.values, "values entries"));
  Checkpoint checkpoint;
  for (const ParameterSet::Entry& e : contents.parameters->entries()) {
    ToProto(e.name, e.var.value(), checkpoint.add_parameters());
  }
  for (const auto& [name, adam] : contents.optimizers) {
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
  for (const auto& [name, rng] : contents.streams) {
    StreamState* state = checkpoint.add_streams();
    state->set_name(name);
    state->set_key(rng->key());
    state->set_counter(rng->counter());
  }
  for (const auto& [name, value] : contents.counters) {
    CounterState* state = checkpoint.add_counters();
    state->set_name(name);
    state->set_value(*value);
  }
  for (const auto& [name, values] : contents.values) {
    ValuesState* state = checkpoint.add_values();
    state->set_name(name);
    state->mutable_values()->Add(values->begin(), values->end());
  }
  std::string serialized;
  if (!checkpoint.SerializeToString(&serialized)) {
    return absl::InternalError("cannot serialise the checkpoint");
  }
  return CheckpointFileBytes(std::move(serialized));
}

std::string CheckpointFileBytes(std::string contents) {
  CheckpointFile file;
  file.set_format(kFormat);
  file.set_checksum(Fnv1a64(contents));
  file.set_contents(std::move(contents));
  return file.SerializeAsString();
}

absl::Status RestoreCheckpoint(absl::string_view bytes, absl::string_view where_name,
                               const CheckpointContents& contents) {
  CTXRL_CHECK(contents.parameters != nullptr) << "CheckpointContents.parameters is null";
  CTXRL_ASSIGN_OR_RETURN(const Checkpoint checkpoint, ParseCheckpoint(bytes, where_name));
  const std::string where = absl::StrCat(" (", where_name, ")");
  // validate everything first: nothing is written unless all of it fits
  const auto& entries = contents.parameters->entries();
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
  for (const auto& [name, adam] : contents.optimizers) {
    CTXRL_ASSIGN_OR_RETURN(const OptimizerState* found,
                           Find(checkpoint.optimizers(), name, "optimizer", where_name));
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
  std::vector<const StreamState*> streams;
  for (const auto& [name, rng] : contents.streams) {
    CTXRL_ASSIGN_OR_RETURN(streams.emplace_back(),
                           Find(checkpoint.streams(), name, "stream", where_name));
  }
  std::vector<const CounterState*> counters;
  for (const auto& [name, value] : contents.counters) {
    CTXRL_ASSIGN_OR_RETURN(counters.emplace_back(),
                           Find(checkpoint.counters(), name, "counter", where_name));
  }
  std::vector<const ValuesState*> values;
  for (const auto& [name, destination] : contents.values) {  // resized to the saved length
    CTXRL_ASSIGN_OR_RETURN(values.emplace_back(),
                           Find(checkpoint.values(), name, "values entry", where_name));
  }
  // then copy
  for (size_t i = 0; i < entries.size(); ++i) {
    CopyInto(checkpoint.parameters(static_cast<int>(i)), entries[i].var.value());
  }
  for (size_t o = 0; o < contents.optimizers.size(); ++o) {
    std::vector<Adam::State>& state = contents.optimizers[o].second->mutable_state();
    for (size_t i = 0; i < state.size(); ++i) {
      const AdamParameterState& p = states[o]->parameters(static_cast<int>(i));
      CopyInto(p.m(), state[i].m);
      CopyInto(p.v(), state[i].v);
      state[i].step = p.step();
    }
  }
  for (size_t i = 0; i < streams.size(); ++i) {
    *contents.streams[i].second = Rng::FromState(streams[i]->key(), streams[i]->counter());
  }
  for (size_t i = 0; i < counters.size(); ++i) *contents.counters[i].second = counters[i]->value();
  for (size_t i = 0; i < values.size(); ++i) {
    contents.values[i].second->assign(values[i]->values().begin(), values[i]->values().end());
  }
  return absl::OkStatus();
}

absl::Status SaveCheckpoint(const std::string& path, const CheckpointContents& contents) {
  absl::StatusOr<std::string> bytes = SerializeCheckpoint(contents);
  if (!bytes.ok()) {
    return absl::Status(bytes.status().code(),
                        absl::StrCat(bytes.status().message(), " (checkpoint '", path, "')"));
  }
  return WriteFileAtomically(path, *bytes);
}

absl::Status LoadCheckpoint(const std::string& path, const CheckpointContents& contents) {
  CTXRL_ASSIGN_OR_RETURN(const std::string bytes, ReadFile(path));
  return RestoreCheckpoint(bytes, absl::StrCat("checkpoint '", path, "'"), contents);
}

absl::Status SaveCheckpoint(const std::string& path, const ParameterSet& parameters,
                            const std::vector<std::pair<std::string, const Adam*>>& optimizers) {
  CheckpointContents contents;
  contents.parameters = &parameters;
  // Serialisation only reads through these pointers.
  for (const auto& [name, adam] : optimizers) {
    contents.optimizers.emplace_back(name, const_cast<Adam*>(adam));
  }
  return SaveCheckpoint(path, contents);
}

absl::Status LoadCheckpoint(const std::string& path, const ParameterSet& parameters,
                            const std::vector<std::pair<std::string, Adam*>>& optimizers) {
  CheckpointContents contents;
  contents.parameters = &parameters;
  contents.optimizers = optimizers;
  return LoadCheckpoint(path, contents);
}

}  // namespace ctxrl::nn
