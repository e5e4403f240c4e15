#include "envs/env.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "base/check.h"

namespace ctxrl::envs {

double Context::Get(const std::string& name, double fallback) const {
  for (const auto& [key, value] : values) {
    if (key == name) return value;
  }
  return fallback;
}

std::string Context::ToString() const {
  std::vector<std::string> parts;
  for (const auto& [key, value] : values) {
    // shortest text that parses back to the same double (StrCat keeps only 6 digits)
    char buffer[32];
    const std::to_chars_result end = std::to_chars(buffer, buffer + sizeof buffer, value);
    parts.push_back(absl::StrCat(key, "=", absl::string_view(buffer, end.ptr - buffer)));
  }
  return absl::StrJoin(parts, ",");
}

absl::StatusOr<Context> ParseContext(const std::string& text) {
  Context context;
  if (absl::StripAsciiWhitespace(text).empty()) return context;
  for (absl::string_view part : absl::StrSplit(text, ',')) {
    std::vector<std::string> kv = absl::StrSplit(part, '=');
    double value = 0.0;
    if (kv.size() != 2 || absl::StripAsciiWhitespace(kv[0]).empty() ||
        !absl::SimpleAtod(absl::StripAsciiWhitespace(kv[1]), &value)) {
      return absl::InvalidArgumentError(
          absl::StrCat("malformed context entry '", part, "' in '", text,
                       "'; expected name=value pairs separated by commas"));
    }
    context.values.emplace_back(std::string(absl::StripAsciiWhitespace(kv[0])), value);
  }
  return context;
}

absl::Status ValidateContext(const EnvSpec& spec, const Context& context) {
  for (size_t i = 0; i < context.values.size(); ++i) {
    const auto& [key, value] = context.values[i];
    for (size_t j = 0; j < i; ++j) {
      if (context.values[j].first == key) {
        return absl::InvalidArgumentError(absl::StrCat("context key '", key, "' for ", spec.name,
                                                       " is given twice in '", context.ToString(),
                                                       "'"));
      }
    }
    const ContextParameter* parameter = nullptr;
    for (const ContextParameter& p : spec.context_parameters) {
      if (p.name == key) parameter = &p;
    }
    if (parameter == nullptr) {
      std::vector<std::string> known;
      for (const ContextParameter& p : spec.context_parameters) known.push_back(p.name);
      return absl::InvalidArgumentError(absl::StrCat("unknown context key '", key, "' for ",
                                                     spec.name,
                                                     "; known: ", absl::StrJoin(known, ", ")));
    }
    if (!parameter->allowed_values.empty()) {
      bool allowed = false;
      for (double v : parameter->allowed_values) allowed |= (v == value);
      if (!allowed) {
        return absl::InvalidArgumentError(
            absl::StrCat("context ", key, "=", value, " for ", spec.name, " must be one of {",
                         absl::StrJoin(parameter->allowed_values, ", "), "}"));
      }
      continue;
    }
    const bool below =
        parameter->min_exclusive ? value <= parameter->min_value : value < parameter->min_value;
    if (!std::isfinite(value) || below || value > parameter->max_value) {
      return absl::InvalidArgumentError(
          absl::StrCat("context ", key, "=", value, " for ", spec.name, " is outside its domain ",
                       parameter->min_exclusive || std::isinf(parameter->min_value) ? "(" : "[",
                       parameter->min_value, ", ", parameter->max_value,
                       std::isinf(parameter->max_value) ? ")" : "]"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<Context> CompleteContext(const EnvSpec& spec, const Context& context) {
  if (absl::Status status = ValidateContext(spec, context); !status.ok()) return status;
  Context complete;
  for (const ContextParameter& p : spec.context_parameters) {
    complete.values.emplace_back(p.name, context.Get(p.name, p.default_value));
  }
  return complete;
}

absl::Status ValidateAction(const EnvSpec& spec, absl::Span<const double> action) {
  if (action.size() != static_cast<size_t>(spec.action.dim)) {
    return absl::InvalidArgumentError(absl::StrCat("action for ", spec.name, " has ", action.size(),
                                                   " elements; expected ", spec.action.dim));
  }
  for (size_t i = 0; i < action.size(); ++i) {
    if (!std::isfinite(action[i])) {
      return absl::InvalidArgumentError(
          absl::StrCat("action[", i, "] = ", action[i], " for ", spec.name, " is not finite"));
    }
  }
  return absl::OkStatus();
}

void ClipToBounds(const BoundedSpec& bounds, absl::Span<const double> values,
                  absl::Span<double> out) {
  CTXRL_CHECK_EQ(values.size(), static_cast<size_t>(bounds.dim)) << "ClipToBounds values";
  CTXRL_CHECK_EQ(out.size(), static_cast<size_t>(bounds.dim)) << "ClipToBounds out";
  for (size_t i = 0; i < values.size(); ++i) {
    out[i] = std::clamp(values[i], bounds.minimum[i], bounds.maximum[i]);
  }
}

const char* StepTypeName(StepType type) {
  switch (type) {
    case StepType::kFirst:
      return "first";
    case StepType::kMid:
      return "mid";
    case StepType::kLast:
      return "last";
  }
  return "unknown";
}

}  // namespace ctxrl::envs
