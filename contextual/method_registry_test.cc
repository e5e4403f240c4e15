// The registration API alone: this test links no method, so the registry holds exactly the
// registrations below.
#include "contextual/method_registry.h"

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "contextual/method_config.pb.h"
#include "contextual/run_config.pb.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "rl/agent.h"
#include "rl/context_method.h"

namespace ctxrl::contextual {
namespace {

using ::testing::ElementsAre;

absl::StatusOr<std::unique_ptr<rl::ContextMethod>> MakeNoContext(const MethodConfig&,
                                                                 const rl::MethodEnvironment&,
                                                                 const std::string&) {
  return std::make_unique<rl::NoContextMethod>();
}

absl::StatusOr<rl::AgentFactory> MakeNoAgent(const RunConfig&, const std::string&) {
  return rl::AgentFactory();
}

// out of order on purpose: the registry orders them
const MethodRegistration kZeta("zeta", "Zeta", /*table_column=*/0, &MakeNoContext);
const MethodRegistration kThird("third", "Third", /*table_column=*/3, &MakeNoContext);
const MethodRegistration kAlpha("alpha", "Alpha", /*table_column=*/0, &MakeNoContext);
const MethodRegistration kFirst("first", "First", /*table_column=*/1, &MakeNoContext);
const MethodRegistration kSecondB("second_b", "Second (b)", /*table_column=*/2, &MakeNoAgent);
const MethodRegistration kSecondA("second_a", "Second (a)", /*table_column=*/2, &MakeNoAgent);

std::vector<std::string> Names() {
  std::vector<std::string> names;
  for (const RegisteredMethod* method : RegisteredMethods()) names.push_back(method->name);
  return names;
}

TEST(MethodRegistryTest, ListsByTableColumnThenMethodsOutsideThePaperTiesByName) {
  EXPECT_THAT(Names(), ElementsAre("first", "second_a", "second_b", "third", "alpha", "zeta"));
}

TEST(MethodRegistryTest, FindsARegistrationByNameWithItsKindOfFactory) {
  const RegisteredMethod* third = FindRegisteredMethod("third");
  ASSERT_NE(third, nullptr);
  EXPECT_EQ(third->paper_name, "Third");
  EXPECT_EQ(third->table_column, 3);
  EXPECT_NE(third->make_method, nullptr);
  EXPECT_EQ(third->make_agent, nullptr);
  const RegisteredMethod* agent = FindRegisteredMethod("second_a");
  ASSERT_NE(agent, nullptr);
  EXPECT_EQ(agent->make_method, nullptr);
  EXPECT_NE(agent->make_agent, nullptr);
  EXPECT_EQ(FindRegisteredMethod("Third"), nullptr);
  EXPECT_EQ(FindRegisteredMethod("fourth"), nullptr);
}

TEST(MethodRegistryDeathTest, ANameRegisteredTwiceIsAProgrammingError) {
  EXPECT_DEATH(MethodRegistration("third", "Third again", 0, &MakeNoContext),
               "method 'third' registered twice");
  EXPECT_DEATH(MethodRegistration("second_a", "Second again", 0, &MakeNoAgent),
               "method 'second_a' registered twice");
}

TEST(MethodRegistryDeathTest, ANameThatLowerCasedFlagsCannotReachIsAProgrammingError) {
  EXPECT_DEATH(MethodRegistration("Upper", "Upper", 0, &MakeNoContext),
               "method name 'Upper': expected lower-case letters, digits and '_'");
  EXPECT_DEATH(MethodRegistration("two words", "Two", 0, &MakeNoContext), "method name");
  EXPECT_DEATH(MethodRegistration("", "Empty", 0, &MakeNoContext), "method name ''");
}

TEST(MethodRegistryDeathTest, APaperNameAColumnAndAFactoryAreRequired) {
  EXPECT_DEATH(MethodRegistration("nameless", "", 0, &MakeNoContext),
               "method 'nameless' has no paper name");
  EXPECT_DEATH(MethodRegistration("negative", "Negative", -1, &MakeNoContext), "'negative'");
  EXPECT_DEATH(MethodRegistration("null", "Null", 0, ContextMethodMaker{nullptr}),
               "method 'null' has no factory");
}

}  // namespace
}  // namespace ctxrl::contextual
