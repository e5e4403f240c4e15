// Fuzzes the config text of the training CLI (--config_file, --config, the presets, old-format
// texts; base/fuzzing.bzl): ParseRunConfig (either format, then ValidateRunConfig), then
// MakeAgentFactory. Properties: every error has a message; a
// config that validates prints (TextProtoString) to text that parses back to the same config,
// and its agent factory is built or refused with a message.
#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "base/check.h"
#include "base/text_proto.h"
#include "contextual/run_config.h"
#include "contextual/registry.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const absl::StatusOr<ctxrl::contextual::RunConfig> config =
      ctxrl::contextual::ParseRunConfig(text);
  if (!config.ok()) {
    CTXRL_CHECK(!config.status().message().empty()) << "an error without a message";
    return 0;
  }
  const std::string printed = ctxrl::TextProtoString(*config);
  const absl::StatusOr<ctxrl::contextual::RunConfig> reparsed =
      ctxrl::contextual::ParseRunConfig(printed);
  CTXRL_CHECK(reparsed.ok()) << "the printed config does not parse: " << reparsed.status()
                             << "\n" << printed;
  CTXRL_CHECK(reparsed->SerializeAsString() == config->SerializeAsString())
      << "the printed config reads back differently:\n" << printed;
  const auto factory = ctxrl::contextual::MakeAgentFactory(*config);
  if (!factory.ok()) {
    CTXRL_CHECK(!factory.status().message().empty()) << "an error without a message";
  }
  return 0;
}
