#include "base/text_proto.h"

#include <vector>

#include "absl/strings/str_cat.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/io/tokenizer.h"
#include "google/protobuf/text_format.h"

namespace ctxrl {
namespace {

// Collects the text parser's complaints instead of logging them.
class ErrorCollector : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    if (!errors_.empty()) absl::StrAppend(&errors_, "; ");
    absl::StrAppend(&errors_, "line ", line + 1, ", column ", column + 1, ": ", message);
  }
  const std::string& errors() const { return errors_; }

 private:
  std::string errors_;
};

}  // namespace

absl::Status ParseTextProto(absl::string_view text, absl::string_view what,
                            google::protobuf::Message* message) {
  return ParseTextProto(text, what, message, nullptr);
}

absl::Status ParseTextProto(absl::string_view text, absl::string_view what,
                            google::protobuf::Message* message,
                            google::protobuf::TextFormat::ParseInfoTree* locations) {
  message->Clear();
  ErrorCollector errors;
  google::protobuf::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  if (locations != nullptr) parser.WriteLocationsTo(locations);
  parser.AllowUnknownField(false);
  if (!parser.ParseFromString(std::string(text), message)) {
    return absl::InvalidArgumentError(absl::StrCat("cannot parse ", what, ": ", errors.errors()));
  }
  return absl::OkStatus();
}

namespace {

// Clears every list of `config` that `overrides` sets, at any depth.
void ClearOverriddenLists(const google::protobuf::Message& overrides,
                          google::protobuf::Message* config) {
  const google::protobuf::Reflection* from = overrides.GetReflection();
  const google::protobuf::Reflection* to = config->GetReflection();
  std::vector<const google::protobuf::FieldDescriptor*> fields;
  from->ListFields(overrides, &fields);
  for (const google::protobuf::FieldDescriptor* field : fields) {
    if (field->is_repeated()) {
      to->ClearField(config, field);
    } else if (field->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_MESSAGE) {
      ClearOverriddenLists(from->GetMessage(overrides, field), to->MutableMessage(config, field));
    }
  }
}

}  // namespace

void MergeOverrides(const google::protobuf::Message& overrides, google::protobuf::Message* config) {
  ClearOverriddenLists(overrides, config);
  config->MergeFrom(overrides);
}

std::string TextProtoString(const google::protobuf::Message& message) {
  std::string text;
  google::protobuf::TextFormat::PrintToString(message, &text);
  return text;
}

}  // namespace ctxrl
