#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>

#include "object_model.hpp"
#include "sim_test_util.hpp"
#include "tactex/scenes/scene.hpp"

namespace tactex::scenes {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseScene(yaml, TACTEX_SOURCE_DIR "/models/scenes", "test");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Scenes, ThePapersNineScenesAreListedAndLoad) {
  const std::vector<std::string> expected = {
      "cylinder_r30_l160_close_horizontal", "cylinder_r30_l90_close_horizontal", "cylinder_r40_l40_close_vertical",
      "receiver_close_horizontal",          "receiver_distant_vertical",         "receiver_medium_45deg",
      "sphere_r32_close",                   "sphere_r32_distant",                "sphere_r50_close"};
  auto names = ListScenes();
  for (const auto& n : expected) {
    ASSERT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
    Scene s = LoadScene(n);
    EXPECT_EQ(s.name, n);
    EXPECT_GT(s.paper_attractive, 0);
    EXPECT_GT(s.paper_reconfigurations, 0);
    EXPECT_NO_THROW(s.object.Validate());
  }
  EXPECT_DOUBLE_EQ(LoadScene("sphere_r50_close").object.radius, 0.05);
  EXPECT_EQ(LoadScene("sphere_r50_close").paper_reconfigurations, 12);
}

TEST(Scenes, EveryPaperSceneBuildsInTheSimulation) {
  for (const auto& n : ListScenes()) {
    Scene s = LoadScene(n);
    sim::SimBackend b;
    hal::Status st = sim::test::Configure(b, sim::test::Config(s.object));
    EXPECT_TRUE(st.ok()) << n << ": " << st.ToString();
  }
}

TEST(Scenes, DistantIsFartherThanClose) {
  double close = LoadScene("sphere_r32_close").object.X_WO.translation().x();
  double distant = LoadScene("sphere_r32_distant").object.X_WO.translation().x();
  EXPECT_GE(distant - close, 0.08);
}

TEST(Scenes, MeshPathsAreResolvedAgainstTheSceneFile) {
  Scene s = LoadScene(TACTEX_SOURCE_DIR "/models/scenes/receiver_close_horizontal.yaml");
  EXPECT_EQ(s.object.kind, hal::ObjectSpec::Kind::kMesh);
  EXPECT_TRUE(std::ifstream(s.object.mesh_path).good()) << s.object.mesh_path;
  EXPECT_NO_THROW(sim::ObjectModel m(s.object));
}

TEST(Scenes, EnvironmentPathComesFirst) {
  const std::string dir = ::testing::TempDir() + "/tactex_scene_env";
  std::system(("mkdir -p " + dir).c_str());
  std::ofstream(dir + "/my_box.yaml") << "name: my_box\nobject: {kind: box, size: [0.05, 0.05, 0.05], position: [0.4, 0, 0.25]}\n";
  setenv("TACTEX_SCENE_PATH", dir.c_str(), 1);
  auto names = ListScenes();
  Scene s = LoadScene("my_box");
  unsetenv("TACTEX_SCENE_PATH");
  EXPECT_NE(std::find(names.begin(), names.end(), "my_box"), names.end());
  EXPECT_EQ(s.object.kind, hal::ObjectSpec::Kind::kBox);
}

TEST(Scenes, ErrorsNameTheField) {
  const std::string ok = "name: x\nobject: {kind: sphere, radius: 0.05, position: [0.4, 0, 0.3]}\n";
  EXPECT_EQ(ErrorOf(ok), "");
  EXPECT_NE(ErrorOf("name: x\nobject: {kind: sphere, radius: -0.05, position: [0.4, 0, 0.3]}").find("object.radius"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: x\nobject: {kind: sphere, radius: 0.05, position: [.nan, 0, 0.3]}").find("object.position[0]"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: x\nobject: {kind: blob, radius: 0.05, position: [0, 0, 0]}").find("object.kind"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: x\nobject: {kind: cylinder, radius: 0.05, position: [0, 0, 0]}").find("object.length"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: x\nobject: {kind: mesh, mesh: nope.obj, position: [0, 0, 0]}").find("object.mesh"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: x\nobject: {kind: box, size: [1, 2], position: [0, 0, 0]}").find("object.size"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: x\ncolour: red\nobject: {kind: sphere, radius: 0.05, position: [0, 0, 0]}").find("colour"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: x\npaper: {attractive: -3}\nobject: {kind: sphere, radius: 0.05, position: [0, 0, 0]}")
                .find("paper.attractive"),
            std::string::npos);
  EXPECT_NE(ErrorOf("object: {kind: sphere, radius: 0.05, position: [0, 0, 0]}").find("name"), std::string::npos);
  EXPECT_THROW(LoadScene("no_such_scene"), std::invalid_argument);
}

}  // namespace
}  // namespace tactex::scenes
