// The progress display of `adaptsph run` (tools/cli/progress.hpp), driven by a clock the test sets.
#include "progress.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

using adaptsph::cli::format_duration;
using adaptsph::cli::format_progress;
using adaptsph::cli::Progress;
using adaptsph::cli::ProgressSample;

namespace {

ProgressSample at(long long step, double time, double end_time = 1.0) {
  ProgressSample s;
  s.step = step;
  s.time = time;
  s.dt = step > 0 ? 1e-3 : 0.0;
  s.end_time = end_time;
  s.max_steps = 1000000000;
  s.particles = 800;
  return s;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// Counts the flushes that reach it, and what had arrived by each.
struct FlushCounter : std::stringbuf {
  std::vector<std::string> at_flush;
  int sync() override {
    at_flush.push_back(str());
    return 0;
  }
};

}  // namespace

TEST(ProgressFormat, ShowsStepTimeShareStepParticlesAndEta) {
  ProgressSample s = at(120, 0.3);
  EXPECT_EQ(format_progress(s, 12.4), "step 120, t = 0.3 s (30.0 %), dt = 0.001 s, 800 particles, ETA 12 s");
  EXPECT_EQ(format_progress(at(0, 0.0), std::nullopt), "step 0, t = 0 s (0.0 %), 800 particles")
      << "no step taken yet: no dt";
  s.children = 1234;
  s.merges = 56;
  EXPECT_EQ(format_progress(s, std::nullopt),
            "step 120, t = 0.3 s (30.0 %), dt = 0.001 s, 800 particles, 1234 children made, 56 merges");
}

TEST(ProgressFormat, Durations) {
  EXPECT_EQ(format_duration(0.2), "0 s");
  EXPECT_EQ(format_duration(59.4), "59 s");
  EXPECT_EQ(format_duration(200), "3 min 20 s");
  EXPECT_EQ(format_duration(2 * 3600 + 5 * 60 + 10), "2 h 05 min");
}

// A file or pipe gets a line at each 5 % of the end time, no more than one a second, and at least
// one a minute; each line is flushed as it is written.
TEST(ProgressLines, EveryFivePercentAtMostOnceASecondFlushed) {
  FlushCounter buf;
  std::ostream out(&buf);
  double now = 100.0;
  Progress p(out, {}, [&] { return now; });
  // 1000 steps of 1 ms sim time, 10 ms of wall time each: a 10 s run.
  for (int k = 0; k <= 1000; ++k) {
    now = 100.0 + k / 100.0;  // exact at whole seconds
    p.update(at(k, k * 1e-3));
  }
  p.finish();
  const auto lines = lines_of(buf.str());
  ASSERT_EQ(lines.size(), 11u) << buf.str();  // 0 %, then every 10 %: 5 % of this run is 0.5 s
  EXPECT_EQ(lines[0], "step 0, t = 0 s (0.0 %), 800 particles");
  EXPECT_EQ(lines[1].rfind("step 100, t = 0.1 s (10.0 %)", 0), 0u) << lines[1];
  EXPECT_NE(lines[1].find("ETA 9 s"), std::string::npos) << "1 s for 10 %: 9 s to go\n" << lines[1];
  EXPECT_EQ(lines.back().rfind("step 1000, t = 1 s (100.0 %)", 0), 0u) << lines.back();
  EXPECT_EQ(lines.back().find("ETA"), std::string::npos);
  EXPECT_EQ(buf.str().find('\r'), std::string::npos);
  ASSERT_EQ(buf.at_flush.size(), lines.size()) << "one flush per line";
  EXPECT_EQ(buf.at_flush[0], lines[0] + "\n");

  // A slow run: 5 % of the end time takes five minutes, still a line every minute.
  FlushCounter slow_buf;
  std::ostream slow_out(&slow_buf);
  now = 0.0;
  Progress slow(slow_out, {}, [&] { return now; });
  for (int k = 0; k <= 100; ++k) {  // 0.1 % of the end time each, 6 s of wall time each
    now = 6.0 * k;
    slow.update(at(k, k * 1e-3));
  }
  const auto slow_lines = lines_of(slow_buf.str());
  ASSERT_EQ(slow_lines.size(), 11u) << slow_buf.str();  // t = 0, then each 10 steps (60 s)
  EXPECT_EQ(slow_lines[1].rfind("step 10,", 0), 0u) << slow_lines[1];
  EXPECT_EQ(slow_lines[10].rfind("step 100,", 0), 0u) << slow_lines[10];
}

// A run that stops early shows where it got to.
TEST(ProgressLines, FinishShowsTheLastStepOnce) {
  std::ostringstream out;
  double now = 0.0;
  Progress p(out, {}, [&] { return now; });
  p.update(at(0, 0.0));
  now = 0.1;
  p.update(at(7, 0.007));
  p.finish();
  p.finish();
  const auto lines = lines_of(out.str());
  ASSERT_EQ(lines.size(), 2u) << out.str();
  EXPECT_EQ(lines[1].rfind("step 7, t = 0.007 s (0.7 %)", 0), 0u) << lines[1];
}

// A terminal gets one line, drawn over itself at most once a second; a shorter line blanks the
// rest of a longer one; the last step ends the line.
TEST(ProgressRedraw, OnceASecondOverItself) {
  std::ostringstream out;
  double now = 0.0;
  Progress::Options o;
  o.mode = Progress::Mode::redraw;
  Progress p(out, o, [&] { return now; });
  p.update(at(0, 0.0));
  EXPECT_EQ(out.str(), "\rstep 0, t = 0 s (0.0 %), 800 particles");
  for (int k = 1; k <= 9; ++k) {
    now = 0.1 * k;
    p.update(at(k, 0.01 * k));
  }
  EXPECT_EQ(out.str(), "\rstep 0, t = 0 s (0.0 %), 800 particles") << "nothing redrawn within the second";
  now = 1.0;
  p.update(at(10, 0.1));
  const std::string second = "step 10, t = 0.1 s (10.0 %), dt = 0.001 s, 800 particles, ETA 9 s";
  EXPECT_EQ(out.str(), "\rstep 0, t = 0 s (0.0 %), 800 particles\r" + second);
  now = 2.0;
  ProgressSample shorter = at(11, 0.11);
  shorter.dt = 0.0;  // drops ", dt = ...": the line gets shorter
  p.update(shorter);
  const std::string third = "step 11, t = 0.11 s (11.0 %), 800 particles, ETA 16 s";
  ASSERT_LT(third.size(), second.size());
  EXPECT_EQ(out.str().substr(out.str().rfind('\r')), "\r" + third + std::string(second.size() - third.size(), ' '));
  now = 2.1;
  p.update(at(100, 1.0));
  EXPECT_EQ(out.str().back(), '\n') << "the last step is drawn at once and ends the line";
  EXPECT_NE(out.str().find("\rstep 100, t = 1 s (100.0 %)"), std::string::npos) << out.str();
  const std::size_t before = out.str().size();
  p.finish();
  EXPECT_EQ(out.str().size(), before) << "nothing left to show";
}

TEST(ProgressRedraw, FitsTheTerminalWidth) {
  std::ostringstream out;
  double now = 0.0;
  Progress::Options o;
  o.mode = Progress::Mode::redraw;
  o.width = 20;
  Progress p(out, o, [&] { return now; });
  p.update(at(0, 0.0));
  EXPECT_EQ(out.str(), "\rstep 0, t = 0 s (0.");
}

// A log line written while the progress line is shown replaces it, and the progress line comes
// back at the next step, without waiting out the second; each log line is flushed.
TEST(ProgressRedraw, LogLinesClearTheProgressLineAndAreFlushed) {
  FlushCounter buf;
  std::ostream out(&buf);
  double now = 0.0;
  Progress::Options o;
  o.mode = Progress::Mode::redraw;
  Progress p(out, o, [&] { return now; });
  p.log() << "Running 'x'\n";
  ASSERT_FALSE(buf.at_flush.empty());
  EXPECT_EQ(buf.at_flush.back(), "Running 'x'\n");
  p.update(at(0, 0.0));
  const std::string first = "step 0, t = 0 s (0.0 %), 800 particles";
  now = 0.2;
  p.log() << "VTK output: 3 files" << '\n';
  EXPECT_EQ(buf.str(), "Running 'x'\n\r" + first + "\r" + std::string(first.size(), ' ') + "\rVTK output: 3 files\n");
  EXPECT_EQ(buf.at_flush.back(), buf.str()) << "flushed at the end of the log line";
  now = 0.3;
  p.update(at(1, 0.001));
  EXPECT_EQ(buf.str().substr(buf.str().rfind('\n') + 1).rfind("\rstep 1, t = 0.001 s", 0), 0u) << buf.str();
}
