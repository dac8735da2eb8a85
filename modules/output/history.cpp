// output/history: a CSV time history of global quantities, one row per output time: time, step,
// particle count, mass, linear and angular momentum, kinetic and internal energy, the largest von
// Mises stress, and every monitor a module publishes (a grip's force and displacement).
#include "reduction.hpp"

#include <adaptsph/plugin.hpp>
#include <adaptsph/simulation.hpp>
#include <adaptsph/state.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

namespace adaptsph {
namespace {

class History : public Module {
 public:
  explicit History(const ModuleArgs& a)
      : interval_(a.params.real("interval")),
        every_(a.params.integer("every")),
        file_(a.params.has("file") ? a.params.string("file") : a.block_name + ".csv"),
        reduction_text_(a.params.names("reductions")),
        reductions_where_(a.params.where("reductions")) {
    for (const auto& text : reduction_text_)
      reductions_.push_back(output::parse_reduction(text, kReductions, reductions_where_));
  }

  // The reductions' fields, which the deck names, are looked up by name (resolve(), reduce()).
  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::monitors);
    position_ = d.reads<Vector>("position");
    velocity_ = d.reads<Vector>("velocity");
    mass_ = d.reads<Scalar>("mass");
    internal_energy_ = d.reads_if_present<Scalar>("internal_energy");
    von_mises_ = d.reads_if_present<Scalar>("von_mises");
  }

  void setup(Simulation& sim) override {
    for (auto& r : reductions_) output::resolve_reduction(r, sim.particles, kReductions, reductions_where_);
    resolved_ = true;
    path_ = sim.output_directory() / file_;
    // Opened for appending here only to find out now whether it can be written; the first row
    // starts the file afresh, or a restart continues it (restore_state).
    std::ofstream probe(path_, std::ios::app);
    if (!probe) throw RunError("output/history: cannot write " + path_.string());
  }

  // The rows written so far stay; the rows a run wrote after the checkpoint go.
  void save_state(StateWriter& w, const Simulation&) const override {
    w.write("header_written", static_cast<std::int64_t>(header_written_));
    w.write("columns", monitors_);
    w.write("next_row_time", next_);
    w.write("last_step", static_cast<std::int64_t>(last_step_));
    std::error_code ec;
    const auto bytes = header_written_ ? std::filesystem::file_size(path_, ec) : 0;
    w.write("bytes", static_cast<std::int64_t>(ec ? 0 : bytes));
  }
  void restore_state(const StateReader& r, Simulation&) override {
    header_written_ = r.integer("header_written") != 0;
    monitors_ = r.texts("columns");
    next_ = r.real("next_row_time");
    last_step_ = r.integer("last_step");
    const auto bytes = static_cast<std::uintmax_t>(r.integer("bytes"));
    std::error_code ec;
    if (!header_written_) return;
    if (std::filesystem::file_size(path_, ec) < bytes || ec)
      throw RunError("output/history: " + path_.string() + " is shorter than when the checkpoint was written (" +
                     std::to_string(bytes) + " bytes); it cannot be continued");
    std::filesystem::resize_file(path_, bytes);
    out_.open(path_, std::ios::app);
    if (!out_) throw RunError("output/history: cannot write " + path_.string());
  }

  void run(Stage, Simulation& sim) override {
    bool due = sim.step % every_ == 0 && sim.time + 1e-12 * std::max(interval_, 1e-300) >= next_;
    bool last = sim.time >= sim.settings().end_time * (1 - 1e-12);
    if (!due && !last) return;
    write(sim);
    if (interval_ > 0)
      while (next_ <= sim.time * (1 + 1e-12)) next_ += interval_;
  }

  void finish(Simulation& sim) override {
    if (!resolved_) return;  // setup failed: there is nothing to finish
    if (last_step_ != sim.step) write(sim);
    out_.flush();
  }

 private:
  void write(Simulation& sim) {
    const Particles& p = sim.particles;
    const int D = p.dimension();
    const double* x = position_.in(p);
    const double* v = velocity_.in(p);
    const double* m = mass_.in(p);
    const double* e = internal_energy_.in(p);
    const double* vm = von_mises_.in(p);
    double mass = 0, kinetic = 0, internal = 0, mises = 0;
    double mom[3] = {0, 0, 0}, ang[3] = {0, 0, 0};
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double* xi = x + i * D;
      const double* vi = v + i * D;
      double v2 = 0;
      for (int d = 0; d < D; ++d) {
        mom[d] += m[i] * vi[d];
        v2 += vi[d] * vi[d];
      }
      mass += m[i];
      kinetic += 0.5 * m[i] * v2;
      if (e) internal += m[i] * e[i];
      if (vm) mises = std::max(mises, vm[i]);
      // L = sum m x cross v; in 2D only its z component exists.
      if (D == 2) {
        ang[2] += m[i] * (xi[0] * vi[1] - xi[1] * vi[0]);
      } else {
        ang[0] += m[i] * (xi[1] * vi[2] - xi[2] * vi[1]);
        ang[1] += m[i] * (xi[2] * vi[0] - xi[0] * vi[2]);
        ang[2] += m[i] * (xi[0] * vi[1] - xi[1] * vi[0]);
      }
    }
    if (!out_.is_open()) {
      out_.open(path_, std::ios::trunc);
      if (!out_) throw RunError("output/history: cannot write " + path_.string());
    }
    // The row is built whole and leaves in one write, after which the stream's buffer is empty
    // again: a run killed at any moment leaves whole rows (the header goes with the first one).
    std::string row;
    if (!header_written_) {
      // Columns are fixed by the first row; monitors published later are not added.
      row += "time,step,dt,particles,mass";
      for (int d = 0; d < D; ++d) row += std::string(",momentum_") + "xyz"[d];
      if (D == 2) row += ",angular_momentum_z";
      else row += ",angular_momentum_x,angular_momentum_y,angular_momentum_z";
      row += ",kinetic_energy";
      if (e) row += ",internal_energy";
      if (vm) row += ",max_von_mises";
      for (const auto& [name, value] : sim.monitors) {
        monitors_.push_back(name);
        row += ',' + name;
      }
      for (const auto& r : reductions_) row += ',' + r.text;
      row += '\n';
      header_written_ = true;
    }
    char buf[64];
    auto put = [&](double value) {
      std::snprintf(buf, sizeof buf, ",%.17g", value);
      row += buf;
    };
    std::snprintf(buf, sizeof buf, "%.17g", sim.time);
    row += buf;
    row += ',' + std::to_string(sim.step);
    put(sim.dt);
    row += ',' + std::to_string(p.size());
    put(mass);
    for (int d = 0; d < D; ++d) put(mom[d]);
    if (D == 2) put(ang[2]);
    else for (int d = 0; d < 3; ++d) put(ang[d]);
    put(kinetic);
    if (e) put(internal);
    if (vm) put(mises);
    for (const auto& name : monitors_) {
      auto it = sim.monitors.find(name);
      put(it == sim.monitors.end() ? 0.0 : it->second);
    }
    for (const auto& r : reductions_) put(output::reduce(r, p));
    row += '\n';
    out_.write(row.data(), static_cast<std::streamsize>(row.size()));
    out_.flush();  // a run that stops early keeps every row written
    last_step_ = sim.step;
  }

  FieldReader<Vector> position_, velocity_;
  FieldReader<Scalar> mass_, internal_energy_, von_mises_;
  double interval_;
  long long every_;
  std::string file_;
  std::filesystem::path path_;
  std::ofstream out_;
  double next_ = 0.0;
  bool header_written_ = false;
  long long last_step_ = -1;
  std::vector<std::string> monitors_;

  std::vector<std::string> reduction_text_;
  SourceLocation reductions_where_;
  std::vector<output::Reduction> reductions_;
  bool resolved_ = false;
  static constexpr const char* kReductions = "[Outputs] 'reductions'";
};

}  // namespace

void register_history(Registrar& r) {
  Schema s("output", "history",
           "CSV time history: time, step, dt, particle count, mass, linear and angular momentum, kinetic and "
           "internal energy, max von Mises stress, and the monitors modules publish (e.g. a grip's force_x and "
           "displacement_x).");
  s.real("interval", dim::time, "simulated time between rows; 0 writes every step").optional("0").at_least(0);
  s.integer("every", "write at most every this many steps").optional("1").at_least(1);
  s.string("file", "file name in the output directory (default: <block name>.csv)").optional();
  s.names("reductions",
          "extra columns reduced over a particle group, each op:field:group with op sum, mean, min or max and "
          "a scalar field or a component, e.g. 'mean:velocity_x:grip max:von_mises:specimen'; an optional "
          "fourth part field>value or field<value keeps only the particles passing it, e.g. "
          "'max:position_z:rod:plastic_strain>0.01' (a reduction over no particle is 0)")
      .optional("");
  r.add<History>(std::move(s));
}

}  // namespace adaptsph
