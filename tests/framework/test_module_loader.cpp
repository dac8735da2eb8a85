// The module loader's contract: libraries found on the search path, checked before any of their
// code runs, every failure an error naming the file; only libraries the deck needs are loaded.
#include <adaptsph/module_loader.hpp>
#include <adaptsph/plugin.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

using namespace adaptsph;
namespace fs = std::filesystem;

namespace {

fs::path plugin(const std::string& name) { return fs::path(ADAPTSPH_TEST_PLUGIN_DIR) / name; }

std::string load_error_of(const std::string& name) {
  Registry registry;
  ModuleLoader loader(registry, false);
  loader.add_path(plugin(name));
  try {
    loader.load_all();
  } catch (const InputError& e) {
    return e.diagnostics().format();
  }
  return "(no error)";
}

// Each test gets its own index cache, so indexing is exercised from scratch.
class LoaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    cache_ = fs::temp_directory_path() / ("adaptsph-loader-" + std::to_string(::getpid()) + "-" +
                                          ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(cache_);
    ::setenv("ADAPTSPH_CACHE_DIR", cache_.c_str(), 1);
  }
  void TearDown() override { fs::remove_all(cache_); }
  fs::path cache_;
};

}  // namespace

TEST_F(LoaderTest, GoodPluginRegistersItsModules) {
  Registry registry;
  ModuleLoader loader(registry, false);
  loader.add_path(plugin("good"));
  loader.load_all();
  const ModuleEntry* e = registry.find("condition", "test_noop");
  ASSERT_NE(e, nullptr);
  EXPECT_NE(e->library_file.find("libtest_plugin_good.so"), std::string::npos);
  EXPECT_EQ(e->schema.params.size(), 1u);
}

TEST_F(LoaderTest, WrongAbiNamesFileAndBothVersions) {
  std::string msg = load_error_of("wrong_abi");
  EXPECT_NE(msg.find("libtest_plugin_wrong_abi.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find("module ABI version 999"), std::string::npos) << msg;
  EXPECT_NE(msg.find("this adaptsph has " + std::to_string(ADAPTSPH_ABI_VERSION)), std::string::npos) << msg;
}

// An ABI 1 library links against member functions ABI 2 no longer offers; it must still be refused
// by its version, not fail to load on a missing symbol.
TEST_F(LoaderTest, LibraryOfTheFirstAbiIsRefusedByItsVersion) {
  std::string msg = load_error_of("old_abi");
  EXPECT_NE(msg.find("libtest_plugin_old_abi.so: it was built for module ABI version 1, this adaptsph has " +
                     std::to_string(ADAPTSPH_ABI_VERSION)),
            std::string::npos)
      << msg;
}

TEST_F(LoaderTest, WrongFingerprintPrintsBothSides) {
  std::string msg = load_error_of("wrong_fingerprint");
  EXPECT_NE(msg.find("libtest_plugin_wrong_fingerprint.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find("different toolchain"), std::string::npos) << msg;
  EXPECT_NE(msg.find("library:   compiler=other-compiler-1.0"), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::string("framework: ") + framework_build_fingerprint()), std::string::npos) << msg;
}

TEST_F(LoaderTest, LibraryWithoutEntryPointsIsRefused) {
  std::string msg = load_error_of("not_a_plugin");
  EXPECT_NE(msg.find("libtest_plugin_not_a_plugin.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not an AdaptSPH module library"), std::string::npos) << msg;
}

TEST_F(LoaderTest, UnresolvedSymbolFailsAtLoadWithTheLinkerMessage) {
  std::string msg = load_error_of("unresolved");
  EXPECT_NE(msg.find("libtest_plugin_unresolved.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find("adaptsph_test_symbol_that_does_not_exist"), std::string::npos) << msg;
}

TEST_F(LoaderTest, NameRegisteredTwiceInOneLibrary) {
  std::string msg = load_error_of("duplicate_name");
  EXPECT_NE(msg.find("libtest_plugin_duplicate_name.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'condition/test_twice'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("already registered"), std::string::npos) << msg;
}

TEST_F(LoaderTest, NameClashingWithBuiltinNamesBothFiles) {
  Registry registry;
  ModuleLoader loader(registry);  // default path: the built-in modules
  loader.add_path(plugin("duplicate_builtin"));
  try {
    loader.load_providers({{"geometry", "box"}});
    FAIL() << "a second geometry/box must be refused";
  } catch (const InputError& e) {
    std::string msg = e.diagnostics().format();
    EXPECT_NE(msg.find("'geometry/box'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("libtest_plugin_duplicate_builtin.so"), std::string::npos) << msg;
    EXPECT_NE(msg.find("libadaptsph_geometry.so"), std::string::npos) << msg;
  }
}

TEST_F(LoaderTest, ThrowingRegisterFunctionBecomesAnError) {
  std::string msg = load_error_of("throwing");
  EXPECT_NE(msg.find("libtest_plugin_throwing.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find("register function failed: license server unreachable"), std::string::npos) << msg;
}

TEST_F(LoaderTest, UnknownCategorySuggestsTheRightOne) {
  std::string msg = load_error_of("unknown_category");
  EXPECT_NE(msg.find("unknown category 'kernal'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'kernel'"), std::string::npos) << msg;
}

TEST_F(LoaderTest, MissingPathIsAnError) {
  Registry registry;
  ModuleLoader loader(registry, false);
  EXPECT_THROW(loader.add_path("/nonexistent/adaptsph/modules"), InputError);
}

TEST_F(LoaderTest, OnlyLibrariesProvidingWantedNamesAreLoaded) {
  Registry registry;
  ModuleLoader loader(registry);
  auto missing = loader.load_providers({{"geometry", "box"}, {"geometry", "no_such_thing"}});
  EXPECT_NE(registry.find("geometry", "box"), nullptr);
  EXPECT_EQ(registry.find("condition", "gravity"), nullptr) << "the conditions library was not needed";
  EXPECT_EQ(registry.find("output", "vtk"), nullptr) << "the output library was not needed";
  EXPECT_EQ(missing, (std::set<ModuleName>{{"geometry", "no_such_thing"}}));
  // The index knows every name without loading anything more.
  auto available = loader.available();
  EXPECT_TRUE(available.count({"condition", "gravity"}));
  EXPECT_TRUE(available.count({"output", "vtk"}));
  EXPECT_EQ(registry.find("condition", "gravity"), nullptr);
}

TEST_F(LoaderTest, IndexIsWrittenOnceAndReused) {
  {
    Registry registry;
    ModuleLoader loader(registry);
    loader.available();
  }
  fs::path index = cache_ / "module-index.txt";
  ASSERT_TRUE(fs::exists(index));
  std::ifstream in(index);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("geometry/box"), std::string::npos) << text;
  EXPECT_NE(text.find("output/vtk"), std::string::npos) << text;
  auto stamp = fs::last_write_time(index);
  {
    Registry registry;
    ModuleLoader loader(registry);
    loader.available();
  }
  EXPECT_EQ(fs::last_write_time(index), stamp) << "an up-to-date index is not rewritten";
}

TEST_F(LoaderTest, ModuleKeepsItsLibraryLoadedAfterTheRegistryIsGone) {
  ModulePtr module;
  Params params;
  {
    Registry registry;
    ModuleLoader loader(registry, false);
    loader.add_path(plugin("good"));
    loader.load_all();
    const ModuleEntry* e = registry.find("condition", "test_noop");
    ASSERT_NE(e, nullptr);
    module = registry.create(*e, ModuleArgs{params, "Conditions/noop", "noop", 2});
  }
  ASSERT_TRUE(module);
  ModuleDeclaration d;
  module->declare(d);  // runs code from the library: it must still be mapped
  module.reset();      // deletes the module, then releases the library
  SUCCEED();
}
