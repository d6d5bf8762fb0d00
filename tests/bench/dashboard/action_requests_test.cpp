// The operator actions' bodies (bench/dashboard/action_requests.h): what a page may ask for, and that a
// path never passes for a scenario's name.

#include <gtest/gtest.h>

#include <string>
#include <variant>

#include <nlohmann/json.hpp>

#include <legbench/bench/dashboard/action_requests.h>

namespace legbench::dashboard {
namespace {

std::string refusal_of(std::string_view body) {
  const auto parsed = parse_run_form(body);
  return std::holds_alternative<ActionRefusal>(parsed) ? std::get<ActionRefusal>(parsed).reason : "";
}

TEST(ActionRequests, ARunFormNamesAScenarioAndItsOptions) {
  const auto parsed = parse_run_form(R"({"scenario": "acceptance_gait.yaml", "lockstep": true, "cycles": 2})");
  ASSERT_TRUE(std::holds_alternative<RunForm>(parsed)) << std::get<ActionRefusal>(parsed).reason;
  const RunForm& form = std::get<RunForm>(parsed);
  EXPECT_EQ(form.scenario, "acceptance_gait.yaml");
  EXPECT_TRUE(form.lockstep);
  EXPECT_EQ(form.cycles, 2u);
  const auto plain = parse_run_form(R"({"scenario": "stairs.yaml"})");
  ASSERT_TRUE(std::holds_alternative<RunForm>(plain));
  EXPECT_FALSE(std::get<RunForm>(plain).lockstep);
  EXPECT_EQ(std::get<RunForm>(plain).cycles, 0u);  // the scenario's own
}

TEST(ActionRequests, AScenarioIsAPlainNameNeverAPath) {
  EXPECT_TRUE(is_scenario_name("acceptance_gait.yaml"));
  for (const char* name : {"../acceptance_gait.yaml", "/etc/passwd", "/srv/scenarios/x.yaml", "a/b.yaml", ".hidden.yaml",
                           "..yaml", ".yaml", "x.yml", "x.yaml\n", "x y.yaml", "x\\y.yaml", "", "x.yaml/"}) {
    EXPECT_FALSE(is_scenario_name(name)) << name;
    EXPECT_NE(refusal_of(R"({"scenario": )" + nlohmann::json(name).dump() + "}"), "") << name;
  }
  EXPECT_FALSE(is_scenario_name(std::string(101, 'a') + ".yaml"));
}

TEST(ActionRequests, ARunFormWithAnythingElseIsRefused) {
  EXPECT_NE(refusal_of("not json"), "");
  EXPECT_NE(refusal_of("[1, 2]"), "");
  EXPECT_NE(refusal_of(R"({"lockstep": true})"), "");
  EXPECT_NE(refusal_of(R"({"scenario": "a.yaml", "lockstep": "yes"})"), "");
  EXPECT_NE(refusal_of(R"({"scenario": "a.yaml", "cycles": -1})"), "");
  EXPECT_NE(refusal_of(R"({"scenario": "a.yaml", "cycles": 1.5})"), "");
  EXPECT_NE(refusal_of(R"({"scenario": "a.yaml", "cycles": 10001})"), "");
  EXPECT_NE(refusal_of(R"({"scenario": "a.yaml", "faults": ["knee:following-error@1.0"]})"), "");  // not from the page
  EXPECT_NE(refusal_of(R"({"scenario": "a.yaml", "pad": ")" + std::string(kMaxActionBodyBytes, 'x') + "\"}"), "");
}

TEST(ActionRequests, CancelAndArmNameOneRequest) {
  const auto parsed = parse_request_id_form(R"({"request": "dashboard-00ff-1"})");
  ASSERT_TRUE(std::holds_alternative<RequestIdForm>(parsed));
  EXPECT_EQ(std::get<RequestIdForm>(parsed).request_id, "dashboard-00ff-1");
  for (const char* body : {R"({})", R"({"request": ""})", R"({"request": 3})", R"({"request": "a b"})",
                           R"({"request": "a", "more": 1})", "x"}) {
    EXPECT_TRUE(std::holds_alternative<ActionRefusal>(parse_request_id_form(body))) << body;
  }
  EXPECT_TRUE(std::holds_alternative<ActionRefusal>(
      parse_request_id_form(R"({"request": ")" + std::string(201, 'a') + "\"}")));
}

}  // namespace
}  // namespace legbench::dashboard
