#pragma once
// The progress of `adaptsph run`: step, t, dt, % of the end time, particles, what refinement and
// coarsening did so far, and the wall time left. It belongs to the command line, not the
// framework: run() reports every step through its StageObserver, and how that is shown (one line
// redrawn on a terminal, flushed lines in a log file) is a matter of the terminal the tool writes to.
#include <cstddef>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <ostream>
#include <streambuf>
#include <string>

namespace adaptsph {
class Simulation;
}

namespace adaptsph::cli {

/// What one progress line shows.
struct ProgressSample {
  long long step = 0;
  double time = 0.0;
  double dt = 0.0;  ///< 0 before the first step
  double end_time = 0.0;
  long long max_steps = 0;  ///< 0: no limit
  std::size_t particles = 0;
  /// refinement/children_total and coarsening/merges_total; only for decks that adapt.
  std::optional<double> children, merges;

  double fraction() const;  ///< of the end time, in [0, 1]
  /// The run loop's end condition (run() in framework/src/setup.cpp): this was the last step.
  bool last() const;
};
ProgressSample progress_sample(const Simulation& sim);

/// "45 s", "3 min 20 s", "2 h 05 min".
std::string format_duration(double seconds);
/// "step 120, t = 0.012 s (30.0 %), dt = 0.0001 s, 800 particles, ETA 2 s"; no line end.
std::string format_progress(const ProgressSample& s, std::optional<double> eta_seconds);

class Progress {
 public:
  enum class Mode {
    redraw,  ///< a terminal: one line, drawn over itself (\r) at most every redraw_interval
    lines,   ///< a file or pipe: a line every line_fraction of the end time, flushed at once
  };
  struct Options {
    Mode mode = Mode::lines;
    double redraw_interval = 1.0;     ///< s of wall time
    double line_fraction = 0.05;      ///< of the end time
    double min_line_interval = 1.0;   ///< s of wall time: a fast run does not fill its log
    double max_line_interval = 60.0;  ///< s of wall time: a slow run still shows it is alive
    std::size_t width = 0;            ///< columns the redrawn line must fit in; 0: any
  };
  using Clock = std::function<double()>;  ///< wall time in seconds, monotonic
  static double steady_seconds();

  Progress(std::ostream& out, Options options, Clock clock = steady_seconds);
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress();

  /// The stream to give run() for its log: it writes to the same output, flushes each line as it
  /// ends (a killed run's log shows how far it got), and first clears a redrawn progress line.
  std::ostream& log() { return log_; }

  /// After each step (and once before the first).
  void update(const ProgressSample& s);
  /// The run ended or stopped: shows the last sample if it is not shown, ends a redrawn line.
  void finish();

 private:
  class LogBuffer : public std::streambuf {
   public:
    explicit LogBuffer(Progress& owner) : owner_(owner) {}

   protected:
    int_type overflow(int_type c) override;

   private:
    Progress& owner_;
    bool line_start_ = true;
  };

  void show(const ProgressSample& s, double now);
  void clear_line();
  std::optional<double> eta(const ProgressSample& s, double now) const;

  std::ostream& out_;
  Options options_;
  Clock clock_;
  LogBuffer buffer_;
  std::ostream log_;
  bool started_ = false, shown_any_ = false;
  double start_wall_ = 0.0, start_time_ = 0.0;
  double last_shown_ = 0.0;  ///< wall time
  double next_mark_ = 0.0;   ///< the fraction of the end time at which the next line is due
  std::size_t drawn_ = 0;    ///< characters of the redrawn line on screen now; 0: none
  bool redraw_now_ = false;  ///< a log line wiped the progress line: draw it again at once
  std::optional<ProgressSample> latest_;
  bool latest_shown_ = false;
};

}  // namespace adaptsph::cli
