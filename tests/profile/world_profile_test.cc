#include "profile/world_profile.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace swarmproof {
namespace {

std::string ReadProfile(const std::string& name) {
  std::ifstream in(std::string(SWARMPROOF_MISSIONS_DIR) + "/profiles/" + name);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_FALSE(text.str().empty()) << name;
  return text.str();
}

// paper-text.json with one change, for the refusals.
std::string Edited(const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json doc = nlohmann::json::parse(ReadProfile("paper-text.json"));
  edit(doc);
  return doc.dump();
}

std::string ErrorOf(const std::string& text) {
  auto p = ParseWorldProfile(text);
  EXPECT_FALSE(p.ok());
  return p.ok() ? "" : p.error();
}

TEST(WorldProfileTest, PaperTextIsExactlyTheDefaults) {
  auto p = ParseWorldProfile(ReadProfile("paper-text.json"));
  ASSERT_TRUE(p.ok()) << p.error();
  EXPECT_EQ(p->name, "paper-text");
  EXPECT_TRUE(SameSettings(*p, DefaultWorldProfile()));
}

TEST(WorldProfileTest, AuthorsCodeHoldsTheirSettings) {
  auto p = ParseWorldProfile(ReadProfile("authors-code.json"));
  ASSERT_TRUE(p.ok()) << p.error();
  EXPECT_EQ(p->name, "authors-code");
  EXPECT_FALSE(SameSettings(*p, DefaultWorldProfile()));
  EXPECT_DOUBLE_EQ(p->world.start_circle_radius_m, 0.30);
  EXPECT_DOUBLE_EQ(p->world.start_circle_x_m, 1.25);
  EXPECT_DOUBLE_EQ(p->world.start_circle_y_m, 1.25);
  EXPECT_DOUBLE_EQ(p->sync.comm_range_m, 0.7);
  EXPECT_DOUBLE_EQ(p->loss, 0.85);
  EXPECT_TRUE(p->loss_beacons_only);
  EXPECT_EQ(p->sync.beacon_period_ms, 100u);
  EXPECT_DOUBLE_EQ(p->control.cruise_mps, 0.15);
  EXPECT_DOUBLE_EQ(p->control.turn_radps, 0.30);
  EXPECT_EQ(p->control.wander, WanderModel::kRandomTwist);
  EXPECT_TRUE(p->control.twist_forward_uniform);
  EXPECT_DOUBLE_EQ(p->control.twist_omega_radps, 0.30);
  EXPECT_EQ(p->control.avoid, AvoidModel::kBackOff);
  EXPECT_EQ(p->control.back_off_min_ms, 1000u);
  EXPECT_EQ(p->control.back_off_max_ms, 2500u);
  EXPECT_EQ(p->world.time_cap_s, 21000u);
  // The target (1.25, 1.25) is the centre cell's centre, as in paper-text.
  EXPECT_EQ(p->world.arena.target, (world::Cell{2, 2}));
}

TEST(WorldProfileTest, RefusesAMissingFieldNamingIt) {
  EXPECT_EQ(ErrorOf(Edited([](auto& d) { d["communication"].erase("loss"); })),
            "field \"communication.loss\" is missing (a profile gives every setting)");
  EXPECT_EQ(ErrorOf(Edited([](auto& d) { d.erase("time"); })),
            "field \"time\" is missing (a profile gives every setting)");
  EXPECT_NE(ErrorOf(Edited([](auto& d) { d["controller"]["wander"].erase("run_max_ms"); })).find("controller.wander.run_max_ms"),
            std::string::npos);
}

TEST(WorldProfileTest, RefusesUnknownFieldsNamingThem) {
  EXPECT_EQ(ErrorOf(Edited([](auto& d) { d["sensing"]["sonar_m"] = 1; })), "unknown field \"sensing.sonar_m\"");
  EXPECT_EQ(ErrorOf(Edited([](auto& d) { d["colour"] = "red"; })), "unknown field \"colour\"");
  // A circle's fields under uniform placement are not read, so refused.
  EXPECT_EQ(ErrorOf(Edited([](auto& d) { d["start"]["circle_radius_m"] = 0.3; })),
            "unknown field \"start.circle_radius_m\"");
}

TEST(WorldProfileTest, RefusesBadValuesNamingTheField) {
  EXPECT_EQ(ErrorOf(Edited([](auto& d) { d["communication"]["loss"] = 1.5; })),
            "field \"communication.loss\": must be a number in [0, 1]");
  EXPECT_EQ(ErrorOf(Edited([](auto& d) { d["communication"]["range_m"] = "far"; })),
            "field \"communication.range_m\": must be a number (>= 0)");
  EXPECT_EQ(ErrorOf(Edited([](auto& d) { d["controller"]["turn_radps"] = 0; })).rfind("field \"controller.turn_radps\"", 0),
            0u);
  EXPECT_EQ(ErrorOf(Edited([](auto& d) { d["communication"]["loss_applies_to"] = "some"; })),
            "field \"communication.loss_applies_to\": must be one of \"every message\", \"beacons\"");
  EXPECT_EQ(ErrorOf(Edited([](auto& d) { d["start"]["placement"] = "grid"; })),
            "field \"start.placement\": must be one of \"uniform\", \"circle\"");
  EXPECT_EQ(ErrorOf(Edited([](auto& d) { d["time"]["tick_ms"] = 2.5; })),
            "field \"time.tick_ms\": must be a whole number in [1, 60000]");
  EXPECT_EQ(ErrorOf(Edited([](auto& d) { d["arena"]["target_cell"] = {2}; })),
            "field \"arena.target_cell\": must be a pair of numbers [x, y]");
  EXPECT_EQ(ErrorOf(Edited([](auto& d) { d["arena"] = 3; })), "field \"arena\": must be an object");
  EXPECT_EQ(ErrorOf(Edited([](auto& d) { d["comment"] = 3; })), "field \"comment\": must be a string");
  EXPECT_EQ(ErrorOf(Edited([](auto& d) { d.erase("profile"); })),
            "field \"profile\": must be the profile's name, a non-empty string");
}

TEST(WorldProfileTest, RefusesSettingsTheWorldCannotRun) {
  // Each field is fine alone; together the world refuses them.
  EXPECT_EQ(ErrorOf(Edited([](auto& d) { d["arena"]["target_cell"] = {7, 2}; })),
            "world: target cell (7,2) is outside the grid");
  EXPECT_EQ(ErrorOf(Edited([](auto& d) {
              d["start"] = {{"placement", "circle"}, {"circle_radius_m", 1.3}, {"circle_centre_m", {1.25, 1.25}},
                            {"outside_target", false}};
            })),
            "world: start circle does not fit inside the arena's walls");
  EXPECT_EQ(ErrorOf(Edited([](auto& d) { d["controller"]["wander"]["run_min_ms"] = 9000; })),
            "controller: run length: min above max");
}

TEST(WorldProfileTest, RefusesRepeatedKeysAndBadJson) {
  EXPECT_NE(ErrorOf(R"({"profile": "a", "profile": "b"})").find("appears twice"), std::string::npos);
  EXPECT_NE(ErrorOf("{").find("not valid JSON"), std::string::npos);
  EXPECT_EQ(ErrorOf("[]"), "a profile must be a JSON object");
}

}  // namespace
}  // namespace swarmproof
