// output/vtk: one VTK XML PolyData file (.vtp, base64 binary, zlib-compressed) per output time and a
// ParaView collection (.pvd) rewritten after every write, so a run that stops early stays viewable.
// Both are written to a temporary and renamed into place (atomic_file.hpp), and the .pvd only after
// its newest .vtp is complete, so a run killed at any moment leaves a collection ParaView opens whole.
#include "atomic_file.hpp"
#include "output_schedule.hpp"

#include <adaptsph/plugin.hpp>
#include <adaptsph/simulation.hpp>
#include <adaptsph/state.hpp>

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTypeInt64Array.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

namespace adaptsph {
namespace {

namespace fs = std::filesystem;

// Arrays that are not particle fields but identity data.
const std::vector<std::string> kIdentity = {"id", "origin", "level", "group"};
const char* kDefaultFields = "velocity density pressure von_mises plastic_strain mass h level id group";

class VtkOutput : public Module {
 public:
  explicit VtkOutput(const ModuleArgs& a)
      : schedule_(a.params.real("interval")),
        fields_(a.params.names("fields")),
        explicit_fields_(a.params.where("fields").known()),
        errors_(a.params),
        prefix_(a.params.has("file_prefix") ? a.params.string("file_prefix") : a.block_name) {}

  void declare(ModuleDeclaration& d) override { d.runs_at(Stage::output); }

  void setup(Simulation& sim) override {
    // Fields the user named must exist; defaults the scene lacks are skipped.
    std::vector<std::string> present;
    std::vector<std::string> available = sim.particles.field_names();
    available.insert(available.end(), kIdentity.begin(), kIdentity.end());
    for (const auto& f : fields_) {
      bool exists = std::find(available.begin(), available.end(), f) != available.end();
      if (exists)
        present.push_back(f);
      else if (explicit_fields_)
        throw errors_.param_error("fields", "this scene has no particle field '" + f + "'",
                                  {suggestion_note(f, available, "fields in this scene")});
    }
    fields_ = present;
    dir_ = sim.output_directory();
    schedule_.restart();
  }

  void run(Stage, Simulation& sim) override {
    if (!schedule_.due(sim)) return;
    write(sim);
    schedule_.wrote(sim.time);
  }

  void finish(Simulation& sim) override {
    if (!frames_.empty() && frames_.back().first < sim.time) write(sim);
    if (!frames_.empty())
      sim.log() << "VTK output: " << frames_.size() << " files; open " << (dir_ / (prefix_ + ".pvd")).string()
                << " in ParaView\n";
  }

  // The files written so far, so that the .pvd of a restarted run lists them and goes on.
  void save_state(StateWriter& w, const Simulation&) const override {
    std::vector<double> times;
    std::vector<std::string> names;
    for (const auto& [t, name] : frames_) {
      times.push_back(t);
      names.push_back(name);
    }
    w.write("frame_times", std::span<const double>(times));
    w.write("frame_files", names);
    schedule_.save(w);
  }
  void restore_state(const StateReader& r, Simulation&) override {
    const auto times = r.reals("frame_times");
    const auto names = r.texts("frame_files");
    frames_.clear();
    for (std::size_t i = 0; i < times.size() && i < names.size(); ++i) frames_.emplace_back(times[i], names[i]);
    schedule_.restore(r);
    write_collection();  // without the files a run wrote after the checkpoint
  }

 private:
  void write(Simulation& sim) {
    const Particles& p = sim.particles;
    const std::size_t n = p.size();
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    points->SetNumberOfPoints(static_cast<vtkIdType>(n));
    const FieldArray& x = p.field("position");
    for (std::size_t i = 0; i < n; ++i) {
      double q[3] = {0, 0, 0};
      for (int d = 0; d < p.dimension(); ++d) q[d] = x.at(i)[d];
      points->SetPoint(static_cast<vtkIdType>(i), q);
    }
    vtkNew<vtkCellArray> verts;
    for (std::size_t i = 0; i < n; ++i) {
      vtkIdType id = static_cast<vtkIdType>(i);
      verts->InsertNextCell(1, &id);
    }
    vtkNew<vtkPolyData> poly;
    poly->SetPoints(points);
    poly->SetVerts(verts);
    for (const auto& name : fields_) {
      if (name == "id" || name == "origin") {
        vtkNew<vtkTypeInt64Array> arr;
        arr->SetName(name.c_str());
        const auto& src = name == "id" ? p.id : p.origin;
        arr->SetNumberOfTuples(static_cast<vtkIdType>(n));
        for (std::size_t i = 0; i < n; ++i) arr->SetValue(static_cast<vtkIdType>(i), src[i]);
        poly->GetPointData()->AddArray(arr);
      } else if (name == "level" || name == "group") {
        vtkNew<vtkIntArray> arr;
        arr->SetName(name.c_str());
        const auto& src = name == "level" ? p.level : p.group;
        arr->SetNumberOfTuples(static_cast<vtkIdType>(n));
        for (std::size_t i = 0; i < n; ++i) arr->SetValue(static_cast<vtkIdType>(i), src[i]);
        poly->GetPointData()->AddArray(arr);
      } else {
        const FieldArray& f = p.field(name);
        // ParaView shows vectors best with three components, also in 2D.
        int comps = f.spec.kind == FieldKind::vector ? 3 : f.components;
        vtkNew<vtkDoubleArray> arr;
        arr->SetName(name.c_str());
        arr->SetNumberOfComponents(comps);
        arr->SetNumberOfTuples(static_cast<vtkIdType>(n));
        for (std::size_t i = 0; i < n; ++i)
          for (int c = 0; c < comps; ++c)
            arr->SetComponent(static_cast<vtkIdType>(i), c, c < f.components ? f.at(i)[c] : 0.0);
        poly->GetPointData()->AddArray(arr);
      }
    }
    char num[32];
    std::snprintf(num, sizeof num, "_%06zu.vtp", frames_.size());
    fs::path file = dir_ / (prefix_ + num);
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetInputData(poly);
    // Binary (base64) inline data, zlib-compressed. Not raw appended data: with Debian 12's
    // patched expat (2.5.0-1+deb12u5 and later), ParaView 5.11 and VTK 9.1 readers fail to parse
    // files whose raw binary section follows the XML ("not well-formed (invalid token)").
    writer->SetDataModeToBinary();
    writer->SetCompressorTypeToZLib();
    output::write_atomically(file, "output/vtk", [&](const fs::path& tmp) {
      writer->SetFileName(tmp.c_str());
      if (writer->Write() != 1) throw RunError("output/vtk: cannot write " + file.string());
    });
    frames_.emplace_back(sim.time, file.filename().string());
    write_collection();
  }

  void write_collection() const {
    std::string text = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
    char t[64];
    for (const auto& [time, name] : frames_) {
      std::snprintf(t, sizeof t, "%.17g", time);
      text += std::string("    <DataSet timestep=\"") + t + "\" part=\"0\" file=\"" + name + "\"/>\n";
    }
    text += "  </Collection>\n</VTKFile>\n";
    output::write_text_atomically(dir_ / (prefix_ + ".pvd"), "output/vtk", text);
  }

  output::OutputSchedule schedule_;
  std::vector<std::string> fields_;
  bool explicit_fields_;
  BlockErrors errors_;
  std::string prefix_;
  fs::path dir_;
  std::vector<std::pair<double, std::string>> frames_;
};

}  // namespace
void register_history(Registrar& r);
void register_summary(Registrar& r);
void register_picture(Registrar& r);
void register_checkpoint(Registrar& r);
namespace {

void register_output(Registrar& r) {
  register_history(r);
  register_summary(r);
  register_picture(r);
  register_checkpoint(r);
  Schema s("output", "vtk",
           "Particles as VTK XML PolyData (.vtp, base64 binary, zlib) per output time, with a .pvd collection for ParaView.");
  s.real("interval", dim::time, "simulated time between files; 0 writes every step").optional("0").at_least(0);
  s.names("fields", "particle fields to write; fields the scene lacks are skipped when not named explicitly")
      .optional(kDefaultFields);
  s.string("file_prefix", "file name prefix (default: the block name)").optional();
  r.add<VtkOutput>(std::move(s));
}

}  // namespace
}  // namespace adaptsph

ADAPTSPH_PLUGIN(adaptsph::register_output)
