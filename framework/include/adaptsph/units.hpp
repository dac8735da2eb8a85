#pragma once
// Physical dimensions and SI unit suffixes for deck values ("210 GPa", "7700 kg/m^3").
#include <adaptsph/export.hpp>

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace adaptsph {

/// Exponents of the SI base units length, mass, time and temperature.
struct ADAPTSPH_API Dimension {
  int length = 0, mass = 0, time = 0, temperature = 0;

  constexpr bool operator==(const Dimension&) const = default;
  constexpr Dimension operator*(const Dimension& o) const {
    return {length + o.length, mass + o.mass, time + o.time, temperature + o.temperature};
  }
  constexpr Dimension operator/(const Dimension& o) const {
    return {length - o.length, mass - o.mass, time - o.time, temperature - o.temperature};
  }
  constexpr Dimension pow(int p) const { return {length * p, mass * p, time * p, temperature * p}; }
  constexpr bool dimensionless() const { return *this == Dimension{}; }

  /// A readable name ("pressure", "velocity") or the SI unit for unnamed dimensions.
  std::string name() const;
  /// The SI unit of this dimension ("Pa", "m/s", "kg/m^3", "1" when dimensionless).
  std::string si_unit() const;
};

namespace dim {
inline constexpr Dimension none{};
inline constexpr Dimension length{1, 0, 0, 0};
inline constexpr Dimension mass{0, 1, 0, 0};
inline constexpr Dimension time{0, 0, 1, 0};
inline constexpr Dimension temperature{0, 0, 0, 1};
inline constexpr Dimension area = length.pow(2);
inline constexpr Dimension volume = length.pow(3);
inline constexpr Dimension velocity = length / time;
inline constexpr Dimension acceleration = velocity / time;
inline constexpr Dimension frequency = none / time;  // also a strain rate
inline constexpr Dimension density = mass / volume;
inline constexpr Dimension force = mass * acceleration;
inline constexpr Dimension pressure = force / area;  // also a stress or an elastic modulus
inline constexpr Dimension energy = force * length;
inline constexpr Dimension power = energy / time;
inline constexpr Dimension specific_heat = energy / (mass * temperature);
inline constexpr Dimension force_per_length = force / length;
}  // namespace dim

/// A unit suffix: value_SI = factor * value + offset (offset only for °C).
struct ADAPTSPH_API Unit {
  double factor = 1.0;
  double offset = 0.0;
  Dimension dimension;
};

/// Parses a unit expression such as "GPa", "kg/m^3", "m/s^2", "1/s", "J/(kg K)", "degC".
/// Returns nothing and sets `error` when the text is not a unit.
ADAPTSPH_API std::optional<Unit> parse_unit(std::string_view text, std::string* error = nullptr);

}  // namespace adaptsph
