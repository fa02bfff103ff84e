// The resource lookup as the build tree's library sees it (the installed
// library's lookup: tests/install/moved_prefix_test.sh).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "tactex/hal/resources.hpp"

namespace tactex::hal {
namespace {

namespace fs = std::filesystem;

bool SameDir(const std::string& a, const std::string& b) { return fs::weakly_canonical(a) == fs::weakly_canonical(b); }

TEST(Resources, TheBuildTreesLibrarySearchesTheBuildAndSourceTrees) {
  const ResourceOrigin& o = ThisLibraryOrigin();
  EXPECT_TRUE(o.build_tree) << o.library;
  EXPECT_TRUE(o.prefix.empty()) << o.prefix;
  EXPECT_EQ(ResourceSearchPath(ResourceKind::kPlugin).size(), 1u);
  EXPECT_TRUE(SameDir(ResourceSearchPath(ResourceKind::kPlugin).back(), TACTEX_PLUGIN_BUILD_DIR));
  EXPECT_TRUE(SameDir(ResourceSearchPath(ResourceKind::kScene).back(), TACTEX_SOURCE_DIR "/models/scenes"));
  EXPECT_TRUE(SameDir(ResourceSearchPath(ResourceKind::kConfig).back(), TACTEX_SOURCE_DIR "/config"));
  EXPECT_TRUE(SameDir(FindResource(ResourceKind::kModel, "tactex_hand.urdf"),
                      TACTEX_SOURCE_DIR "/models/tactex_hand.urdf"));
}

TEST(Resources, KindVariableThenPrefixComeFirst) {
  setenv("TACTEX_MODEL_PATH", "/first:/second", 1);
  setenv("TACTEX_PREFIX", "/opt/p", 1);
  const auto dirs = ResourceSearchPath(ResourceKind::kModel);
  const auto plugins = ResourceSearchPath(ResourceKind::kPlugin);
  unsetenv("TACTEX_MODEL_PATH");
  unsetenv("TACTEX_PREFIX");
  ASSERT_EQ(dirs.size(), 4u);
  EXPECT_EQ(dirs[0], "/first");
  EXPECT_EQ(dirs[1], "/second");
  EXPECT_EQ(dirs[2].rfind("/opt/p/", 0), 0u) << dirs[2];
  EXPECT_NE(dirs[2].find("/tactex/models"), std::string::npos) << dirs[2];
  ASSERT_EQ(plugins.size(), 2u);
  EXPECT_EQ(plugins[0].rfind("/opt/p/", 0), 0u) << plugins[0];
}

TEST(Resources, AMissingFileNamesEveryPathTriedAndTheVariable) {
  try {
    FindResource(ResourceKind::kConfig, "no_such_file.xml");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("config file 'no_such_file.xml' not found"), std::string::npos) << m;
    EXPECT_NE(m.find(std::string(TACTEX_SOURCE_DIR) + "/config/no_such_file.xml"), std::string::npos) << m;
    EXPECT_NE(m.find("TACTEX_CONFIG_PATH"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace tactex::hal
