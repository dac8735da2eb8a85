#include <adaptsph/registry.hpp>

#include <gtest/gtest.h>

using namespace adaptsph;

namespace {
struct Dummy : Module {
  explicit Dummy(const ModuleArgs&) {}
};
Registrar with(std::vector<std::pair<std::string, std::string>> names) {
  Registrar r;
  for (auto& [c, n] : names) r.add<Dummy>(Schema(c, n, "doc of " + n));
  return r;
}
}  // namespace

TEST(Registry, EveryCategoryOfTheArchitectureExists) {
  for (const char* c : {"kernel", "eos", "strength", "damage", "contact", "refinement_criterion", "refinement_pattern",
                        "coarsening_criterion", "coarsening_strategy", "integrator", "output", "geometry", "condition"})
    EXPECT_NE(std::find(module_categories().begin(), module_categories().end(), c), module_categories().end()) << c;
}

TEST(Registry, FindListAndCreate) {
  Registry reg;
  reg.add("libone.so", nullptr, with({{"kernel", "wendland_c2"}, {"kernel", "cubic_spline"}, {"eos", "tait"}}));
  ASSERT_NE(reg.find("kernel", "cubic_spline"), nullptr);
  EXPECT_EQ(reg.find("eos", "cubic_spline"), nullptr);
  EXPECT_EQ(reg.names("kernel"), (std::vector<std::string>{"cubic_spline", "wendland_c2"}));
  auto all = reg.list();
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0]->schema.full_name(), "eos/tait");  // sorted by category, then name
  Params p;
  ModulePtr m = reg.create(*reg.find("eos", "tait"), ModuleArgs{p, "Materials/water/EOS", "EOS", 2});
  EXPECT_NE(m, nullptr);
  EXPECT_EQ(reg.find("eos", "tait")->library_file, "libone.so");
}

TEST(Registry, DuplicateAcrossLibrariesNamesBothFiles) {
  Registry reg;
  reg.add("libone.so", nullptr, with({{"kernel", "gaussian"}}));
  try {
    reg.add("libtwo.so", nullptr, with({{"kernel", "gaussian"}, {"kernel", "fine"}}));
    FAIL();
  } catch (const InputError& e) {
    std::string msg = e.diagnostics().format();
    EXPECT_NE(msg.find("libtwo.so: registers 'kernel/gaussian', which libone.so already registered"), std::string::npos)
        << msg;
  }
  EXPECT_EQ(reg.find("kernel", "fine"), nullptr) << "a failing library registers nothing";
}

TEST(Registry, SameNameInDifferentCategoriesIsFine) {
  Registry reg;
  reg.add("a.so", nullptr, with({{"damage", "johnson_cook"}, {"strength", "johnson_cook"}}));
  EXPECT_NE(reg.find("damage", "johnson_cook"), nullptr);
  EXPECT_NE(reg.find("strength", "johnson_cook"), nullptr);
}
