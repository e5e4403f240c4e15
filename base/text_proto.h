// File: base/text_proto.h
//
// Protobuf text format for configs and presets: parsing that rejects unknown fields and reports
// the parser's line and column instead of logging them, and printing. Every config parser of
// the project (SacConfig, MethodConfig, RunConfig, sweeps) goes through here.
//
//   CTXRL_RETURN_IF_ERROR(ParseTextProto(text, "SacConfig", &config));
#ifndef CTXRL_BASE_TEXT_PROTO_H_
#define CTXRL_BASE_TEXT_PROTO_H_

#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "google/protobuf/message.h"
#include "google/protobuf/text_format.h"

namespace ctxrl {

// Parses `text` into `message` (cleared first). InvalidArgument "cannot parse <what>: line L,
// column C: <the parser's message>" for malformed text or an unknown field name.
absl::Status ParseTextProto(absl::string_view text, absl::string_view what,
                            google::protobuf::Message* message);
// The same, recording where each field was read in `locations` (for messages about values:
// TextFormat::ParseInfoTree::GetLocation gives a field's line and column, from 0).
absl::Status ParseTextProto(absl::string_view text, absl::string_view what,
                            google::protobuf::Message* message,
                            google::protobuf::TextFormat::ParseInfoTree* locations);

// Merges `overrides` into `config` as a user expects of an override: a set singular field
// replaces the config's, a non-empty list replaces the config's whole list (protobuf's
// MergeFrom would append), and a set message field merges recursively by these rules.
// REQUIRES: both of the same message type.
void MergeOverrides(const google::protobuf::Message& overrides, google::protobuf::Message* config);

// `message` in text format.
std::string TextProtoString(const google::protobuf::Message& message);

}  // namespace ctxrl

#endif  // CTXRL_BASE_TEXT_PROTO_H_
