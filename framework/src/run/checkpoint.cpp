// The checkpoint file (HDF5; layout in docs/checkpoint.md). Everything HDF5 is in this file.
#include <adaptsph/checkpoint.hpp>
#include <adaptsph/fingerprint.hpp>
#include <adaptsph/setup.hpp>
#include <adaptsph/simulation.hpp>
#include <adaptsph/state.hpp>

#include <hdf5.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <system_error>
#include <vector>

namespace adaptsph {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "adaptsph checkpoint";
constexpr std::int64_t kVersion = 1;

// An HDF5 identifier closed when it goes out of scope.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer close) : id_(id), close_(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& from) noexcept : id_(from.id_), close_(from.close_) { from.id_ = -1; }
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  operator hid_t() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  Closer close_;
};

// HDF5 prints its own error stack by default; the errors here say what was being read instead.
void quiet_hdf5() {
  static bool done = false;
  if (!done) H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  done = true;
}

// Names with '/' ("disc/frame_times") make the groups on their way.
hid_t intermediate_groups() {
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  return lcpl;
}

hid_t create_group(hid_t parent, const std::string& path) {
  Handle lcpl(intermediate_groups(), H5Pclose);
  return H5Gcreate2(parent, path.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT);
}

hid_t string_type() {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

class Hdf5Writer : public StateWriter {
 public:
  Hdf5Writer(hid_t group, std::string where) : group_(group), where_(std::move(where)) {}
  using StateWriter::write;

  void write(const std::string& name, std::span<const double> values) override {
    array(name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values.data(), {values.size()});
  }
  void write(const std::string& name, std::span<const std::int64_t> values) override {
    array(name, H5T_STD_I64LE, H5T_NATIVE_INT64, values.data(), {values.size()});
  }
  void write(const std::string& name, const std::string& text) override {
    Handle type(string_type(), H5Tclose);
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle lcpl(intermediate_groups(), H5Pclose);
    Handle set(H5Dcreate2(group_, name.c_str(), type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
    const char* data = text.c_str();
    if (!set.ok() || H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &data) < 0) fail(name);
  }
  /// A particle field: one row per particle.
  void matrix(const std::string& name, const std::vector<double>& values, std::size_t rows, std::size_t columns) {
    array(name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values.data(), {rows, columns});
  }

 private:
  void array(const std::string& name, hid_t file_type, hid_t memory_type, const void* data,
             std::vector<std::size_t> shape) {
    std::vector<hsize_t> dims(shape.begin(), shape.end());
    Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
    Handle lcpl(intermediate_groups(), H5Pclose);
    Handle set(H5Dcreate2(group_, name.c_str(), file_type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
    bool empty = false;
    for (auto d : dims) empty = empty || d == 0;
    if (!set.ok() || (!empty && H5Dwrite(set, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)) fail(name);
  }
  [[noreturn]] void fail(const std::string& name) const {
    throw RunError("checkpoint: cannot write '" + where_ + "/" + name + "'");
  }
  hid_t group_;
  std::string where_;
};

class Hdf5Reader : public StateReader {
 public:
  Hdf5Reader(hid_t group, std::string where, fs::path file) : group_(group), where_(std::move(where)), file_(std::move(file)) {}

  bool has(const std::string& name) const override { return H5Lexists(group_, name.c_str(), H5P_DEFAULT) > 0; }
  std::vector<double> reals(const std::string& name) const override {
    std::vector<double> out;
    read_array(name, H5T_NATIVE_DOUBLE, H5T_FLOAT, out);
    return out;
  }
  std::vector<std::int64_t> integers(const std::string& name) const override {
    std::vector<std::int64_t> out;
    read_array(name, H5T_NATIVE_INT64, H5T_INTEGER, out);
    return out;
  }
  std::string text(const std::string& name) const override {
    Handle set = open(name);
    Handle file_type(H5Dget_type(set), H5Tclose);
    if (H5Tget_class(file_type) != H5T_STRING) fail(name, "is not a text");
    Handle type(string_type(), H5Tclose);
    char* data = nullptr;
    if (H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &data) < 0) fail(name, "cannot be read");
    std::string out = data ? data : "";
    H5free_memory(data);
    return out;
  }
  /// A particle field's rows and columns, checked against what the run expects.
  std::vector<double> matrix(const std::string& name, std::size_t rows, std::size_t columns) const {
    Handle set = open(name);
    Handle space(H5Dget_space(set), H5Sclose);
    hsize_t dims[2] = {0, 0};
    if (H5Sget_simple_extent_ndims(space) != 2 || H5Sget_simple_extent_dims(space, dims, nullptr) != 2 ||
        dims[0] != rows || dims[1] != columns)
      fail(name, "is not " + std::to_string(rows) + " x " + std::to_string(columns));
    std::vector<double> out(rows * columns);
    if (!out.empty() && H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
      fail(name, "cannot be read");
    return out;
  }

 private:
  Handle open(const std::string& name) const {
    if (!has(name)) fail(name, "is missing");
    Handle set(H5Dopen2(group_, name.c_str(), H5P_DEFAULT), H5Dclose);
    if (!set.ok()) fail(name, "cannot be opened");
    return set;
  }
  template <class T>
  void read_array(const std::string& name, hid_t memory_type, H5T_class_t cls, std::vector<T>& out) const {
    Handle set = open(name);
    Handle file_type(H5Dget_type(set), H5Tclose);
    if (H5Tget_class(file_type) != cls) fail(name, cls == H5T_FLOAT ? "is not real numbers" : "is not integers");
    Handle space(H5Dget_space(set), H5Sclose);
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    if (n < 0) fail(name, "cannot be read");
    out.resize(static_cast<std::size_t>(n));
    if (n > 0 && H5Dread(set, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) fail(name, "cannot be read");
  }
  [[noreturn]] void fail(const std::string& name, const std::string& what) const {
    throw RunError("checkpoint " + file_.string() + ": '" + where_ + "/" + name + "' " + what +
                   " (a checkpoint of another version, or a damaged file)");
  }
  hid_t group_;
  std::string where_;
  fs::path file_;
};

// The name of a module's group: its block path ("Outputs/history"); the framework's own modules
// have none and go by their place in the plan.
std::vector<std::pair<std::string, Module*>> modules_by_group(const Plan& plan) {
  std::vector<std::pair<std::string, Module*>> out;
  for (const auto& m : plan.modules) out.emplace_back("modules/" + m.block_path, m.module.get());
  for (std::size_t k = 0; k < plan.framework_modules.size(); ++k)
    out.emplace_back("framework/" + std::to_string(k), plan.framework_modules[k].get());
  return out;
}

// Identifiers in an expression, so that the variables it uses can be recorded with it.
std::vector<std::string> identifiers(const std::string& text) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < text.size();) {
    if (std::isalpha(static_cast<unsigned char>(text[i])) || text[i] == '_') {
      std::size_t j = i;
      while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_')) ++j;
      out.push_back(text.substr(i, j - i));
      i = j;
    } else {
      ++i;
    }
  }
  return out;
}

void add_block(std::map<std::string, std::string>& out, const Params& p, const DeckVariables& vars) {
  out[p.block_path + "/type"] = p.module;
  for (const auto& name : p.value_names()) {
    std::string text = p.text(name);
    // An expression's meaning depends on the variables it names: record their values with it.
    for (const auto& id : identifiers(text))
      if (const auto* v = vars.find(id); v && v->numeric) {
        char buf[48];
        std::snprintf(buf, sizeof buf, "%.17g", v->quantity.value);
        text += std::string("; ") + id + " = " + buf;
      }
    out[p.block_path + "/" + name] = text;
  }
}

}  // namespace

fs::path checkpoint_path(const fs::path& stem, long long step) {
  char name[32];
  std::snprintf(name, sizeof name, "-%09lld.h5", step);
  return stem.string() + name;
}

std::map<std::string, std::string> plan_settings(const Plan& plan) {
  std::map<std::string, std::string> out;
  out["Problem/dimension"] = std::to_string(plan.settings.dimension);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", plan.settings.end_time);
  out["Problem/end_time"] = buf;
  out["Problem/max_steps"] = std::to_string(plan.settings.max_steps);
  std::snprintf(buf, sizeof buf, "%.17g", plan.settings.speed_limit);
  out["Problem/speed_limit"] = buf;
  out["Problem/output_directory"] = plan.settings.output_directory.string();
  for (const auto& m : plan.modules) add_block(out, m.params, plan.variables);
  for (const auto& p : plan.framework_block_params()) add_block(out, p, plan.variables);
  return out;
}

bool safe_to_change_on_restart(const std::string& setting) {
  return setting == "Problem/end_time" || setting == "Problem/max_steps" || setting == "Problem/speed_limit" ||
         setting.rfind("Outputs/", 0) == 0;
}

// A state held in memory, group by group, as the file will hold it.
struct StateImage::Data {
  struct Entry {
    enum class Kind { reals, integers, text } kind = Kind::reals;
    std::vector<double> reals;
    std::vector<std::int64_t> integers;
    std::string text;
    std::vector<std::size_t> shape;  ///< of an array: {n} or {rows, columns}
  };
  struct Group {
    std::string path;  ///< "" for the file's root
    std::vector<std::pair<std::string, Entry>> entries;
  };
  std::vector<Group> groups;
  long long step = -1;
};

namespace {

// Writes into a group of a StateImage. The run captures the same state every step, so an entry
// already there under the same name is overwritten in place: its storage is reused, and a step
// costs a copy of the fields, not their allocation.
class MemoryWriter : public StateWriter {
 public:
  using Entry = StateImage::Data::Entry;
  explicit MemoryWriter(StateImage::Data::Group& g) : g_(g) {}
  MemoryWriter(const MemoryWriter&) = delete;
  MemoryWriter& operator=(const MemoryWriter&) = delete;
  ~MemoryWriter() override { g_.entries.resize(next_); }  // what this capture did not write goes
  using StateWriter::write;

  void write(const std::string& name, std::span<const double> values) override {
    Entry& e = entry(name, Entry::Kind::reals);
    e.reals.assign(values.begin(), values.end());
    e.shape = {values.size()};
  }
  void write(const std::string& name, std::span<const std::int64_t> values) override {
    Entry& e = entry(name, Entry::Kind::integers);
    e.integers.assign(values.begin(), values.end());
    e.shape = {values.size()};
  }
  void write(const std::string& name, const std::string& text) override { entry(name, Entry::Kind::text).text = text; }
  /// A particle field: one row per particle.
  void matrix(const std::string& name, const std::vector<double>& values, std::size_t rows, std::size_t columns) {
    Entry& e = entry(name, Entry::Kind::reals);
    e.reals.assign(values.begin(), values.end());
    e.shape = {rows, columns};
  }

 private:
  Entry& entry(const std::string& name, Entry::Kind kind) {
    auto& entries = g_.entries;
    if (next_ >= entries.size() || entries[next_].first != name || entries[next_].second.kind != kind) {
      entries.resize(next_);
      entries.emplace_back(name, Entry{});
      entries.back().second.kind = kind;
    }
    return entries[next_++].second;
  }
  StateImage::Data::Group& g_;
  std::size_t next_ = 0;
};

}  // namespace

StateImage::StateImage() : data_(std::make_unique<Data>()) {}
StateImage::~StateImage() = default;
bool StateImage::empty() const { return data_->step < 0; }
long long StateImage::step() const { return data_->step; }

void StateImage::capture(const Plan& plan, const Simulation& sim, const RunCounters& counters) {
  auto& groups = data_->groups;
  // Groups are kept in a vector the writers point into: reserve, so that none moves; a group of the
  // last capture with the same path is reused.
  groups.reserve(16 + sim.bodies.size() + plan.modules.size() + plan.framework_modules.size());
  std::size_t next_group = 0;
  auto group = [&](const std::string& path) -> MemoryWriter {
    if (next_group >= groups.size() || groups[next_group].path != path) {
      groups.resize(next_group);
      groups.push_back({path, {}});
    }
    return MemoryWriter(groups[next_group++]);
  };
  {
    MemoryWriter root = group("");
    root.write("format", std::string(kFormat));
    root.write("version", kVersion);
    root.write("time", sim.time);
    root.write("dt", sim.dt);
    root.write("step", static_cast<std::int64_t>(sim.step));
    root.write("first_dt", counters.first_dt);
    root.write("start_speed", counters.start_speed);
    root.write("dimension", static_cast<std::int64_t>(sim.dimension()));
    // Hashed once: the libraries a run has loaded do not change during it.
    static const std::string build = build_fingerprint();
    root.write("build", build);
  }
  const Particles& p = sim.particles;
  {
    MemoryWriter w = group("particles");
    w.write("id", std::span<const std::int64_t>(p.id));
    w.write("origin", std::span<const std::int64_t>(p.origin));
    std::vector<std::int64_t> level(p.level.begin(), p.level.end()), grp(p.group.begin(), p.group.end());
    w.write("level", std::span<const std::int64_t>(level));
    w.write("group", std::span<const std::int64_t>(grp));
    w.write("next_id", p.next_id());
    w.write("group_names", p.group_names());
    w.write("field_names", p.field_names());
  }
  {
    MemoryWriter w = group("particles/fields");
    for (const auto& name : p.field_names()) {
      const FieldArray& f = p.field(name);
      w.matrix(name, f.data, p.size(), static_cast<std::size_t>(f.components));
    }
  }
  {
    // The particles refinement replaced, which a family merge restores.
    MemoryWriter w = group("particles/retired");
    std::vector<std::int64_t> ids, origins, children;
    std::vector<double> h;
    // By id: the map's own order depends on its history, and a restarted run's checkpoint should
    // be the same file as an uninterrupted run's.
    for (const auto& [id, r] : p.retired) ids.push_back(id);
    std::sort(ids.begin(), ids.end());
    for (const auto id : ids) {
      const Particles::Retired& r = p.retired.at(id);
      origins.push_back(r.origin);
      children.push_back(r.children);
      h.push_back(r.h);
    }
    w.write("id", std::span<const std::int64_t>(ids));
    w.write("origin", std::span<const std::int64_t>(origins));
    w.write("children", std::span<const std::int64_t>(children));
    w.write("h", std::span<const double>(h));
  }
  {
    MemoryWriter w = group("monitors");
    std::vector<std::string> names;
    std::vector<double> v;
    for (const auto& [name, value] : sim.monitors) {
      names.push_back(name);
      v.push_back(value);
    }
    w.write("names", names);
    w.write("values", std::span<const double>(v));
  }
  group("bodies");
  for (const auto& name : sim.bodies.names()) {
    const Body& b = *sim.bodies.find(name);
    MemoryWriter w = group("bodies/" + name);
    w.write("position", std::span<const double>(b.position));
    w.write("rotation", std::span<const double>(b.rotation));
    w.write("velocity", std::span<const double>(b.velocity));
    w.write("angular_velocity", std::span<const double>(b.angular_velocity));
    w.write("contact_force", std::span<const double>(b.contact_force));
    w.write("contact_torque", std::span<const double>(b.contact_torque));
  }
  for (const auto& [name, module] : modules_by_group(plan)) {
    MemoryWriter w = group(name);
    module->save_state(w, sim);
  }
  groups.resize(next_group);
  data_->step = sim.step;
}

void StateImage::write(const fs::path& path, const std::map<std::string, std::string>& settings,
                       const std::string& deck_text) const {
  quiet_hdf5();
  const fs::path tmp = path.parent_path() / ("." + path.filename().string() + ".tmp");
  try {
    Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (!file.ok()) throw RunError("checkpoint: cannot create " + tmp.string());
    for (const auto& g : data_->groups) {
      Handle group(g.path.empty() ? H5Gopen2(file, "/", H5P_DEFAULT) : create_group(file, g.path), H5Gclose);
      if (!group.ok()) throw RunError("checkpoint: cannot write the group '" + g.path + "' in " + tmp.string());
      Hdf5Writer w(group, g.path);
      for (const auto& [name, e] : g.entries) {
        using Kind = Data::Entry::Kind;
        if (e.kind == Kind::text)
          w.write(name, e.text);
        else if (e.kind == Kind::integers)
          w.write(name, std::span<const std::int64_t>(e.integers));
        else if (e.shape.size() == 2)
          w.matrix(name, e.reals, e.shape[0], e.shape[1]);
        else
          w.write(name, std::span<const double>(e.reals));
      }
    }
    {
      Hdf5Writer root(file, "");
      root.write("deck", deck_text);
      std::vector<std::string> keys, values;
      for (const auto& [k, v] : settings) {
        keys.push_back(k);
        values.push_back(v);
      }
      Handle g(create_group(file, "settings"), H5Gclose);
      Hdf5Writer w(g, "settings");
      w.write("names", keys);
      w.write("values", values);
    }
    if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0) throw RunError("checkpoint: cannot write " + tmp.string());
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);  // no half-written checkpoint left behind
    throw;
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw RunError("checkpoint: cannot rename " + tmp.string() + " to " + path.string() + ": " + ec.message());
}

void write_checkpoint(const fs::path& path, const Plan& plan, const Simulation& sim, const RunCounters& counters,
                      const std::string& deck_text) {
  StateImage image;
  image.capture(plan, sim, counters);
  image.write(path, plan_settings(plan), deck_text);
}
Checkpoint::Checkpoint(fs::path path) : path_(std::move(path)) {
  quiet_hdf5();
  std::error_code ec;
  if (!fs::is_regular_file(path_, ec)) throw RunError("checkpoint " + path_.string() + ": no such file");
  if (H5Fis_hdf5(path_.c_str()) <= 0)
    throw RunError("checkpoint " + path_.string() + ": not an HDF5 file (truncated, or another kind of file)");
  file_ = H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) throw RunError("checkpoint " + path_.string() + ": cannot be opened (truncated or damaged)");
  Hdf5Reader root(file_, "", path_);
  if (!root.has("format") || root.text("format") != kFormat)
    throw RunError("checkpoint " + path_.string() + ": an HDF5 file, but not an adaptsph checkpoint");
  if (root.integer("version") != kVersion)
    throw RunError("checkpoint " + path_.string() + ": format version " + std::to_string(root.integer("version")) +
                   ", this build reads version " + std::to_string(kVersion));
  time_ = root.real("time");
  step_ = root.integer("step");
  build_ = root.text("build");
  Handle g(H5Gopen2(file_, "settings", H5P_DEFAULT), H5Gclose);
  if (!g.ok()) throw RunError("checkpoint " + path_.string() + ": no settings (a damaged file)");
  Hdf5Reader s(g, "settings", path_);
  const auto keys = s.texts("names"), values = s.texts("values");
  for (std::size_t i = 0; i < keys.size() && i < values.size(); ++i) settings_[keys[i]] = values[i];
}

Checkpoint::~Checkpoint() {
  if (file_ >= 0) H5Fclose(file_);
}

void Checkpoint::restore(Plan& plan, Simulation& sim, RunCounters& counters) const {
  auto group = [&](const std::string& name) {
    Handle g(H5Gopen2(file_, name.c_str(), H5P_DEFAULT), H5Gclose);
    if (!g.ok()) throw RunError("checkpoint " + path_.string() + ": no group '" + name + "' (a damaged file)");
    return g;
  };
  Hdf5Reader root(file_, "", path_);
  if (root.integer("dimension") != sim.dimension())
    throw RunError("checkpoint " + path_.string() + ": a " + std::to_string(root.integer("dimension")) +
                   "D state, and the deck is " + std::to_string(sim.dimension()) + "D");
  sim.time = time_;
  sim.step = step_;
  sim.dt = root.real("dt");
  counters.first_dt = root.real("first_dt");
  counters.start_speed = root.has("start_speed") ? root.real("start_speed") : 0.0;  // 0: judged from the restored state

  Particles& p = sim.particles;
  {
    Handle g = group("particles");
    Hdf5Reader r(g, "particles", path_);
    const auto id = r.integers("id");
    const std::size_t n = id.size();
    auto column = [&](const char* name) {
      auto v = r.integers(name);
      if (v.size() != n) throw RunError("checkpoint " + path_.string() + ": particles/" + name + " has " +
                                        std::to_string(v.size()) + " entries for " + std::to_string(n) + " particles");
      return v;
    };
    const auto origin = column("origin"), level = column("level"), grp = column("group");
    const auto names = r.texts("field_names");
    std::vector<std::string> present = p.field_names();
    if (names != present) {
      std::string have, want;
      for (const auto& f : names) have += " " + f;
      for (const auto& f : present) want += " " + f;
      throw RunError("checkpoint " + path_.string() + ": its particle fields are" + have +
                     "; this deck's are" + want + " (the deck's modules changed)");
    }
    p.restore(n, r.integer("next_id"), r.texts("group_names"));
    p.id = id;
    p.origin = origin;
    for (std::size_t i = 0; i < n; ++i) {
      p.level[i] = static_cast<std::int32_t>(level[i]);
      p.group[i] = static_cast<std::int32_t>(grp[i]);
    }
    Handle fields(H5Gopen2(g, "fields", H5P_DEFAULT), H5Gclose);
    Hdf5Reader fr(fields, "particles/fields", path_);
    for (const auto& name : names) {
      FieldArray& f = p.field(name);
      f.data = fr.matrix(name, n, static_cast<std::size_t>(f.components));
    }
    Handle retired(H5Gopen2(g, "retired", H5P_DEFAULT), H5Gclose);
    Hdf5Reader rr(retired, "particles/retired", path_);
    const auto rid = rr.integers("id"), rorigin = rr.integers("origin"), rchildren = rr.integers("children");
    const auto rh = rr.reals("h");
    for (std::size_t i = 0; i < rid.size(); ++i)
      p.retired[rid[i]] = {rorigin.at(i), rh.at(i), static_cast<std::int32_t>(rchildren.at(i))};
  }
  {
    Handle g = group("monitors");
    Hdf5Reader r(g, "monitors", path_);
    const auto names = r.texts("names");
    const auto values = r.reals("values");
    sim.monitors.clear();
    for (std::size_t i = 0; i < names.size() && i < values.size(); ++i) sim.monitors[names[i]] = values[i];
  }
  {
    Handle g = group("bodies");
    for (const auto& name : sim.bodies.names()) {
      Body& b = *sim.bodies.find(name);
      Handle bg = [&] {
        if (H5Lexists(g, name.c_str(), H5P_DEFAULT) <= 0)
          throw RunError("checkpoint " + path_.string() + ": no body '" + name + "' (the deck's bodies changed)");
        return Handle(H5Gopen2(g, name.c_str(), H5P_DEFAULT), H5Gclose);
      }();
      Hdf5Reader r(bg, "bodies/" + name, path_);
      auto copy = [&](const char* what, auto& into) {
        const auto v = r.reals(what);
        if (v.size() != into.size()) throw RunError("checkpoint " + path_.string() + ": bodies/" + name + "/" + what + " has the wrong size");
        std::copy(v.begin(), v.end(), into.begin());
      };
      copy("position", b.position);
      copy("rotation", b.rotation);
      copy("velocity", b.velocity);
      copy("angular_velocity", b.angular_velocity);
      copy("contact_force", b.contact_force);
      copy("contact_torque", b.contact_torque);
    }
  }
  for (const auto& [name, module] : modules_by_group(plan)) {
    if (H5Lexists(file_, name.c_str(), H5P_DEFAULT) <= 0) {
      if (name.rfind("modules/Outputs/", 0) == 0) continue;  // an output added for the restart starts afresh
      throw RunError("checkpoint " + path_.string() + ": no state for '" + name + "' (the deck's modules changed)");
    }
    Handle g(H5Gopen2(file_, name.c_str(), H5P_DEFAULT), H5Gclose);
    Hdf5Reader r(g, name, path_);
    module->restore_state(r, sim);
  }
}

}  // namespace adaptsph
