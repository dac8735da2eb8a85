#include "runner.hpp"

#include "progress.hpp"

#include <adaptsph/fingerprint.hpp>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>
#include <thread>

namespace adaptsph::study {

namespace fs = std::filesystem;

namespace {

std::map<std::string, std::string> read_key_values(const fs::path& path) {
  std::map<std::string, std::string> kv;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find(" = ");
    if (eq != std::string::npos) kv[line.substr(0, eq)] = line.substr(eq + 3);
  }
  return kv;
}

double number(const std::map<std::string, std::string>& kv, const std::string& key) {
  const auto it = kv.find(key);
  return it == kv.end() ? 0.0 : std::strtod(it->second.c_str(), nullptr);
}

// The keys `run --summary` writes, which a record repeats.
void read_run_size(const std::map<std::string, std::string>& kv, Record& r) {
  r.steps = static_cast<long long>(number(kv, "steps"));
  r.time = number(kv, "time");
  r.end_time = number(kv, "end_time");
  r.particles_initial = number(kv, "particles_initial");
  r.particles_peak = number(kv, "particles_peak");
  r.particles_final = number(kv, "particles_final");
  r.particle_steps = number(kv, "particle_steps");
}

// The last progress percentage `adaptsph run` wrote into its log: "... (45.0 %) ...".
double log_fraction(const fs::path& log) {
  std::ifstream in(log, std::ios::binary | std::ios::ate);
  if (!in) return 0.0;
  const std::streamoff size = in.tellg();
  const std::streamoff from = std::max<std::streamoff>(0, size - 4096);
  in.seekg(from);
  std::string tail(static_cast<std::size_t>(size - from), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  const auto mark = tail.rfind(" %)");
  if (mark == std::string::npos) return 0.0;
  const auto open = tail.rfind('(', mark);
  if (open == std::string::npos) return 0.0;
  return std::strtod(tail.c_str() + open + 1, nullptr) / 100.0;
}

// The lines of a failed run's log that say why: its error lines and their notes.
std::string diagnosis_from_log(const fs::path& log) {
  std::ifstream in(log);
  std::string line, out;
  std::vector<std::string> last;
  bool in_error = false;
  while (std::getline(in, line)) {
    if (line.rfind("error", 0) == 0 || line.find(": error: ") != std::string::npos || line.rfind("internal error", 0) == 0) {
      in_error = true;
      out += (out.empty() ? "" : " | ") + line;
    } else if (in_error && line.rfind("note", 0) == 0) {
      out += " | " + line;
    }
    last.push_back(line);
    if (last.size() > 3) last.erase(last.begin());
  }
  if (out.empty())
    for (const auto& l : last) out += (out.empty() ? "" : " | ") + l;
  return out.size() > 600 ? out.substr(0, 600) + "..." : out;
}

struct Running {
  std::size_t index;
  pid_t pid;
  double started;  // steady seconds
};

double now() { return cli::Progress::steady_seconds(); }

}  // namespace

std::optional<Record> read_record(const fs::path& path) {
  if (!fs::exists(path)) return std::nullopt;
  const auto kv = read_key_values(path);
  if (!kv.count("key") || !kv.count("status")) return std::nullopt;
  Record r;
  r.key = kv.at("key");
  r.status = kv.at("status");
  r.exit_code = static_cast<int>(number(kv, "exit_code"));
  if (kv.count("diagnosis")) r.diagnosis = kv.at("diagnosis");
  r.wall_seconds = number(kv, "wall_seconds");
  r.cpu_seconds = number(kv, "cpu_seconds");
  r.peak_memory_mib = number(kv, "peak_memory_mib");
  read_run_size(kv, r);
  return r;
}

void write_record(const fs::path& path, const Record& r) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out.precision(10);
    out << "key = " << r.key << "\nstatus = " << r.status << "\nexit_code = " << r.exit_code
        << "\nwall_seconds = " << r.wall_seconds << "\ncpu_seconds = " << r.cpu_seconds
        << "\npeak_memory_mib = " << r.peak_memory_mib << "\nsteps = " << r.steps << "\ntime = " << r.time
        << "\nend_time = " << r.end_time << "\nparticles_initial = " << r.particles_initial
        << "\nparticles_peak = " << r.particles_peak << "\nparticles_final = " << r.particles_final
        << "\nparticle_steps = " << r.particle_steps << '\n';
    if (!r.diagnosis.empty()) out << "diagnosis = " << r.diagnosis << '\n';
  }
  fs::rename(tmp, path);  // a study killed while writing leaves no half record
}

fs::path case_directory(const Study& study, const Case& c) { return study.output_directory / "cases" / c.directory; }
fs::path case_output(const Study& study, const Case& c) { return case_directory(study, c) / "output"; }

std::string case_key(const Study& study, const Case& c, const std::string& build) {
  Fingerprint f;
  const Deck deck = parse_deck_file(c.deck);
  for (const auto& file : deck.files) {
    f.add(file);
    f.add_file(file);
  }
  for (const auto& o : c.override_arguments()) f.add(o);
  f.add(std::to_string(study.threads));
  f.add(build);
  return f.hex();
}


namespace {

class Runner {
 public:
  Runner(const Study& study, const RunOptions& options) : study_(study), options_(options) {}

  std::vector<Record> run() {
    const std::string build = build_fingerprint();
    records_.resize(study_.cases.size());
    std::vector<std::size_t> queue;
    for (std::size_t i = 0; i < study_.cases.size(); ++i) {
      const Case& c = study_.cases[i];
      keys_.push_back(case_key(study_, c, build));
      const auto old = read_record(case_directory(study_, c) / "case.record");
      if (old && old->key == keys_[i] && old->has_result()) {
        records_[i] = *old;
        records_[i].reused = true;
        ++reused_;
      } else {
        queue.push_back(i);
      }
    }
    total_ = study_.cases.size();
    say("study " + study_.file.filename().string() + ": " + std::to_string(total_) + " cases, " +
        std::to_string(reused_) + " done before (same deck and build), " + std::to_string(queue.size()) +
        " to run, up to " + std::to_string(options_.jobs) + " at a time, " + std::to_string(study_.threads) +
        " thread(s) each");
    std::size_t next = 0;
    double last_status = now();
    while (next < queue.size() || !running_.empty()) {
      while (next < queue.size() && static_cast<int>(running_.size()) < options_.jobs) start(queue[next++]);
      reap();
      const double t = now();
      if (options_.redraw ? t - last_status >= 1.0 : t - last_status >= 60.0) {
        status(queue, next);
        last_status = t;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    if (options_.redraw) clear();
    return records_;
  }

 private:
  void say(const std::string& line) {
    if (!options_.out) return;
    if (options_.redraw) clear();
    *options_.out << line << '\n' << std::flush;
  }
  void clear() {
    if (drawn_ && options_.out) *options_.out << '\r' << std::string(drawn_, ' ') << '\r' << std::flush;
    drawn_ = 0;
  }

  void start(std::size_t i) {
    const Case& c = study_.cases[i];
    const fs::path dir = case_directory(study_, c);
    fs::create_directories(dir);
    fs::remove_all(case_output(study_, c));
    fs::remove(dir / "summary.txt");
    fs::remove(dir / "case.record");
    std::vector<std::string> args = {options_.executable.string(), "run"};
    for (const auto& m : options_.module_paths) {
      args.push_back("--module-path");
      args.push_back(m);
    }
    args.push_back("--summary");
    args.push_back((dir / "summary.txt").string());
    args.push_back(c.deck.string());
    for (const auto& o : c.override_arguments()) args.push_back(o);
    args.push_back("Problem/output_directory=" + case_output(study_, c).string());
    {
      std::ofstream cmd(dir / "command.txt");
      for (const auto& a : args) cmd << '\'' << a << "' ";
      cmd << '\n';
    }
    const std::string log = (dir / "log.txt").string();
    const std::string threads = std::to_string(study_.threads);
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        ::dup2(fd, STDOUT_FILENO);
        ::dup2(fd, STDERR_FILENO);
        ::close(fd);
      }
      ::setenv("OMP_NUM_THREADS", threads.c_str(), 1);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      std::fprintf(stderr, "error: could not start %s: %s\n", argv[0], std::strerror(errno));
      ::_exit(127);
    }
    if (pid < 0) {
      Record r;
      r.key = keys_[i];
      r.status = "failed";
      r.exit_code = -1;
      r.diagnosis = std::string("could not start a process: ") + std::strerror(errno);
      finish(i, r);
      return;
    }
    running_.push_back({i, pid, now()});
    say("started  " + c.name);
  }

  void reap() {
    int wstatus = 0;
    rusage usage{};
    for (;;) {
      const pid_t pid = ::wait4(-1, &wstatus, WNOHANG, &usage);
      if (pid <= 0) return;
      const auto it = std::find_if(running_.begin(), running_.end(), [&](const Running& r) { return r.pid == pid; });
      if (it == running_.end()) continue;
      const Running done = *it;
      running_.erase(it);
      const Case& c = study_.cases[done.index];
      const fs::path dir = case_directory(study_, c);
      Record r;
      r.key = keys_[done.index];
      r.wall_seconds = now() - done.started;
      r.cpu_seconds = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                      1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
      r.peak_memory_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;  // KiB on Linux
      r.exit_code = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -WTERMSIG(wstatus);
      const auto summary = read_key_values(dir / "summary.txt");
      read_run_size(summary, r);
      if (r.exit_code == 0) {
        r.status = "finished";
      } else {
        r.status = "failed";
        r.diagnosis = summary.count("diagnosis") ? "the run stopped: " + summary.at("diagnosis")
                                                 : diagnosis_from_log(dir / "log.txt");
      }
      finish(done.index, r);
    }
  }

  void finish(std::size_t i, const Record& r) {
    const Case& c = study_.cases[i];
    records_[i] = r;
    ++finished_;
    if (r.status != "finished") ++failed_;
    // A failure other than a stop (a crash, a kill) is not kept: the next study runs it again.
    if (r.has_result()) write_record(case_directory(study_, c) / "case.record", r);
    std::string line = (r.stopped() ? "stopped " : r.status + " ") + c.name + " in " + cli::format_duration(r.wall_seconds);
    char buf[160];
    std::snprintf(buf, sizeof buf, " (%lld steps, %.3g particle-steps, %.0f MiB)", r.steps, r.particle_steps,
                  r.peak_memory_mib);
    line += buf;
    if (!r.diagnosis.empty()) line += ": " + r.diagnosis;
    say(line);
  }

  // "[3/8 done, 1 failed] uniform/n=12 45 %, uniform/n=16 20 %; ETA 1 min 20 s"
  void status(const std::vector<std::size_t>& queue, std::size_t next) {
    if (!options_.out) return;
    const double t = now();
    std::string line = "[" + std::to_string(finished_ + reused_) + "/" + std::to_string(total_) + " done";
    if (failed_) line += ", " + std::to_string(failed_) + " failed";
    line += "]";
    // Seconds per particle-step, from the cases that ran now (they ran on this machine, with
    // this load).
    double wall = 0.0, work = 0.0;
    for (const auto& r : records_)
      if (!r.reused && r.particle_steps > 0) {
        wall += r.wall_seconds;
        work += r.particle_steps;
      }
    double left_running = 0.0, left_queued = 0.0;
    bool known = true;
    for (const auto& r : running_) {
      const Case& c = study_.cases[r.index];
      const double f = log_fraction(case_directory(study_, c) / "log.txt");
      char buf[96];
      std::snprintf(buf, sizeof buf, " %s %.0f %%", c.name.c_str(), 100.0 * f);
      line += buf;
      const double elapsed = t - r.started;
      if (f > 0.02) left_running = std::max(left_running, elapsed * (1.0 - f) / f);
      else known = false;
      if (work == 0.0 && f > 0.02 && c.estimated_particle_steps > 0) {
        wall += elapsed;
        work += f * c.estimated_particle_steps;
      }
    }
    for (std::size_t k = next; k < queue.size(); ++k) {
      const double est = study_.cases[queue[k]].estimated_particle_steps;
      if (work > 0.0 && est > 0.0) left_queued += est * wall / work;
      else known = false;
    }
    if (known) {
      const double eta = std::max(left_running, (left_running + left_queued) / std::max(1, options_.jobs));
      line += "; ETA " + cli::format_duration(eta);
    }
    if (options_.redraw) {
      clear();
      *options_.out << line << std::flush;
      drawn_ = line.size();
    } else {
      *options_.out << line << '\n' << std::flush;
    }
  }

  const Study& study_;
  const RunOptions& options_;
  std::vector<Record> records_;
  std::vector<std::string> keys_;
  std::vector<Running> running_;
  std::size_t total_ = 0, finished_ = 0, failed_ = 0, reused_ = 0;
  std::size_t drawn_ = 0;
};

}  // namespace

std::vector<Record> run_cases(const Study& study, const RunOptions& options) { return Runner(study, options).run(); }

}  // namespace adaptsph::study
