#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "tactex/hal/plugin_loader.hpp"

namespace tactex::hal {
namespace {

std::string LoadError(const PluginLoader& loader, const std::string& name) {
  try {
    loader.Load(name);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(PluginLoader, StubIsFoundByName) {
  PluginLoader loader({TACTEX_PLUGIN_BUILD_DIR});
  LoadedBackend b = loader.Load("stub");
  ASSERT_TRUE(b.backend);
  EXPECT_EQ(b.backend->name(), "stub");
  EXPECT_NE(b.path.find("libtactex_backend_stub.so"), std::string::npos);
  const auto names = loader.Available();
  EXPECT_NE(std::find(names.begin(), names.end(), "stub"), names.end());
}

TEST(PluginLoader, UnknownNameListsEveryPathTried) {
  PluginLoader loader({"/nonexistent/dir"});
  const std::string e = LoadError(loader, "warp_drive");
  EXPECT_NE(e.find("backend 'warp_drive' not found"), std::string::npos) << e;
  EXPECT_NE(e.find("/nonexistent/dir/libtactex_backend_warp_drive.so"), std::string::npos) << e;
  EXPECT_NE(e.find(TACTEX_PLUGIN_BUILD_DIR), std::string::npos) << e;
}

TEST(PluginLoader, InvalidNameIsRefused) {
  const std::string e = LoadError(PluginLoader(), "../../etc/passwd");
  EXPECT_NE(e.find("invalid"), std::string::npos) << e;
}

TEST(PluginLoader, LibraryWithoutRegistrationSymbolIsRefused) {
  const std::string e = LoadError(PluginLoader({TACTEX_BAD_PLUGIN_DIR}), "nosymbol");
  EXPECT_NE(e.find("does not export tactex_register_backend"), std::string::npos) << e;
}

TEST(PluginLoader, IncompatibleAbiIsRefused) {
  const std::string e = LoadError(PluginLoader({TACTEX_BAD_PLUGIN_DIR}), "oldabi");
  EXPECT_NE(e.find("HAL ABI"), std::string::npos) << e;
}

TEST(PluginLoader, EnvironmentVariableExtendsTheSearchPath) {
  setenv("TACTEX_PLUGIN_PATH", "/first:/second", 1);
  PluginLoader loader;
  unsetenv("TACTEX_PLUGIN_PATH");
  ASSERT_GE(loader.search_path().size(), 2u);
  EXPECT_EQ(loader.search_path()[0], "/first");
  EXPECT_EQ(loader.search_path()[1], "/second");
}

}  // namespace
}  // namespace tactex::hal
