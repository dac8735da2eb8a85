// Bad [Bodies] and [Contact] input is refused by `adaptsph check`, before anything runs, with the
// deck location and the reason.
#include "../support/shell.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

struct Result {
  int status = -1;
  std::string log;
};

Result run(const std::string& command, const std::string& deck_text, const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("adaptsph-contact-input-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::path deck = dir / (name + ".deck");
  std::ofstream(deck) << deck_text;
  using adaptsph::testing::shell_quote;
  auto sh = adaptsph::testing::run_shell(shell_quote(ADAPTSPH_EXE) + " " + command + " " + shell_quote(deck.string()) +
                                         " Problem/output_directory=" + shell_quote((dir / (name + "-out")).string()) + " 2>&1");
  return {sh.status, std::move(sh.output)};
}

// A small valid 2D scene; `bodies` and `contact` replace its [Bodies] and [Contact] blocks.
std::string scene(const std::string& bodies, const std::string& contact) {
  return "[Problem]\n  dimension = 2\n  end_time = 10 us\n[]\n"
         "[Geometry]\n  [block]\n    type = box\n    origin = '0 0.1 mm'\n    size = '2 mm, 2 mm'\n"
         "    spacing = 0.5 mm\n    density = 1000 kg/m^3\n  []\n[]\n"
         "[Bodies]\n" + bodies + "[]\n[Contact]\n" + contact + "[]\n"
         "[Integrator]\n  type = leapfrog\n[]\n";
}

// The floor plane of the scenes, with extra lines for its block.
std::string floor_plane(const std::string& extra = "") {
  return "  [floor]\n    type = plane\n    point = '0 0'\n    normal = '0 1'\n    length = 10 mm\n" + extra + "  []\n";
}
const std::string kFloor = floor_plane();
const std::string kContact =
    "  [floor]\n    type = penalty_mesh\n    bodies = floor\n    psi = 10 N\n    range = 0.2 mm\n  []\n";

}  // namespace

TEST(ContactInput, GoodSceneChecksAndRuns) {
  Result r = run("check", scene(kFloor, kContact), "good");
  EXPECT_EQ(r.status, 0) << r.log;
  r = run("run", scene(kFloor, kContact), "good-run");
  EXPECT_EQ(r.status, 0) << r.log;
}

TEST(ContactInput, MissingMeshFileNamesThePath) {
  Result r = run("check",
                 scene("  [part]\n    type = mesh_file\n    file = no/such/part.stl\n  []\n",
                       "  [c]\n    type = penalty_mesh\n    bodies = part\n    psi = 1 N\n    range = 1 mm\n  []\n"),
                 "missing");
  EXPECT_EQ(r.status, 1) << r.log;
  EXPECT_NE(r.log.find("missing.deck:"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("no such mesh file"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("no/such/part.stl"), std::string::npos) << r.log;
}

TEST(ContactInput, NonTriangleFacesAreRefused) {
  fs::path dir = fs::temp_directory_path() / ("adaptsph-contact-input-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "quad.obj") << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  Result r = run("check",
                 scene("  [part]\n    type = mesh_file\n    file = quad.obj\n  []\n",
                       "  [c]\n    type = penalty_mesh\n    bodies = part\n    psi = 1 N\n    range = 1 mm\n  []\n"),
                 "quad");
  EXPECT_EQ(r.status, 1) << r.log;
  EXPECT_NE(r.log.find("face 1 has 4 vertices"), std::string::npos) << r.log;
}

TEST(ContactInput, RangeMustBePositive) {
  Result r = run("check",
                 scene(kFloor, "  [floor]\n    type = penalty_mesh\n    bodies = floor\n    psi = 10 N\n    range = 0 mm\n  []\n"),
                 "range");
  EXPECT_EQ(r.status, 1) << r.log;
  EXPECT_NE(r.log.find("range.deck:"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("'range'"), std::string::npos) << r.log;
}

TEST(ContactInput, UnknownMotionListsTheChoices) {
  Result r = run("check",
                 scene(floor_plane("    motion = rigit\n"), kContact),
                 "motion");
  EXPECT_EQ(r.status, 1) << r.log;
  EXPECT_NE(r.log.find("motion"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("rigid"), std::string::npos) << r.log;
}

TEST(ContactInput, RigidBodyNeedsMassAndPrescribedNeedsVelocity) {
  Result r = run("check",
                 scene(floor_plane("    motion = rigid\n    density = 1000 kg/m^3\n"), kContact),
                 "open-rigid");
  EXPECT_EQ(r.status, 1) << r.log;
  EXPECT_NE(r.log.find("not closed"), std::string::npos) << r.log;
  r = run("check",
          scene(floor_plane("    motion = prescribed\n"), kContact),
          "no-velocity");
  EXPECT_EQ(r.status, 1) << r.log;
  EXPECT_NE(r.log.find("needs 'velocity'"), std::string::npos) << r.log;
}

TEST(ContactInput, UnknownBodyIsReportedBeforeTheFirstStep) {
  Result r = run("run",
                 scene(kFloor, "  [floor]\n    type = penalty_mesh\n    bodies = flor\n    psi = 10 N\n    range = 0.2 mm\n  []\n"),
                 "unknown-body");
  EXPECT_NE(r.status, 0) << r.log;
  EXPECT_NE(r.log.find("there is no body 'flor'"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("floor"), std::string::npos) << r.log;
}

// reference_spacing gives the particle's size only with reference_mass, and the smallest particles
// must still reach the wall: both are refused at check with the parameter's location.
TEST(ContactInput, ReferenceSpacingNeedsReferenceMassAndRange) {
  const std::string head = "  [floor]\n    type = penalty_mesh\n    bodies = floor\n    psi = 10 N\n    range = 0.2 mm\n";
  Result r = run("check", scene(kFloor, head + "    reference_spacing = 0.4 mm\n  []\n"), "spacing-alone");
  EXPECT_EQ(r.status, 1) << r.log;
  EXPECT_NE(r.log.find("spacing-alone.deck:"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("'reference_spacing': needs 'reference_mass'"), std::string::npos) << r.log;
  r = run("check", scene(kFloor, head + "    reference_mass = 0.25 mg\n    reference_spacing = 0.5 mm\n  []\n"), "spacing-range");
  EXPECT_EQ(r.status, 1) << r.log;
  EXPECT_NE(r.log.find("more than twice 'range'"), std::string::npos) << r.log;
  r = run("check", scene(kFloor, head + "    reference_mass = 0.25 mg\n    reference_spacing = 0.4 mm\n  []\n"), "spacing-good");
  EXPECT_EQ(r.status, 0) << r.log;
}
