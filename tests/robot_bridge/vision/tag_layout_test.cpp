#include "robot_bridge/vision/tag_layout.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "robot_bridge/config/config_error.h"

namespace sam::bridge {
namespace {

constexpr const char* kLayout = R"(
corners:
  - {id: 0, size_m: 0.08, x_m: -0.45, y_m: -0.2}
  - {id: 1, size_m: 0.08, x_m: 0.45, y_m: -0.2, rotation_deg: 90}
  - {id: 2, size_m: 0.08, x_m: 0.45, y_m: 0.2}
  - {id: 3, size_m: 0.08, x_m: -0.45, y_m: 0.2}
robot: {id: 10, size_m: 0.04, height_m: 0.07, offset_x_m: 0.01, rotation_deg: -90}
cubes: {id_range: [20, 24], size_m: 0.035, height_m: 0.044}
)";

std::string ErrorOf(const std::string& text) {
  try {
    ParseTagLayout(YAML::Load(text), "tags.yaml");
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(TagLayoutTest, ParsesEveryEntryWithDefaults) {
  const TagLayout layout = ParseTagLayout(YAML::Load(kLayout), "tags.yaml");
  EXPECT_EQ(layout.family, "tag36h11");
  ASSERT_EQ(layout.corners.size(), 4u);
  EXPECT_EQ(layout.corners[1].id, 1);
  EXPECT_DOUBLE_EQ(layout.corners[1].center_m.x_m, 0.45);
  EXPECT_NEAR(layout.corners[1].rotation_rad, std::numbers::pi / 2, 1e-12);
  EXPECT_EQ(layout.corners[0].rotation_rad, 0.0);
  EXPECT_EQ(layout.robot.id, 10);
  EXPECT_DOUBLE_EQ(layout.robot.height_m, 0.07);
  EXPECT_DOUBLE_EQ(layout.robot.offset_m.x_m, 0.01);
  EXPECT_DOUBLE_EQ(layout.robot.offset_m.y_m, 0.0);
  EXPECT_NEAR(layout.robot.rotation_rad, -std::numbers::pi / 2, 1e-12);
  EXPECT_EQ(layout.cubes.ids, (std::vector<int>{20, 21, 22, 23, 24}));
  EXPECT_TRUE(layout.IsCube(22));
  EXPECT_FALSE(layout.IsCube(10));
  ASSERT_NE(layout.FindCorner(3), nullptr);
  EXPECT_EQ(layout.FindCorner(9), nullptr);
}

TEST(TagLayoutTest, CubeIdsAsAListAndAnotherFamily) {
  std::string text = Replace(kLayout, "id_range: [20, 24]", "ids: [7, 5]");
  text = "family: tag25h9\n" + text;
  const TagLayout layout = ParseTagLayout(YAML::Load(text), "tags.yaml");
  EXPECT_EQ(layout.family, "tag25h9");
  EXPECT_EQ(layout.cubes.ids, (std::vector<int>{7, 5}));
}

TEST(TagLayoutTest, ErrorsNameTheFileTheEntryAndWhatIsAllowed) {
  EXPECT_EQ(ErrorOf(Replace(kLayout, "size_m: 0.04", "size_m: 0")),
            "tags.yaml: robot.size_m must be greater than 0, got 0");
  EXPECT_EQ(ErrorOf(Replace(kLayout, "x_m: 0.45, y_m: -0.2", "x_m: 0.45, y_m: nope")),
            "tags.yaml: corners[1].y_m must be a finite number, got 'nope'");
  EXPECT_EQ(ErrorOf(Replace(kLayout, "height_m: 0.044", "height_m: -1")),
            "tags.yaml: cubes.height_m must be >= 0 (above the floor), got -1");
  EXPECT_EQ(ErrorOf(Replace(kLayout, "id: 10,", "id: 2,")),
            "tags.yaml: tag id 2 is used twice (corners[2] and robot); every tag needs its own id");
  EXPECT_EQ(ErrorOf(Replace(kLayout, "id: 10,", "id: 600,")), "tags.yaml: robot has id 600; tag36h11 has ids 0 to 586");
  EXPECT_EQ(ErrorOf(Replace(kLayout, "offset_x_m", "ofset_x_m")),
            "tags.yaml: robot: unknown key 'ofset_x_m' (did you mean 'offset_x_m'?); allowed keys: id, size_m, "
            "height_m, offset_x_m, offset_y_m, rotation_deg");
  EXPECT_EQ(ErrorOf(Replace(kLayout, "  - {id: 3, size_m: 0.08, x_m: -0.45, y_m: 0.2}\n", "")),
            "tags.yaml: 'corners' lists 3 tags; the room frame needs at least 4");
  EXPECT_EQ(ErrorOf(Replace(kLayout, "id_range: [20, 24]", "id_range: [24, 20]")),
            "tags.yaml: cubes.id_range must be [first, last] with first <= last and at most 1000 ids");
  EXPECT_NE(ErrorOf("family: tag36h12\n" + std::string(kLayout)).find("did you mean 'tag36h11'"), std::string::npos);
  EXPECT_EQ(ErrorOf(Replace(kLayout,
                            "robot: {id: 10, size_m: 0.04, height_m: 0.07, offset_x_m: 0.01, rotation_deg: -90}\n",
                            "")),
            "tags.yaml: missing required key 'robot'");
}

TEST(TagLayoutTest, LoadNamesAMissingOrBrokenFile) {
  const std::filesystem::path dir = testing::TempDir();
  try {
    LoadTagLayout(dir / "no_such_tags.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("no_such_tags.yaml"), std::string::npos) << error.what();
  }
  const auto path = dir / "tags_layout_test.yaml";
  std::ofstream(path) << kLayout;
  EXPECT_EQ(LoadTagLayout(path).corners.size(), 4u);
  std::ofstream(path) << "corners: [";
  try {
    LoadTagLayout(path);
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("is not valid YAML"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace sam::bridge
