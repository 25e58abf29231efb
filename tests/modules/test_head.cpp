#include "module_test_helpers.h"

namespace autorig::testing {
namespace {

using Ids = std::vector<std::string>;

json head_guides() {
  return {{"start", {0, 160, 1}},
          {"end", {0, 176, 1}},
          {"jaw", {{"start", {0, 163, 3}}, {"end", {0, 155, 11}}}},
          {"eye", {3.2, 167, 8}}};
}

TEST(Head, DefaultHeadHasTheHeadAnEndAJawAndTwoEyes) {
  auto head = create_module("head", "head", Side::center, json::object(), "neck_C_2");
  auto chains = head->chains();
  ASSERT_EQ(chains.size(), 4u);
  EXPECT_EQ(chains[0].ids, (Ids{"head_C", "head_C_end"}));
  EXPECT_EQ(chains[0].attach, "");
  EXPECT_EQ(chains[1].key, "jaw");
  EXPECT_EQ(chains[1].ids, (Ids{"head_C_jaw", "head_C_jaw_end"}));
  EXPECT_EQ(chains[1].attach, "head_C");
  EXPECT_EQ(chains[2].ids, (Ids{"head_L_eye"}));
  EXPECT_EQ(chains[2].attach, "head_C");
  EXPECT_EQ(chains[3].ids, (Ids{"head_R_eye"}));
  EXPECT_EQ(chains[3].attach, "head_C");
  EXPECT_EQ(head->extra_guide_keys(), (Ids{"eye"}));
}

TEST(Head, WithoutJawTheHeadHasNoJawJoints) {
  auto head = create_module("head", "head", Side::center, {{"jaw", false}});
  EXPECT_EQ(ids_of(*head), (Ids{"head_C", "head_C_end", "head_L_eye", "head_R_eye"}));
}

TEST(Head, WithoutEyesTheHeadHasNoEyesAndNoEyeGuide) {
  auto head = create_module("head", "head", Side::center, {{"eyes", false}});
  EXPECT_EQ(ids_of(*head), (Ids{"head_C", "head_C_end", "head_C_jaw", "head_C_jaw_end"}));
  EXPECT_TRUE(head->extra_guide_keys().empty());
  // Nothing asks for an eye guide any more.
  auto placed = place(*head, {{"start", {0, 160, 1}},
                              {"end", {0, 176, 1}},
                              {"jaw", {{"start", {0, 163, 3}}, {"end", {0, 155, 11}}}}});
  EXPECT_EQ(placed.size(), 4u);
}

TEST(Head, WithoutJawOrEyesTheHeadIsOneChain) {
  auto head = create_module("head", "head", Side::center, {{"jaw", false}, {"eyes", false}});
  EXPECT_EQ(head->chains().size(), 1u);
  EXPECT_EQ(ids_of(*head), (Ids{"head_C", "head_C_end"}));
}

TEST(Head, HeadAndJawFollowTheirLines) {
  auto head = create_module("head", "head", Side::center);
  auto placed = place(*head, head_guides());
  expect_near(placed.at("head_C"), {0, 160, 1});
  expect_near(placed.at("head_C_end"), {0, 176, 1});
  expect_near(placed.at("head_C_jaw"), {0, 163, 3});
  expect_near(placed.at("head_C_jaw_end"), {0, 155, 11});
}

TEST(Head, RightEyeIsTheLeftEyeMirroredAcrossX) {
  auto head = create_module("head", "head", Side::center);
  auto placed = place(*head, head_guides());
  expect_near(placed.at("head_L_eye"), {3.2, 167, 8});
  expect_near(placed.at("head_R_eye"), {-3.2, 167, 8});
}

TEST(Head, AnEyeWithItsOwnGuideStaysThere) {
  auto head = create_module("head", "head", Side::center);
  json guides = head_guides();
  guides["joints"] = {{"head_R_eye", {-3.5, 166, 7.5}}};
  auto placed = place(*head, guides);
  expect_near(placed.at("head_L_eye"), {3.2, 167, 8});
  expect_near(placed.at("head_R_eye"), {-3.5, 166, 7.5});
  // A left eye placed per joint needs no "eye" point, and its twin still mirrors it.
  guides.erase("eye");
  guides["joints"] = {{"eye_left", {3, 168, 7}}};
  placed = place(*head, guides);
  expect_near(placed.at("head_R_eye"), {-3, 168, 7});
}

TEST(Head, EachEyeCanHaveAPointOfItsOwn) {
  auto head = create_module("head", "head", Side::center);
  json guides = head_guides();
  guides.erase("eye");
  guides["eye_left"] = {3, 167, 8};
  guides["eye_right"] = {-3.4, 167.5, 8};
  auto placed = place(*head, guides);
  expect_near(placed.at("head_L_eye"), {3, 167, 8});
  expect_near(placed.at("head_R_eye"), {-3.4, 167.5, 8});
}

TEST(Head, AMissingEyeGuideIsAnErrorNamingTheEye) {
  auto head = create_module("head", "head", Side::center);
  json guides = head_guides();
  guides.erase("eye");
  std::string message = error_of([&] { place(*head, guides); });
  EXPECT_NE(message.find("head_L_eye"), std::string::npos) << message;
  EXPECT_NE(message.find("\"eye\""), std::string::npos) << message;
}

TEST(Head, AMissingJawGuideIsAnErrorNamingTheJaw) {
  auto head = create_module("head", "head", Side::center);
  json guides = head_guides();
  guides.erase("jaw");
  std::string message = error_of([&] { place(*head, guides); });
  EXPECT_NE(message.find("head_C_jaw"), std::string::npos) << message;
}

TEST(Head, JawMustBeTrueOrFalse) {
  EXPECT_THROW(create_module("head", "head", Side::center, {{"jaw", "yes"}}), Error);
}

}  // namespace
}  // namespace autorig::testing
