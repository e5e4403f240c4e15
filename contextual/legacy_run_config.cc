#include "contextual/legacy_run_config.h"

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "base/check.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/message.h"

namespace ctxrl::contextual {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

// Where each field of the old SacConfig went: the learner's to method.sac, the rest to the
// trainer's three messages (rl/trainer_config.proto).
constexpr const char* kLearnerFields[] = {
    "hidden_sizes",  "log_std_min",         "log_std_max",         "discount",
    "tau",           "target_network_frequency", "policy_frequency", "autotune_alpha",
    "initial_log_alpha", "fixed_alpha",     "target_entropy",      "actor_learning_rate",
    "critic_learning_rate", "alpha_learning_rate"};
constexpr std::pair<const char*, const char*> kTrainerFields[] = {
    {"num_train_envs", "schedule.num_train_envs"},
    {"buffer_capacity", "schedule.buffer_capacity"},
    {"batch_per_context", "schedule.batch_per_context"},
    {"learning_starts", "schedule.learning_starts"},
    {"total_steps", "schedule.total_steps"},
    {"context_warm_up", "schedule.context_warm_up"},
    {"terminal_on_truncation", "schedule.terminal_on_truncation"},
    {"eval_every", "evaluation.every"},
    {"eval_episodes", "evaluation.episodes"},
    {"eval_side_by_side", "evaluation.side_by_side"},
    {"representation_stride", "evaluation.representation_stride"},
    {"env_threads", "execution.env_threads"},
    {"compiled_updates", "execution.compiled_updates"},
    {"gemm_threads", "execution.gemm_threads"},
    {"diagnostics_every", "execution.diagnostics_every"}};
constexpr std::pair<const char*, const char*> kMethodFields[] = {
    {"name", "name"},
    {"amago", "amago"},
    {"context_scaling", "method.context_scaling"},
    {"adapter", "method.adapter"},
    {"encoder", "method.encoder"},
    {"dynamics", "method.dynamics"},
    {"context_use", "method.context_use"}};

std::vector<MovedField> MakeMovedFields() {
  std::vector<MovedField> moved;
  for (const char* field : kLearnerFields) {
    moved.push_back({absl::StrCat("sac.", field), absl::StrCat("method.sac.", field)});
  }
  for (const auto& [from, to] : kTrainerFields) moved.push_back({absl::StrCat("sac.", from), to});
  for (const auto& [from, to] : kMethodFields) {
    moved.push_back({absl::StrCat("method.", from), to});
  }
  return moved;
}

// The field `path` names below `message`'s type ("a.b.c"), the messages on the way created in
// `message` when `message` is non-const. REQUIRES (a programming error in the table otherwise):
// every component exists.
const FieldDescriptor* Resolve(Message* message, absl::string_view path, Message** holder) {
  const std::vector<std::string> parts = absl::StrSplit(path, '.');
  Message* at = message;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    const FieldDescriptor* field = at->GetDescriptor()->FindFieldByName(parts[i]);
    CTXRL_CHECK(field != nullptr) << "no field '" << parts[i] << "' in " << at->GetTypeName();
    at = at->GetReflection()->MutableMessage(at, field);
  }
  const FieldDescriptor* field = at->GetDescriptor()->FindFieldByName(parts.back());
  CTXRL_CHECK(field != nullptr) << "no field '" << parts.back() << "' in " << at->GetTypeName();
  *holder = at;
  return field;
}

// Copies `from_field` of `from` into `to_field` of `to`: the same type, and for messages the
// same message type (the submessages did not change).
void CopyField(const Message& from, const FieldDescriptor* from_field, Message* to,
               const FieldDescriptor* to_field) {
  CTXRL_CHECK(from_field->cpp_type() == to_field->cpp_type() &&
              from_field->is_repeated() == to_field->is_repeated())
      << from_field->full_name() << " and " << to_field->full_name() << " differ in type";
  const Reflection* in = from.GetReflection();
  const Reflection* out = to->GetReflection();
  const int n = from_field->is_repeated() ? in->FieldSize(from, from_field) : 1;
  for (int i = 0; i < n; ++i) {
    const bool list = from_field->is_repeated();
    switch (from_field->cpp_type()) {
#define CTXRL_COPY(CPPTYPE, Name)                                                  \
  case FieldDescriptor::CPPTYPE:                                                   \
    if (list) {                                                                    \
      out->Add##Name(to, to_field, in->GetRepeated##Name(from, from_field, i));    \
    } else {                                                                       \
      out->Set##Name(to, to_field, in->Get##Name(from, from_field));               \
    }                                                                              \
    break;
      CTXRL_COPY(CPPTYPE_INT32, Int32)
      CTXRL_COPY(CPPTYPE_INT64, Int64)
      CTXRL_COPY(CPPTYPE_UINT32, UInt32)
      CTXRL_COPY(CPPTYPE_UINT64, UInt64)
      CTXRL_COPY(CPPTYPE_DOUBLE, Double)
      CTXRL_COPY(CPPTYPE_FLOAT, Float)
      CTXRL_COPY(CPPTYPE_BOOL, Bool)
      CTXRL_COPY(CPPTYPE_STRING, String)
      CTXRL_COPY(CPPTYPE_ENUM, EnumValue)
#undef CTXRL_COPY
      case FieldDescriptor::CPPTYPE_MESSAGE:
        CTXRL_CHECK(from_field->message_type() == to_field->message_type())
            << from_field->full_name() << " and " << to_field->full_name() << " differ in type";
        if (list) {
          out->AddMessage(to, to_field)->CopyFrom(in->GetRepeatedMessage(from, from_field, i));
        } else {
          out->MutableMessage(to, to_field)->CopyFrom(in->GetMessage(from, from_field));
        }
        break;
    }
  }
}

bool IsSet(const Message& message, const FieldDescriptor* field) {
  const Reflection* reflection = message.GetReflection();
  return field->is_repeated() ? reflection->FieldSize(message, field) > 0
                              : reflection->HasField(message, field);
}

// The part of `legacy` that an old path's first component names.
const Message* OldPart(const LegacyRunConfig& legacy, absl::string_view path) {
  if (absl::StartsWith(path, "sac.")) return legacy.has_sac() ? &legacy.sac() : nullptr;
  return legacy.has_method() ? &legacy.method() : nullptr;
}

}  // namespace

const std::vector<MovedField>& MovedFields() {
  static const std::vector<MovedField>* const moved = new std::vector<MovedField>(MakeMovedFields());
  return *moved;
}

absl::StatusOr<RunConfig> ConvertLegacyRunConfig(const LegacyRunConfig& legacy) {
  const bool amago = legacy.method().has_amago();
  RunConfig config;
  for (const MovedField& moved : MovedFields()) {
    const Message* part = OldPart(legacy, moved.old_path);
    if (part == nullptr) continue;
    const absl::string_view old_name = absl::StripPrefix(
        absl::StripPrefix(moved.old_path, "sac."), "method.");
    const FieldDescriptor* from = part->GetDescriptor()->FindFieldByName(std::string(old_name));
    CTXRL_CHECK(from != nullptr) << "no field '" << moved.old_path << "' in LegacyRunConfig";
    if (!IsSet(*part, from)) continue;
    if (amago && absl::StartsWith(moved.new_path, "method.")) {
      return absl::InvalidArgumentError(absl::StrCat(
          moved.old_path, " is set in an Amago config (method { amago { } }), which has no SAC "
          "learner: the old format ignored it; remove it"));
    }
    Message* holder = nullptr;
    const FieldDescriptor* to = Resolve(&config, moved.new_path, &holder);
    CopyField(*part, from, holder, to);
  }
  return config;
}

UnknownField UnknownFieldOf(absl::string_view parse_error) {
  // protobuf's words: Message type "ctxrl.contextual.RunConfig" has no field named "sac".
  constexpr absl::string_view kType = "Message type \"", kField = "has no field named \"";
  const size_t type_at = parse_error.find(kType), field_at = parse_error.find(kField);
  if (type_at == absl::string_view::npos || field_at == absl::string_view::npos) return {};
  const absl::string_view type_rest = parse_error.substr(type_at + kType.size());
  const absl::string_view field_rest = parse_error.substr(field_at + kField.size());
  return {std::string(type_rest.substr(0, type_rest.find('"'))),
          std::string(field_rest.substr(0, field_rest.find('"')))};
}

std::string MovedFieldHint(absl::string_view parse_error) {
  const auto [type, field] = UnknownFieldOf(parse_error);
  if (field.empty()) return "";
  const std::string where = " (a text wholly in the old format is converted; "
                            "docs/experiments.md, \"Config format\")";
  if (type == "ctxrl.contextual.RunConfig" && field == "sac") {
    return absl::StrCat("`sac { ... }` is the old format: its fields are now in `schedule`, "
                        "`evaluation`, `execution` and `method.sac`", where);
  }
  // a bare old field where the RunConfig, the method or its learner is read
  std::string prefix;
  if (type == "ctxrl.contextual.RunConfig" || type == "ctxrl.rl.SacConfig") prefix = "sac.";
  if (type == "ctxrl.contextual.MethodConfig") prefix = "method.";
  if (prefix.empty()) return "";
  for (const MovedField& moved : MovedFields()) {
    if (moved.old_path == prefix + field ||
        (prefix == "method." && moved.old_path == "sac." + field)) {
      return absl::StrCat("`", moved.old_path, "` is `", moved.new_path, "` now", where);
    }
  }
  return "";
}

}  // namespace ctxrl::contextual
