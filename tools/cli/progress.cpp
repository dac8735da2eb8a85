#include "progress.hpp"

#include <adaptsph/simulation.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace adaptsph::cli {

double ProgressSample::fraction() const {
  if (!(end_time > 0.0)) return 1.0;
  return std::clamp(time / end_time, 0.0, 1.0);
}

bool ProgressSample::last() const {
  return time >= end_time * (1.0 - 1e-12) || (max_steps > 0 && step >= max_steps);
}

ProgressSample progress_sample(const Simulation& sim) {
  ProgressSample s;
  s.step = sim.step;
  s.time = sim.time;
  s.dt = sim.step > 0 ? sim.dt : 0.0;
  s.end_time = sim.settings().end_time;
  s.max_steps = sim.settings().max_steps;
  s.particles = sim.particles.size();
  // Published by the refinement and coarsening drivers from their setup on, so present exactly
  // when the deck has [Refinement] or [Coarsening].
  if (auto it = sim.monitors.find("refinement/children_total"); it != sim.monitors.end()) s.children = it->second;
  if (auto it = sim.monitors.find("coarsening/merges_total"); it != sim.monitors.end()) s.merges = it->second;
  return s;
}

std::string format_duration(double seconds) {
  char buf[48];
  const long long s = std::llround(std::max(0.0, seconds));
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%lld s", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%lld min %02lld s", s / 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%lld h %02lld min", s / 3600, s % 3600 / 60);
  return buf;
}

std::string format_progress(const ProgressSample& s, std::optional<double> eta_seconds) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "step %lld, t = %.4g s (%.1f %%)", s.step, s.time, 100.0 * s.fraction());
  std::string line = buf;
  if (s.dt > 0.0) {
    std::snprintf(buf, sizeof buf, ", dt = %.3g s", s.dt);
    line += buf;
  }
  line += ", " + std::to_string(s.particles) + " particles";
  if (s.children) line += ", " + std::to_string(std::llround(*s.children)) + " children made";
  if (s.merges) line += ", " + std::to_string(std::llround(*s.merges)) + " merges";
  if (eta_seconds) line += ", ETA " + format_duration(*eta_seconds);
  return line;
}

double Progress::steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Progress::Progress(std::ostream& out, Options options, Clock clock)
    : out_(out), options_(options), clock_(std::move(clock)), buffer_(*this), log_(&buffer_) {}

Progress::~Progress() = default;

Progress::LogBuffer::int_type Progress::LogBuffer::overflow(int_type c) {
  if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
  if (line_start_) owner_.clear_line();
  const char ch = traits_type::to_char_type(c);
  owner_.out_.put(ch);
  line_start_ = ch == '\n';
  if (line_start_) owner_.out_.flush();
  return c;
}

void Progress::clear_line() {
  if (drawn_ == 0) return;
  out_ << '\r' << std::string(drawn_, ' ') << '\r';
  drawn_ = 0;
  redraw_now_ = true;
}

std::optional<double> Progress::eta(const ProgressSample& s, double now) const {
  const double done = s.time - start_time_, elapsed = now - start_wall_;
  if (s.last() || !(done > 0.0) || !(elapsed > 0.0)) return std::nullopt;
  double left = elapsed * (s.end_time - s.time) / done;
  // A step limit that ends the run before the end time shortens the wait.
  if (s.max_steps > 0 && s.step > 0) left = std::min(left, elapsed * double(s.max_steps - s.step) / double(s.step));
  return std::max(0.0, left);
}

void Progress::show(const ProgressSample& s, double now) {
  std::string line = format_progress(s, eta(s, now));
  if (options_.mode == Mode::redraw) {
    if (options_.width > 1 && line.size() >= options_.width) line.resize(options_.width - 1);
    const std::size_t pad = drawn_ > line.size() ? drawn_ - line.size() : 0;
    out_ << '\r' << line << std::string(pad, ' ');
    drawn_ = line.size() + pad;
    if (s.last()) {
      out_ << '\n';
      drawn_ = 0;
    }
  } else {
    out_ << line << '\n';
    next_mark_ = (std::floor(s.fraction() / options_.line_fraction + 1e-9) + 1.0) * options_.line_fraction;
  }
  out_.flush();
  last_shown_ = now;
  shown_any_ = true;
  redraw_now_ = false;
  latest_shown_ = true;
}

void Progress::update(const ProgressSample& s) {
  const double now = clock_();
  if (!started_) {
    started_ = true;
    start_wall_ = now;
    start_time_ = s.time;
  }
  latest_ = s;
  latest_shown_ = false;
  const double since = now - last_shown_;
  bool due = false;
  if (!shown_any_ || s.last())
    due = true;  // the run has started, or it is over
  else if (options_.mode == Mode::redraw)
    due = redraw_now_ || since >= options_.redraw_interval;
  else
    due = since >= options_.max_line_interval ||
          (s.fraction() >= next_mark_ - 1e-12 && since >= options_.min_line_interval);
  if (due) show(s, now);
}

void Progress::finish() {
  if (latest_ && !latest_shown_) show(*latest_, clock_());
  if (drawn_ > 0) {
    out_ << '\n';
    out_.flush();
    drawn_ = 0;
  }
}

}  // namespace adaptsph::cli
