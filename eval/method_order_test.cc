#include "eval/method_order.h"

#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::eval {
namespace {

using ::testing::ElementsAre;
using ::testing::IsEmpty;

TEST(MethodOrderTest, PaperMethodsComeInTableTwoOrder) {
  EXPECT_THAT(OrderMethods({"DMA*-SH", "DMA*", "DMA-Pearl", "DMA", "DA", "Concat", "Amago", "DR"}),
              ElementsAre("DR", "Amago", "Concat", "DA", "DMA", "DMA-Pearl", "DMA*", "DMA*-SH"));
}

TEST(MethodOrderTest, OtherNamesFollowInNameOrder) {
  EXPECT_THAT(OrderMethods({"Zeta", "DMA*-SH [mask0.4]", "DMA*-SH", "Amago (reduced)", "DR"}),
              ElementsAre("DR", "DMA*-SH", "Amago (reduced)", "DMA*-SH [mask0.4]", "Zeta"));
}

TEST(MethodOrderTest, DropsDuplicates) {
  EXPECT_THAT(OrderMethods({"DMA", "x", "DMA", "x", "DR"}), ElementsAre("DR", "DMA", "x"));
}

TEST(MethodOrderTest, NoMethodsGiveNone) { EXPECT_THAT(OrderMethods({}), IsEmpty()); }

}  // namespace
}  // namespace ctxrl::eval
