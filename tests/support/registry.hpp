#pragma once
// The registry of this build's built-in modules, shared by the tests of one program.
#include <adaptsph/module_loader.hpp>

#include <gtest/gtest.h>

#include <set>

namespace adaptsph::testing {

/// The one registry of this test program, with the libraries that provide `names` loaded from the
/// build's module directory (loading is done once per library). A name no library provides is a
/// test failure. The registry lives until the program exits, so module objects made from it may
/// be static.
inline Registry& loaded_registry(const std::set<ModuleName>& names = {}) {
  static Registry* registry = new Registry;  // never destroyed: static modules outlive main()
  std::set<ModuleName> missing;               // a library registers its modules only once
  for (const auto& n : names)
    if (!registry->find(n.first, n.second)) missing.insert(n);
  if (missing.empty()) return *registry;
  ModuleLoader loader(*registry);  // the built-in module directory of this build
  for (const auto& m : loader.load_providers(missing))
    ADD_FAILURE() << "no library provides " << m.first << "/" << m.second;
  return *registry;
}

}  // namespace adaptsph::testing
