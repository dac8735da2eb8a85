// When an output that writes at intervals of simulated time writes: at the start, whenever
// `interval` has passed since its last due time (every step when it is 0), and at the end time.
// Shared by output/vtk and output/picture, so that their files fall on the same times.
// Internal to the output modules.
#pragma once

#include <adaptsph/simulation.hpp>
#include <adaptsph/state.hpp>

#include <algorithm>

namespace adaptsph::output {

class OutputSchedule {
 public:
  explicit OutputSchedule(double interval) : interval_(interval) {}
  void restart() { next_ = 0.0; }
  bool due(const Simulation& sim) const {
    return sim.time + 1e-12 * std::max(1.0, interval_) >= next_ || sim.time >= sim.settings().end_time * (1 - 1e-12);
  }
  /// The next due time, for a checkpoint.
  void save(StateWriter& w) const { w.write("next_output_time", next_); }
  void restore(const StateReader& r) { next_ = r.real("next_output_time"); }
  /// After writing at `time`: the next due time lies beyond it.
  void wrote(double time) {
    if (interval_ > 0)
      while (next_ <= time * (1 + 1e-12)) next_ += interval_;
  }

 private:
  double interval_;
  double next_ = 0.0;
};

}  // namespace adaptsph::output
