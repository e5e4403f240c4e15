#include "envs/mujoco/internal/mjcf_edit.h"

#include <array>
#include <string>
#include <vector>

#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::envs::mujoco::internal {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::HasSubstr;

constexpr char kXml[] = R"(<mujoco>
  <!-- <geom name="pole" fromto="9 9 9 9 9 9"/> in a comment is ignored -->
  <worldbody>
    <geom name="floor" type="plane" size="1 1 1"/>
    <geomx name="pole" size="7"/>
    <body name="pole">
      <geom name="pole"
            fromto="0 0 0 0 0 1" size='0.045'/>
    </body>
  </worldbody>
</mujoco>)";

TEST(MjcfEditTest, ReadsAnAttributeOfTheNamedElement) {
  ASSERT_OK_AND_ASSIGN(std::string fromto, GetMjcfAttribute(kXml, "geom", "pole", "fromto"));
  EXPECT_EQ(fromto, "0 0 0 0 0 1");
  ASSERT_OK_AND_ASSIGN(std::string size, GetMjcfAttribute(kXml, "geom", "pole", "size"));
  EXPECT_EQ(size, "0.045");
}

TEST(MjcfEditTest, ReplacesOnlyTheNamedElementsAttribute) {
  ASSERT_OK_AND_ASSIGN(std::string edited,
                       SetMjcfAttribute(kXml, "geom", "pole", "fromto", "0 0 0 0 0 2"));
  ASSERT_OK_AND_ASSIGN(std::string fromto, GetMjcfAttribute(edited, "geom", "pole", "fromto"));
  EXPECT_EQ(fromto, "0 0 0 0 0 2");
  EXPECT_THAT(edited, HasSubstr("fromto=\"9 9 9 9 9 9\""));  // the comment is untouched
  EXPECT_THAT(edited, HasSubstr("<geomx name=\"pole\" size=\"7\"/>"));
  EXPECT_EQ(edited.size(), std::string(kXml).size());
}

TEST(MjcfEditTest, AddsAMissingAttribute) {
  ASSERT_OK_AND_ASSIGN(std::string edited,
                       SetMjcfAttribute(kXml, "body", "pole", "pos", "0 0 1.5"));
  EXPECT_THAT(edited, HasSubstr("<body name=\"pole\" pos=\"0 0 1.5\">"));
  ASSERT_OK_AND_ASSIGN(std::string self_closing,
                       SetMjcfAttribute(kXml, "geom", "floor", "rgba", "1 0 0 1"));
  EXPECT_THAT(self_closing, HasSubstr("size=\"1 1 1\" rgba=\"1 0 0 1\"/>"));
}

TEST(MjcfEditTest, MissingElementOrAttributeIsNotFound) {
  EXPECT_THAT(GetMjcfAttribute(kXml, "geom", "cart", "size"),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("cart")));
  EXPECT_THAT(GetMjcfAttribute(kXml, "geom", "floor", "fromto"),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("fromto")));
}

TEST(MjcfEditTest, AmbiguousNameIsInvalidArgument) {
  const std::string twice = "<a><geom name='g' size='1'/><geom name='g' size='2'/></a>";
  EXPECT_THAT(GetMjcfAttribute(twice, "geom", "g", "size"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("2 <geom>")));
}

TEST(MjcfEditTest, ReadsAnAttributeAsNumbers) {
  ASSERT_OK_AND_ASSIGN(std::vector<double> fromto,
                       GetMjcfNumbers(kXml, "geom", "pole", "fromto", 6));
  EXPECT_EQ(fromto, (std::vector<double>{0, 0, 0, 0, 0, 1}));
  ASSERT_OK_AND_ASSIGN(std::vector<double> size, GetMjcfNumbers(kXml, "geom", "pole", "size", 1));
  EXPECT_EQ(size, (std::vector<double>{0.045}));
  EXPECT_THAT(
      GetMjcfNumbers(kXml, "geom", "pole", "size", 2),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("size=\"0.045\" is not 2 numbers")));
  EXPECT_THAT(GetMjcfNumbers(kXml, "geom", "floor", "type", 1),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("plane")));
  EXPECT_THAT(GetMjcfNumbers(kXml, "geom", "floor", "pos", 3),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("pos")));
}

TEST(MjcfEditTest, ReadsAnAttributeAsAnArray) {
  using Fromto = std::array<double, 6>;
  ASSERT_OK_AND_ASSIGN(Fromto fromto, GetMjcfArray<6>(kXml, "geom", "pole", "fromto"));
  EXPECT_EQ(fromto, (Fromto{0, 0, 0, 0, 0, 1}));
  EXPECT_THAT(GetMjcfArray<3>(kXml, "geom", "pole", "fromto"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("is not 3 numbers")));
}

TEST(MjcfEditTest, NumbersRoundTripExactly) {
  EXPECT_EQ(MjcfNumbers({0, -1.5, 2}), "0 -1.5 2");
  const double third = 1.0 / 3.0;
  EXPECT_EQ(std::stod(MjcfNumbers({third})), third);
}

}  // namespace
}  // namespace ctxrl::envs::mujoco::internal
