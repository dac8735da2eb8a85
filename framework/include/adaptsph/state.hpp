#pragma once
// What a module keeps between steps beyond the particle fields (a counter, an accumulated impulse,
// an output's position in its files), saved into a checkpoint and read back on restart. Each
// module writes named values into a group of its own; the checkpoint's file format (HDF5) stays
// behind these interfaces, so modules never include it. A module without such state does nothing.
#include <adaptsph/export.hpp>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace adaptsph {

class ADAPTSPH_API StateWriter {
 public:
  virtual ~StateWriter();
  virtual void write(const std::string& name, std::span<const double> values) = 0;
  virtual void write(const std::string& name, std::span<const std::int64_t> values) = 0;
  virtual void write(const std::string& name, const std::string& text) = 0;
  void write(const std::string& name, double value) { write(name, std::span<const double>(&value, 1)); }
  void write(const std::string& name, std::int64_t value) { write(name, std::span<const std::int64_t>(&value, 1)); }
  /// Several strings, kept in order (column names, file names).
  void write(const std::string& name, const std::vector<std::string>& texts);
};

/// Reads what the matching StateWriter wrote; a name that was not written throws RunError naming
/// the module's group and the name (a checkpoint from another version of the module).
class ADAPTSPH_API StateReader {
 public:
  virtual ~StateReader();
  virtual bool has(const std::string& name) const = 0;
  virtual std::vector<double> reals(const std::string& name) const = 0;
  virtual std::vector<std::int64_t> integers(const std::string& name) const = 0;
  virtual std::string text(const std::string& name) const = 0;
  double real(const std::string& name) const;
  std::int64_t integer(const std::string& name) const;
  std::vector<std::string> texts(const std::string& name) const;
};

}  // namespace adaptsph
