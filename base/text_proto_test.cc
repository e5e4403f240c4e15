#include "base/text_proto.h"

#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "google/protobuf/descriptor.pb.h"
#include "gtest/gtest.h"

namespace ctxrl {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::HasSubstr;

// google.protobuf.FileDescriptorProto serves as a test message: singular strings, repeated
// strings and nested messages with lists of their own.
TEST(TextProtoTest, ParsesAndPrintsAndRejectsUnknownFieldsWithTheirPosition) {
  google::protobuf::FileDescriptorProto file;
  ASSERT_OK(ParseTextProto("name: 'a.proto'\ndependency: 'b.proto'", "file", &file));
  EXPECT_EQ(file.name(), "a.proto");
  google::protobuf::FileDescriptorProto again;
  ASSERT_OK(ParseTextProto(TextProtoString(file), "file", &again));
  EXPECT_EQ(again.dependency(0), "b.proto");
  EXPECT_THAT(ParseTextProto("name: 'a'\nnmae: 'b'", "the file", &file),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("cannot parse the file: line 2, column")));
}

TEST(TextProtoTest, OverridesReplaceScalarsAndWholeListsAtAnyDepth) {
  google::protobuf::FileDescriptorProto config, overrides;
  ASSERT_OK(ParseTextProto(R"pb(
    name: "base" package: "keep" dependency: [ "x", "y" ]
    options { java_package: "p" }
    message_type { name: "M" }
  )pb", "config", &config));
  ASSERT_OK(ParseTextProto(R"pb(
    name: "new" dependency: [ "z" ] options { java_outer_classname: "O" }
  )pb", "overrides", &overrides));
  MergeOverrides(overrides, &config);
  EXPECT_EQ(config.name(), "new");
  EXPECT_EQ(config.package(), "keep");
  ASSERT_EQ(config.dependency_size(), 1);  // the list was replaced, not appended to
  EXPECT_EQ(config.dependency(0), "z");
  EXPECT_EQ(config.options().java_package(), "p");  // nested fields merge
  EXPECT_EQ(config.options().java_outer_classname(), "O");
  EXPECT_EQ(config.message_type_size(), 1);  // lists the overrides leave alone stay
}

}  // namespace
}  // namespace ctxrl
