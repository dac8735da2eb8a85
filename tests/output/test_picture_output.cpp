// output/picture through the adaptsph executable, as a user runs it: the PNG files it writes, read
// back with VTK's PNG reader; the colours at blocks of known value against the colour map; the rim
// of refined particles; and the input errors, at the deck's line and column.
#include "../support/deck_run.hpp"

#include <gtest/gtest.h>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

using namespace adaptsph::testing;
namespace fs = std::filesystem;

namespace {

using Rgb = std::array<int, 3>;
const Rgb kWhite{255, 255, 255};
const Rgb kRim{20, 20, 20};  // the module's outline colour
// Viridis at t = 0, 0.25, 0.5, 0.75, 1 (matplotlib's table): the module's colour map at its samples.
const Rgb kViridis0{68, 1, 84}, kViridis25{59, 82, 139}, kViridis50{33, 145, 140}, kViridis75{94, 201, 98},
    kViridis100{253, 231, 37};

// Two still blocks 2 mm apart, 4 mm x 2 mm each: 'light' (1000 kg/m^3, 0.5 mm lattice) at x = 0..4 mm,
// 'heavy' (3000 kg/m^3, 0.25 mm lattice) at x = 6..10 mm, both moving at |v| = 5 mm/s.
std::string two_blocks(const std::string& picture) {
  return "[Problem]\n  dimension = 2\n  end_time = 2 ms\n[]\n"
         "[Geometry]\n"
         "  [light]\n    type = box\n    origin = '0 0'\n    size = '4 mm 2 mm'\n    spacing = 0.5 mm\n"
         "    density = 1000 kg/m^3\n  []\n"
         "  [heavy]\n    type = box\n    origin = '6 mm, 0'\n    size = '4 mm 2 mm'\n    spacing = 0.25 mm\n"
         "    density = 3000 kg/m^3\n  []\n"
         "[]\n"
         "[Conditions]\n"
         "  [none]\n    type = gravity\n    acceleration = '0 0 m/s^2'\n  []\n"
         "  [drift]\n    type = initial_velocity\n    velocity = '3 mm/s, 4 mm/s'\n  []\n"
         "[]\n"
         "[Integrator]\n  type = leapfrog\n  dt = 1 ms\n[]\n"
         "[Outputs]\n  [picture]\n    type = picture\n" +
         picture + "  []\n[]\n";
}

std::string write_deck(const std::string& name, const std::string& text) {
  fs::path path = fs::temp_directory_path() / ("adaptsph-test-" + std::to_string(::getpid()) + "-" + name);
  std::ofstream(path) << text;
  return path.string();
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct Picture {
  int width = 0, height = 0;
  std::vector<Rgb> pixels;  // rows from the top, as a viewer shows them
  Rgb at(int x, int y) const { return pixels.at(static_cast<std::size_t>(y) * width + x); }
};

// The PNG's own header (signature, IHDR size, 8-bit RGB), then the pixels as VTK decodes them.
Picture read_png(const fs::path& file) {
  Picture p;
  const std::string bytes = slurp(file);
  EXPECT_GE(bytes.size(), 33u) << file;
  if (bytes.size() < 33) return p;
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << file;
  EXPECT_EQ(bytes.substr(12, 4), "IHDR") << file;
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v = v << 8 | static_cast<unsigned char>(bytes[at + k]);
    return static_cast<int>(v);
  };
  const int header_width = be32(16), header_height = be32(20);
  EXPECT_EQ(bytes[24], 8) << "bit depth";
  EXPECT_EQ(bytes[25], 2) << "colour type RGB";

  vtkNew<vtkPNGReader> reader;
  EXPECT_TRUE(reader->CanReadFile(file.c_str())) << file;
  reader->SetFileName(file.c_str());
  reader->Update();
  vtkImageData* img = reader->GetOutput();
  int dims[3];
  img->GetDimensions(dims);
  EXPECT_EQ(img->GetNumberOfScalarComponents(), 3);
  EXPECT_EQ(dims[0], header_width);
  EXPECT_EQ(dims[1], header_height);
  p.width = dims[0];
  p.height = dims[1];
  p.pixels.resize(static_cast<std::size_t>(p.width) * p.height);
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x)
      for (int c = 0; c < 3; ++c)  // VTK's rows run from the bottom
        p.pixels[static_cast<std::size_t>(y) * p.width + x][c] =
            static_cast<int>(img->GetScalarComponentAsDouble(x, p.height - 1 - y, 0, c));
  return p;
}

// The bounding box (inclusive) of the pixels of colour `c` in rows holding at least 20 of them, so
// the one or two matching pixels per row of the colour bar are left out.
struct Box {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
  int width() const { return x1 - x0 + 1; }
  int height() const { return y1 - y0 + 1; }
  bool found() const { return x1 >= x0; }
};
Box region_of(const Picture& p, const Rgb& c) {
  Box b;
  for (int y = 0; y < p.height; ++y) {
    int count = 0, lo = p.width, hi = -1;
    for (int x = 0; x < p.width; ++x)
      if (p.at(x, y) == c) ++count, lo = std::min(lo, x), hi = std::max(hi, x);
    if (count < 20) continue;
    b.x0 = std::min(b.x0, lo), b.x1 = std::max(b.x1, hi), b.y0 = std::min(b.y0, y), b.y1 = std::max(b.y1, y);
  }
  return b;
}

int count_in(const Picture& p, const Box& b, const Rgb& c) {
  int n = 0;
  for (int y = b.y0; y <= b.y1; ++y)
    for (int x = b.x0; x <= b.x1; ++x) n += p.at(x, y) == c;
  return n;
}

std::string rgb_text(const Rgb& c) {
  return "(" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) + ")";
}

// The two blocks' regions in a picture coloured so that 'light' is `light` and 'heavy' is `heavy`:
// each 4 x 2 mm, 2 mm apart, filled with exactly that colour, white between and around them.
void expect_two_blocks(const Picture& p, const Rgb& light, const Rgb& heavy) {
  Box a = region_of(p, light), b = region_of(p, heavy);
  ASSERT_TRUE(a.found()) << "no region of colour " << rgb_text(light);
  ASSERT_TRUE(b.found()) << "no region of colour " << rgb_text(heavy);
  EXPECT_EQ(count_in(p, a, light), a.width() * a.height()) << "the light block is uniformly " << rgb_text(light);
  EXPECT_EQ(count_in(p, b, heavy), b.width() * b.height()) << "the heavy block is uniformly " << rgb_text(heavy);
  // The picture's aspect is the particles': 4 x 2 mm each, 10 mm across both.
  EXPECT_NEAR(a.width(), 2.0 * a.height(), 2);
  EXPECT_NEAR(b.width(), a.width(), 2);
  EXPECT_NEAR(b.height(), a.height(), 1);
  EXPECT_NEAR(b.x1 - a.x0 + 1, 5.0 * a.height(), 3);
  EXPECT_NEAR(b.x0 - a.x1 - 1, a.width() / 2.0, 2) << "the 2 mm gap";
  EXPECT_NEAR(a.y0, b.y0, 1);
  const int mid = (a.y0 + a.y1) / 2;
  for (int x = a.x1 + 2; x < b.x0 - 1; ++x) EXPECT_EQ(p.at(x, mid), kWhite) << "gap at x = " << x;
  EXPECT_EQ(p.at((a.x0 + a.x1) / 2, a.y0 - 2), kWhite) << "above the light block";
  EXPECT_EQ(p.at((b.x0 + b.x1) / 2, b.y1 + 2), kWhite) << "below the heavy block";
  EXPECT_GT(p.height, a.height()) << "room for the title and the colour bar";
}

TEST(PictureOutput, WritesAPictureAtEachOutputTimeAndTheLatestUnderOneName) {
  DeckRun r = run_deck(write_deck("picture-files.deck", two_blocks("    field = density\n    interval = 1 ms\n    width = 600\n")),
                       "picture-files");
  ASSERT_EQ(r.status, 0) << r.log;
  for (const char* name : {"picture-0000.png", "picture-0001.png", "picture-0002.png", "picture.png"})
    EXPECT_TRUE(fs::exists(r.out / name)) << name;
  EXPECT_FALSE(fs::exists(r.out / "picture-0003.png")) << "t = 0, 1 and 2 ms, the last state once";
  EXPECT_EQ(slurp(r.out / "picture.png"), slurp(r.out / "picture-0002.png")) << "picture.png is the latest";
  EXPECT_NE(r.log.find((r.out / "picture.png").string()), std::string::npos) << "the run names the file\n" << r.log;
  Picture p = read_png(r.out / "picture.png");
  EXPECT_EQ(p.width, 600);
  fs::remove_all(r.out);
}

TEST(PictureOutput, BlocksTakeTheColourMapsColourOfTheirValue) {
  DeckRun r = run_deck(write_deck("picture-range.deck", two_blocks("    field = density\n    range = '0 4000 kg/m^3'\n")),
                       "picture-range");
  ASSERT_EQ(r.status, 0) << r.log;
  Picture p = read_png(r.out / "picture.png");
  EXPECT_EQ(p.width, 1200) << "the default width";
  // 1000 and 3000 kg/m^3 are a quarter and three quarters of the range.
  expect_two_blocks(p, kViridis25, kViridis75);
  fs::remove_all(r.out);
}

TEST(PictureOutput, WithoutARangeEachPictureSpansItsOwnMinimumToMaximum) {
  DeckRun r = run_deck(write_deck("picture-auto.deck", two_blocks("    field = density\n    width = 800\n")), "picture-auto");
  ASSERT_EQ(r.status, 0) << r.log;
  Picture p = read_png(r.out / "picture-0000.png");
  EXPECT_EQ(p.width, 800);
  expect_two_blocks(p, kViridis0, kViridis100);
  fs::remove_all(r.out);
}

TEST(PictureOutput, AVectorFieldIsShownByItsMagnitude) {
  // |(3, 4) mm/s| = 5 mm/s, the middle of 0..10 mm/s, in both blocks.
  DeckRun r = run_deck(write_deck("picture-speed.deck", two_blocks("    field = velocity\n    range = '0 10 mm/s'\n")),
                       "picture-speed");
  ASSERT_EQ(r.status, 0) << r.log;
  Picture p = read_png(r.out / "picture.png");
  Box both = region_of(p, kViridis50);
  ASSERT_TRUE(both.found());
  EXPECT_NEAR(both.width(), 5.0 * both.height(), 3) << "both blocks, 10 x 2 mm";
  fs::remove_all(r.out);
}

// The spinning plate of tests/refinement, whose right half is split at the first step.
std::string refined_plate(const std::string& picture) {
  std::string text = slurp(std::string(ADAPTSPH_SOURCE_DIR) + "/tests/refinement/decks/spinning-refined.deck");
  const std::string outputs = "[Outputs]\n";
  auto at = text.find(outputs);
  EXPECT_NE(at, std::string::npos);
  text.insert(at + outputs.size(), "  [picture]\n    type = picture\n    width = 800\n" + picture + "  []\n");
  return text;
}

TEST(PictureOutput, RefinedParticlesHaveADarkRim) {
  DeckRun r = run_deck(write_deck("picture-refined.deck", refined_plate("    field = level\n")), "picture-refined", "Problem/max_steps=1");
  ASSERT_EQ(r.status, 0) << r.log;
  Picture p = read_png(r.out / "picture.png");
  // level 0 at the bottom of the colour map, level 1 at the top.
  Box coarse = region_of(p, kViridis0), refined = region_of(p, kViridis100);
  ASSERT_TRUE(coarse.found());
  ASSERT_TRUE(refined.found()) << "the right half is refined";
  EXPECT_LT(coarse.x1, refined.x0 + 3) << "refined on the right";
  EXPECT_EQ(count_in(p, coarse, kRim), 0) << "original particles have no rim";
  const int rim = count_in(p, refined, kRim), area = refined.width() * refined.height();
  EXPECT_GT(rim, area / 5) << "children of 0.25 mm are ~10 px wide, each with a one-pixel rim";
  fs::remove_all(r.out);

  DeckRun plain = run_deck(write_deck("picture-plain.deck", refined_plate("    field = level\n    outline_refined = false\n")),
                           "picture-plain", "Problem/max_steps=1");
  ASSERT_EQ(plain.status, 0) << plain.log;
  Picture q = read_png(plain.out / "picture.png");
  Box children = region_of(q, kViridis100);
  ASSERT_TRUE(children.found());
  EXPECT_EQ(count_in(q, children, kRim), 0) << "outline_refined = false draws no rim";
  fs::remove_all(plain.out);
}

// ---- input errors: `adaptsph check` exits 1 with file:line:column, the block and the parameter ----

// "deck:line:column: error: [Outputs/picture] " for `token` on the deck's line holding `line_text`.
std::string error_at(const std::string& deck, const std::string& text, const std::string& line_text,
                     const std::string& token) {
  const auto at = text.find(line_text);
  EXPECT_NE(at, std::string::npos) << line_text;
  const auto line_start = text.rfind('\n', at) + 1;
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  const int column = 1 + static_cast<int>(text.find(token, at) - line_start);
  return deck + ":" + std::to_string(line) + ":" + std::to_string(column) + ": error: [Outputs/picture] ";
}

void expect_error(const std::string& name, const std::string& picture, const std::string& line_text,
                  const std::string& token, const std::string& message) {
  const std::string text = two_blocks(picture);
  const std::string deck = write_deck(name, text);
  DeckRun r = run_deck(deck, name + "-run", "", "check");
  EXPECT_EQ(r.status, 1) << r.log;
  const std::string expected = error_at(deck, text, line_text, token) + message;
  EXPECT_NE(r.log.find(expected), std::string::npos) << "expected: " << expected << "\ngot:\n" << r.log;
  fs::remove_all(r.out);
}

TEST(PictureCheck, AnUnknownFieldIsNamedWithTheNearestOne) {
  expect_error("picture-unknown.deck", "    field = densty\n", "field = densty", "densty",
               "'field': this scene has no particle field or component 'densty'");
  const std::string text = two_blocks("    field = densty\n");
  DeckRun r = run_deck(write_deck("picture-unknown.deck", text), "picture-unknown-note", "", "check");
  EXPECT_NE(r.log.find("did you mean 'density'?"), std::string::npos) << r.log;
}

TEST(PictureCheck, ATensorFieldNeedsAComponent) {
  // The stress exists only with [Materials]: the spinning plate has it.
  const std::string text = refined_plate("    field = stress\n");
  const std::string deck = write_deck("picture-tensor.deck", text);
  DeckRun r = run_deck(deck, "picture-tensor", "", "check");
  EXPECT_EQ(r.status, 1) << r.log;
  const std::string expected = error_at(deck, text, "field = stress", "stress") +
                               "'field': 'stress' is a tensor field; name one of its components";
  EXPECT_NE(r.log.find(expected), std::string::npos) << "expected: " << expected << "\ngot:\n" << r.log;
  fs::remove_all(r.out);
}

TEST(PictureCheck, ARangeWhoseLowEndIsNotBelowItsHighEndIsRefused) {
  expect_error("picture-inverted.deck", "    field = density\n    range = '3000 1000 kg/m^3'\n", "range =", "3000",
               "'range': the lowest value must be below the highest, got 3000 and 1000 kg/m^3");
  expect_error("picture-empty-range.deck", "    field = density\n    range = '1000 1000 kg/m^3'\n", "range =", "1000",
               "'range': the lowest value must be below the highest");
}

TEST(PictureCheck, ARangeInAnotherQuantitysUnitIsRefused) {
  expect_error("picture-unit.deck", "    field = density\n    range = '0 400 MPa'\n", "range =", "0",
               "'range': 'density' is a density (kg/m^3), but the range is a pressure (Pa)");
  expect_error("picture-no-unit.deck", "    field = velocity_x\n    range = '0 10'\n", "range =", "0",
               "'range': 'velocity_x' is a velocity (m/s), but the range is dimensionless");
}

TEST(PictureCheck, AWidthOutOfRangeIsRefused) {
  expect_error("picture-width.deck", "    field = density\n    width = 20000\n", "width = 20000", "20000",
               "'width' = 20000 is out of range");
}

TEST(PictureCheck, AThreeDimensionalDeckIsRefused) {
  const std::string text =
      "[Problem]\n  dimension = 3\n  end_time = 1 ms\n[]\n"
      "[Geometry]\n  [cube]\n    type = box\n    origin = '0 0 0'\n    size = '1 mm 1 mm 1 mm'\n"
      "    spacing = 0.5 mm\n    density = 1000 kg/m^3\n  []\n[]\n"
      "[Conditions]\n  [none]\n    type = gravity\n    acceleration = '0 0 0 m/s^2'\n  []\n[]\n"
      "[Integrator]\n  type = leapfrog\n  dt = 1 ms\n[]\n"
      "[Outputs]\n  [picture]\n    type = picture\n  []\n[]\n";
  const std::string deck = write_deck("picture-3d.deck", text);
  DeckRun r = run_deck(deck, "picture-3d", "", "check");
  EXPECT_EQ(r.status, 1) << r.log;
  const std::string expected =
      error_at(deck, text, "[picture]", "picture") + "output/picture draws 2D runs only, and this deck is 3D";
  EXPECT_NE(r.log.find(expected), std::string::npos) << "expected: " << expected << "\ngot:\n" << r.log;
}

}  // namespace
