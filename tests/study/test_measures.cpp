// How quantities are read from a history: each measure on a series with a known answer.
#include "series.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace dim = adaptsph::dim;
using namespace adaptsph::study;

namespace {

constexpr double kPeriod = 0.25;

// y = sin(2 pi t / T) sampled at 401 rows over two periods; f rises to 10 at t = 0.2, then falls.
History history() {
  History h;
  h.names = {"time", "mean:position_y:tip", "force"};
  for (int i = 0; i <= 400; ++i) {
    const double t = 0.5 * i / 400;
    const double f = t < 0.2 ? 50 * t : 10 - 100 * (t - 0.2);
    h.rows.push_back({t, std::sin(2 * std::numbers::pi * t / kPeriod), f});
  }
  return h;
}

Quantity quantity(const std::string& name, Measure m, const std::string& of) {
  Quantity q;
  q.name = name;
  q.measure = m;
  q.of = of;
  q.at = "time";
  q.unit_text = "1";
  return q;
}

Study study() {
  Study s;
  s.columns = {{"time", "time", dim::time, {}}, {"y", "mean:position_y:tip", dim::length, {}}, {"f", "force", dim::force, {}}};
  s.series = {{"y_mm", "y * 1000", {}}};
  Quantity half = quantity("half", Measure::crossing, "y");
  half.from_start = true;
  Quantity second = quantity("second", Measure::crossing, "y");
  second.from_start = true;
  second.count = 2;
  Quantity peak = quantity("early_peak", Measure::max, "y_mm");
  peak.where = "time < 0.1";
  Quantity low = quantity("low", Measure::min, "y");
  Quantity at = quantity("at", Measure::at_time, "f");
  at.time = 0.1;
  Quantity drop = quantity("drop", Measure::drop, "f");
  drop.fraction = 0.5;
  drop.after = 5;
  Quantity last = quantity("last", Measure::final, "f");
  Quantity period = quantity("period", Measure::expression, "");
  period.value = "2 * half";
  Quantity never = quantity("never", Measure::crossing, "y");
  never.level = 2;
  s.quantities = {half, second, peak, low, at, drop, last, period, never};
  return s;
}

TEST(Measures, EachMeasureReadsWhatItSays) {
  const Study s = study();
  const Case c;
  const auto m = measure_case(s, c, history(), false);
  ASSERT_EQ(m.size(), s.quantities.size());
  const double row_dt = 0.5 / 400;
  EXPECT_NEAR(*m[0].value, kPeriod / 2, 1e-9);  // a zero of the sampled sine lies on a row
  EXPECT_NEAR(*m[1].value, kPeriod, 1e-9);
  EXPECT_NEAR(*m[2].value, 1000.0, 1e-6);       // sin = 1 at t = T/4 = 0.0625 < 0.1
  EXPECT_NEAR(*m[3].value, -1.0, 1e-9);
  EXPECT_NEAR(*m[4].value, 5.0, 1e-9);          // f = 50 t, interpolated at 0.1
  // f first falls below 5 (half its peak 10) at t = 0.25: the first row past it.
  EXPECT_GE(*m[5].value, 0.25);
  EXPECT_LT(*m[5].value, 0.25 + row_dt + 1e-12);
  EXPECT_NEAR(*m[6].value, 10 - 100 * 0.3, 1e-9);
  EXPECT_NEAR(*m[7].value, kPeriod, 1e-9);
  EXPECT_FALSE(m[8].value);
  EXPECT_EQ(m[8].note, "no crossing");
}

TEST(Measures, ADropNotSeenIsTheEndOfARunThatStopped) {
  Study s = study();
  s.quantities[5].after = 100;  // the peak never passes 100: no drop counts
  const Case c;
  EXPECT_FALSE(measure_case(s, c, history(), false)[5].value);
  const auto stopped = measure_case(s, c, history(), true)[5];
  ASSERT_TRUE(stopped.value);
  EXPECT_DOUBLE_EQ(*stopped.value, 0.5);
  EXPECT_EQ(stopped.note, "the run stopped");
}

TEST(Measures, AMissingColumnIsNamedWithTheNearestOne) {
  Study s = study();
  s.columns[1].column = "mean:position_y:tips";
  const Case c;
  try {
    measure_case(s, c, history(), false);
    ADD_FAILURE() << "a missing column was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no column 'mean:position_y:tips'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("did you mean 'mean:position_y:tip'"), std::string::npos) << e.what();
  }
}

}  // namespace
