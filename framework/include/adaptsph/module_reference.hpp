#pragma once
// Human-readable views of the registry, all generated from the modules' schemas.
#include <adaptsph/registry.hpp>

#include <iosfwd>

namespace adaptsph {

/// `adaptsph list`: one line per module, grouped by category.
ADAPTSPH_API void print_module_list(std::ostream& out, const Registry& registry, const std::string& category = "");
/// `adaptsph describe`: a module's documentation and every parameter.
ADAPTSPH_API void print_module_description(std::ostream& out, const ModuleEntry& entry);
/// docs/modules.md: the framework blocks and every module, as Markdown.
ADAPTSPH_API void write_markdown_reference(std::ostream& out, const Registry& registry);

}  // namespace adaptsph
