// output/body_vtk: each body's triangle mesh as VTK XML PolyData (.vtp, base64 binary, zlib) per
// output time, in the body's world position, with a .pvd collection per body rewritten after every
// write. Open it in ParaView beside the particles' .pvd. Files are written to a temporary and renamed
// into place, the .pvd after its .vtp, as output/vtk does, so a killed run leaves only whole files.
#include "../output/atomic_file.hpp"
#include "../output/output_schedule.hpp"
#include "contact.hpp"

#include <adaptsph/simulation.hpp>
#include <adaptsph/state.hpp>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

namespace adaptsph::contact {
namespace {

namespace fs = std::filesystem;

class BodyVtk : public Module {
 public:
  explicit BodyVtk(const ModuleArgs& a)
      : schedule_(a.params.real("interval")),
        names_(a.params.names("bodies")),
        errors_(a.params),
        prefix_(a.params.has("file_prefix") ? a.params.string("file_prefix") : a.block_name) {}

  void declare(ModuleDeclaration& d) override { d.runs_at(Stage::output); }

  void setup(Simulation& sim) override { dir_ = sim.output_directory(); }

  void run(Stage, Simulation& sim) override {
    if (!resolved_) resolve(sim);
    if (!schedule_.due(sim)) return;
    write(sim);
    schedule_.wrote(sim.time);
  }

  void finish(Simulation& sim) override {
    if (resolved_ && last_time_ < sim.time) write(sim);
    if (!series_.empty())
      sim.log() << "Body meshes: open " << (dir_ / (prefix_ + "_" + series_.front().body->name + ".pvd")).string()
                << (series_.size() > 1 ? " (and one .pvd per other body)" : "") << " in ParaView\n";
  }

  void save_state(StateWriter& w, const Simulation&) const override {
    schedule_.save(w);
    w.write("last_time", last_time_);
    for (const auto& s : series_) {
      std::vector<double> times;
      std::vector<std::string> names;
      for (const auto& [t, name] : s.frames) {
        times.push_back(t);
        names.push_back(name);
      }
      w.write(s.body->name + "/frame_times", std::span<const double>(times));
      w.write(s.body->name + "/frame_files", names);
    }
  }
  void restore_state(const StateReader& r, Simulation& sim) override {
    schedule_.restore(r);
    last_time_ = r.real("last_time");
    if (!resolved_) resolve(sim);
    for (auto& s : series_) {
      if (!r.has(s.body->name + "/frame_times")) continue;  // not written yet when the checkpoint was
      const auto times = r.reals(s.body->name + "/frame_times");
      const auto names = r.texts(s.body->name + "/frame_files");
      s.frames.clear();
      for (std::size_t i = 0; i < times.size() && i < names.size(); ++i) s.frames.emplace_back(times[i], names[i]);
    }
  }

 private:
  struct Series {
    const Body* body;
    std::vector<std::pair<double, std::string>> frames;
  };

  void resolve(Simulation& sim) {
    resolved_ = true;
    std::vector<std::string> names = names_.empty() ? sim.bodies.names() : names_;
    for (const auto& n : names) {
      const Body* b = sim.bodies.find(n);
      if (!b)
        throw errors_.param_error("bodies", "there is no body '" + n + "'",
                                  {suggestion_note(n, sim.bodies.names(), "bodies")});
      series_.push_back({b, {}});
    }
  }

  void write(Simulation& sim) {
    last_time_ = sim.time;
    for (auto& s : series_) {
      const Body& b = *s.body;
      vtkNew<vtkPoints> points;
      points->SetDataTypeToDouble();
      vtkNew<vtkDoubleArray> velocity;
      velocity->SetName("velocity");
      velocity->SetNumberOfComponents(3);
      for (const auto& X : b.mesh.vertices) {
        const Vec3 x = b.to_world(X);
        const Vec3 v = b.velocity_at(x);
        points->InsertNextPoint(x.data());
        velocity->InsertNextTuple(v.data());
      }
      vtkNew<vtkCellArray> polys;
      vtkNew<vtkDoubleArray> normals;
      normals->SetName("normal");
      normals->SetNumberOfComponents(3);
      for (const auto& t : b.mesh.triangles) {
        vtkIdType ids[3] = {t[0], t[1], t[2]};
        polys->InsertNextCell(3, ids);
        const Vec3 &p = b.mesh.vertices[t[0]], &q = b.mesh.vertices[t[1]], &r = b.mesh.vertices[t[2]];
        const Vec3 e1{q[0] - p[0], q[1] - p[1], q[2] - p[2]}, e2{r[0] - p[0], r[1] - p[1], r[2] - p[2]};
        Vec3 n = b.rotate({e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]});
        const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (len > 0)
          for (auto& c : n) c /= len;
        normals->InsertNextTuple(n.data());
      }
      vtkNew<vtkPolyData> poly;
      poly->SetPoints(points);
      poly->SetPolys(polys);
      poly->GetPointData()->AddArray(velocity);
      poly->GetCellData()->AddArray(normals);
      char num[32];
      std::snprintf(num, sizeof num, "_%06zu.vtp", s.frames.size());
      const std::string stem = prefix_ + "_" + b.name;
      fs::path file = dir_ / (stem + num);
      vtkNew<vtkXMLPolyDataWriter> writer;
      writer->SetInputData(poly);
      // Inline base64, as output/vtk writes (raw appended data trips ParaView 5.11 on Debian 12).
      writer->SetDataModeToBinary();
      writer->SetCompressorTypeToZLib();
      output::write_atomically(file, "output/body_vtk", [&](const fs::path& tmp) {
        writer->SetFileName(tmp.c_str());
        if (writer->Write() != 1) throw RunError("output/body_vtk: cannot write " + file.string());
      });
      s.frames.emplace_back(sim.time, file.filename().string());
      write_collection(stem, s.frames);
    }
  }

  void write_collection(const std::string& stem, const std::vector<std::pair<double, std::string>>& frames) const {
    std::string text = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
    char t[64];
    for (const auto& [time, name] : frames) {
      std::snprintf(t, sizeof t, "%.17g", time);
      text += std::string("    <DataSet timestep=\"") + t + "\" part=\"0\" file=\"" + name + "\"/>\n";
    }
    text += "  </Collection>\n</VTKFile>\n";
    output::write_text_atomically(dir_ / (stem + ".pvd"), "output/body_vtk", text);
  }

  output::OutputSchedule schedule_;
  std::vector<std::string> names_;
  BlockErrors errors_;
  std::string prefix_;
  fs::path dir_;
  double last_time_ = -1.0;
  bool resolved_ = false;
  std::vector<Series> series_;
};

}  // namespace

void register_body_output(Registrar& r) {
  Schema s("output", "body_vtk",
           "The [Bodies] meshes as VTK XML PolyData (.vtp) per output time, where they are then, with one .pvd "
           "collection per body (<file_prefix>_<body>.pvd) for ParaView; use the particles' output interval.");
  s.real("interval", dim::time, "simulated time between files; 0 writes every step").optional("0").at_least(0);
  s.names("bodies", "bodies to write (default: all)").optional("");
  s.string("file_prefix", "file name prefix (default: the block name)").optional();
  r.add<BodyVtk>(std::move(s));
}

}  // namespace adaptsph::contact
