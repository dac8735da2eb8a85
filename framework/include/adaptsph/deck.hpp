#pragma once
// The deck language: hierarchical blocks "[Name] key = value ... []", "#" comments,
// "!include file", top-level variables, and command-line overrides "Block/sub/key=value".
#include <adaptsph/diagnostics.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace adaptsph {

struct ADAPTSPH_API DeckEntry {
  std::string key;
  std::string value;            ///< without surrounding quotes
  SourceLocation key_location;
  SourceLocation value_location;
  bool quoted = false;
};

struct ADAPTSPH_API DeckBlock {
  std::string name;  ///< "" for the root
  std::string path;  ///< "Materials/steel/Strength"; "" for the root
  SourceLocation location;
  std::vector<DeckEntry> entries;
  std::vector<DeckBlock> children;

  const DeckEntry* find(const std::string& key) const;
  DeckEntry* find(const std::string& key);
  const DeckBlock* child(const std::string& name) const;
  DeckBlock* child(const std::string& name);
  std::vector<std::string> child_names() const;
  std::vector<std::string> keys() const;
};

struct ADAPTSPH_API Deck {
  DeckBlock root;                ///< top-level entries are the deck's variables
  std::filesystem::path main_file;
  std::vector<std::string> files;  ///< every file read, includes too
};

/// Limits that keep hostile input from exhausting the machine.
struct DeckLimits {
  int max_depth = 64;
  std::size_t max_file_size = 16u << 20;
  int max_include_depth = 32;
  int max_errors = 50;
};

/// Parses a deck file and its includes. Throws InputError with every syntax error found.
ADAPTSPH_API Deck parse_deck_file(const std::filesystem::path& path, const DeckLimits& limits = {});
/// Parses deck text held in memory; includes are resolved against `base_dir`.
ADAPTSPH_API Deck parse_deck_text(const std::string& text, const std::string& name,
                                  const std::filesystem::path& base_dir = ".", const DeckLimits& limits = {});

/// Applies "Block/sub/key=value" (or "variable=value") overrides in order; a missing block is an
/// error with a suggestion. Throws InputError listing every bad override.
ADAPTSPH_API void apply_overrides(Deck& deck, const std::vector<std::string>& overrides);

/// One override written elsewhere than on the command line (a case of a study file): its errors
/// point at where it was written. A variable the deck does not define is an error (a new one
/// would be read by nothing); a block's schema refuses an unknown key when the plan is built.
struct ADAPTSPH_API DeckOverride {
  std::string path;  ///< "Block/sub/key", or a variable's name
  std::string value;
  SourceLocation key_location, value_location;
  bool quoted = false;
};
ADAPTSPH_API void apply_located_overrides(Deck& deck, const std::vector<DeckOverride>& overrides);

}  // namespace adaptsph
