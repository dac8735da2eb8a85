#pragma once
// Input errors in compiler style: "file:line:column: error: ...", the source line, a caret, notes.
#include <adaptsph/export.hpp>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace adaptsph {

/// The text of one deck file (or of the command line), kept so errors can quote it.
struct ADAPTSPH_API SourceFile {
  std::string name;  ///< path as the user gave it, or "<command line>"
  std::string text;
  std::string line(int line_number) const;  ///< 1-based; empty past the end
};

struct ADAPTSPH_API SourceLocation {
  std::shared_ptr<const SourceFile> file;
  int line = 0;    ///< 1-based; 0 = no location
  int column = 0;  ///< 1-based
  int length = 1;  ///< characters to underline

  bool known() const { return file && line > 0; }
  std::string str() const;  ///< "file:line:column"
};

struct ADAPTSPH_API Diagnostic {
  enum class Severity { error, warning, note };
  Severity severity = Severity::error;
  SourceLocation location;
  std::string message;
  std::vector<std::string> notes;

  /// The message with its location, the quoted source line, a caret line, and the notes.
  std::string format() const;
};

/// Collects every problem found in one pass, so the user sees them all at once.
class ADAPTSPH_API Diagnostics {
 public:
  Diagnostic& error(SourceLocation where, std::string message);
  Diagnostic& warning(SourceLocation where, std::string message);

  bool has_errors() const { return error_count_ > 0; }
  int error_count() const { return error_count_; }
  const std::vector<Diagnostic>& all() const { return list_; }
  /// Every diagnostic, then a closing summary line.
  std::string format(const std::string& closing = "nothing was run") const;
  void append(const Diagnostics& other);

 private:
  std::vector<Diagnostic> list_;
  int error_count_ = 0;
};

/// Thrown when input is wrong; carries every diagnostic collected so far.
class ADAPTSPH_API InputError : public std::runtime_error {
 public:
  explicit InputError(Diagnostics d);
  InputError(SourceLocation where, std::string message, std::vector<std::string> notes = {});
  // Out of line, so an InputError thrown by a module library is destroyed by framework code even
  // after that library is unloaded.
  ~InputError() override;
  const Diagnostics& diagnostics() const { return diagnostics_; }

 private:
  Diagnostics diagnostics_;
};

/// The candidate closest to `word` by edit distance, or "" when none is plausibly meant.
ADAPTSPH_API std::string nearest(const std::string& word, const std::vector<std::string>& candidates);
/// "did you mean 'x'? valid: a, b, c" (the first part only when a near match exists).
ADAPTSPH_API std::string suggestion_note(const std::string& word,
                                         const std::vector<std::string>& candidates,
                                         const std::string& valid_label = "valid");
/// "a length", "an output".
ADAPTSPH_API std::string with_article(const std::string& noun);
ADAPTSPH_API std::string join(const std::vector<std::string>& items, const std::string& sep = ", ");

}  // namespace adaptsph
