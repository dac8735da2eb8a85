// output/picture: a PNG picture of a 2D run per output time, drawn in software (no display, no
// Python): each particle a square of its own area m / rho coloured by one field through viridis,
// refined particles outlined, a colour bar with its numbers, the field and the time written in a
// built-in 5x7 bitmap font. Files: <prefix>-NNNN.png per output time and <prefix>.png, the latest;
// each written to a temporary and renamed into place (atomic_file.hpp), so a kill leaves no half picture.
#include "atomic_file.hpp"
#include "output_schedule.hpp"

#include <adaptsph/plugin.hpp>
#include <adaptsph/simulation.hpp>
#include <adaptsph/state.hpp>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>

namespace adaptsph {
namespace {

namespace fs = std::filesystem;

struct Rgb {
  std::uint8_t r, g, b;
  bool operator==(const Rgb&) const = default;
};
constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kInk{30, 30, 30};
constexpr Rgb kOutline{20, 20, 20};
constexpr Rgb kNotANumber{160, 160, 160};

// Viridis (perceptually uniform, readable in grey and by most colour-blind viewers), sampled at
// t = 0, 1/8, ..., 1; between samples linear.
constexpr std::array<Rgb, 9> kViridis = {{{68, 1, 84},
                                          {71, 45, 123},
                                          {59, 82, 139},
                                          {44, 114, 142},
                                          {33, 145, 140},
                                          {40, 174, 128},
                                          {94, 201, 98},
                                          {173, 220, 48},
                                          {253, 231, 37}}};

Rgb viridis(double t) {
  if (!std::isfinite(t)) return kNotANumber;
  t = std::clamp(t, 0.0, 1.0) * (kViridis.size() - 1);
  const std::size_t k = std::min(static_cast<std::size_t>(t), kViridis.size() - 2);
  const double f = t - static_cast<double>(k);
  auto mix = [f](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>(std::lround(a + f * (static_cast<double>(b) - a)));
  };
  const Rgb &a = kViridis[k], &b = kViridis[k + 1];
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

// An RGB image, rows from the top.
struct Image {
  int width = 0, height = 0;
  std::vector<Rgb> pixels;
  Image(int w, int h) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h, kWhite) {}
  void fill(int x0, int y0, int x1, int y1, Rgb c) {  // [x0, x1) x [y0, y1), clipped
    x0 = std::max(x0, 0), y0 = std::max(y0, 0), x1 = std::min(x1, width), y1 = std::min(y1, height);
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) pixels[static_cast<std::size_t>(y) * width + x] = c;
  }
};

// ---- a 5x7 bitmap font: seven rows per glyph, bit 4 the leftmost column -------------------------

struct Glyph {
  char c;
  std::uint8_t rows[7];
};
constexpr Glyph kFont[] = {
    {' ', {0, 0, 0, 0, 0, 0, 0}},
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}}, {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}}, {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}}, {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}}, {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}}, {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'A', {0x0E, 0x11, 0x11, 0x11, 0x1F, 0x11, 0x11}}, {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
    {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}}, {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
    {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}}, {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
    {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}}, {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}}, {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
    {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}}, {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
    {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}}, {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
    {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}}, {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
    {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}}, {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
    {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}}, {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}}, {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}}, {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
    {'Y', {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04}}, {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
    {'a', {0x00, 0x00, 0x0E, 0x01, 0x0F, 0x11, 0x0F}}, {'b', {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x1E}},
    {'c', {0x00, 0x00, 0x0E, 0x10, 0x10, 0x11, 0x0E}}, {'d', {0x01, 0x01, 0x0D, 0x13, 0x11, 0x11, 0x0F}},
    {'e', {0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E}}, {'f', {0x06, 0x09, 0x08, 0x1C, 0x08, 0x08, 0x08}},
    {'g', {0x00, 0x00, 0x0F, 0x11, 0x0F, 0x01, 0x0E}}, {'h', {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x11}},
    {'i', {0x04, 0x00, 0x0C, 0x04, 0x04, 0x04, 0x0E}}, {'j', {0x02, 0x00, 0x06, 0x02, 0x02, 0x12, 0x0C}},
    {'k', {0x10, 0x10, 0x12, 0x14, 0x18, 0x14, 0x12}}, {'l', {0x0C, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'m', {0x00, 0x00, 0x1A, 0x15, 0x15, 0x11, 0x11}}, {'n', {0x00, 0x00, 0x16, 0x19, 0x11, 0x11, 0x11}},
    {'o', {0x00, 0x00, 0x0E, 0x11, 0x11, 0x11, 0x0E}}, {'p', {0x00, 0x00, 0x1E, 0x11, 0x1E, 0x10, 0x10}},
    {'q', {0x00, 0x00, 0x0D, 0x13, 0x0F, 0x01, 0x01}}, {'r', {0x00, 0x00, 0x16, 0x19, 0x10, 0x10, 0x10}},
    {'s', {0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E}}, {'t', {0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06}},
    {'u', {0x00, 0x00, 0x11, 0x11, 0x11, 0x13, 0x0D}}, {'v', {0x00, 0x00, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'w', {0x00, 0x00, 0x11, 0x11, 0x15, 0x15, 0x0A}}, {'x', {0x00, 0x00, 0x11, 0x0A, 0x04, 0x0A, 0x11}},
    {'y', {0x00, 0x00, 0x11, 0x11, 0x0F, 0x01, 0x0E}}, {'z', {0x00, 0x00, 0x1F, 0x02, 0x04, 0x08, 0x1F}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}}, {',', {0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08}},
    {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}}, {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}},
    {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}}, {'/', {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}},
    {'[', {0x0E, 0x08, 0x08, 0x08, 0x08, 0x08, 0x0E}}, {']', {0x0E, 0x02, 0x02, 0x02, 0x02, 0x02, 0x0E}},
    {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}}, {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
    {'_', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F}}, {'^', {0x04, 0x0A, 0x11, 0x00, 0x00, 0x00, 0x00}},
    {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}}, {'*', {0x00, 0x04, 0x15, 0x0E, 0x15, 0x04, 0x00}},
    {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}}, {'?', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x00, 0x04}},
};

const Glyph& glyph(char c) {
  for (const Glyph& g : kFont)
    if (g.c == c) return g;
  return kFont[std::size(kFont) - 1];  // '?'
}

// A glyph is 5 x 7 font pixels in a cell 6 wide; `scale` screen pixels per font pixel.
int text_width(const std::string& s, int scale) { return s.empty() ? 0 : (6 * static_cast<int>(s.size()) - 1) * scale; }
constexpr int kTextHeight = 7;

void draw_text(Image& img, int x, int y, const std::string& s, int scale, Rgb c) {
  for (char ch : s) {
    const Glyph& g = glyph(ch);
    for (int row = 0; row < 7; ++row)
      for (int col = 0; col < 5; ++col)
        if (g.rows[row] & (0x10 >> col))
          img.fill(x + col * scale, y + row * scale, x + (col + 1) * scale, y + (row + 1) * scale, c);
    x += 6 * scale;
  }
}

// ---- rasterising particles ----------------------------------------------------------------------

// A particle as the picture sees it: its centre, the side of its square, its value.
struct Dot {
  double x, y, side, value;
  bool refined;
};

// Where the plane goes in the image: the world point (x0, y1) (left, top) at pixel (left, top),
// `scale` pixels per metre, y up in the world and down in the image.
struct Frame {
  double x0, y1, scale;
  int left, top, width, height;
};

struct ColourScale {
  double min, max;
  Rgb operator()(double v) const { return viridis((v - min) / (max - min)); }
};

// Draws every dot as a filled square of its own size (at least one pixel), refined ones with a
// dark one-pixel rim, clipped to the frame. A function of the dots and the frame alone, so that
// once the particles are spread over MPI ranks each rank can draw its own into a frame and colour
// scale agreed globally (the bounding box and range reduced over ranks), and one rank composites
// the images: a pixel any rank drew wins over the background.
void rasterise(const std::vector<Dot>& dots, const Frame& f, const ColourScale& colour, bool outline_refined,
               Image& img) {
  const int right = f.left + f.width, bottom = f.top + f.height;
  // Clamped to just outside the frame before the conversion to int, which a far-off (or
  // non-finite) particle would overflow.
  auto pixel = [](double v, int lo, int hi) { return static_cast<int>(std::clamp(v, lo - 1.0, hi + 1.0)); };
  for (const Dot& d : dots) {
    const double cx = f.left + (d.x - f.x0) * f.scale, cy = f.top + (f.y1 - d.y) * f.scale;
    // A little more than half the side: squares of a lattice that has moved off the pixel grid
    // would otherwise leave single-pixel gaps between them.
    const double half = 0.5 * d.side * f.scale + 0.3;
    if (!std::isfinite(cx) || !std::isfinite(cy) || !std::isfinite(half)) continue;
    // The pixels whose centres lie inside the square; the one under its centre when none do.
    int x0 = pixel(std::ceil(cx - half - 0.5), f.left, right), x1 = pixel(std::floor(cx + half - 0.5) + 1, f.left, right);
    int y0 = pixel(std::ceil(cy - half - 0.5), f.top, bottom), y1 = pixel(std::floor(cy + half - 0.5) + 1, f.top, bottom);
    if (x1 <= x0) x0 = pixel(std::floor(cx), f.left, right), x1 = x0 + 1;
    if (y1 <= y0) y0 = pixel(std::floor(cy), f.top, bottom), y1 = y0 + 1;
    x0 = std::max(x0, f.left), y0 = std::max(y0, f.top), x1 = std::min(x1, right), y1 = std::min(y1, bottom);
    if (x1 <= x0 || y1 <= y0) continue;
    img.fill(x0, y0, x1, y1, colour(d.value));
    if (outline_refined && d.refined) {
      img.fill(x0, y0, x1, y0 + 1, kOutline);
      img.fill(x0, y1 - 1, x1, y1, kOutline);
      img.fill(x0, y0, x0 + 1, y1, kOutline);
      img.fill(x1 - 1, y0, x1, y1, kOutline);
    }
  }
}

// ---- numbers and units --------------------------------------------------------------------------

std::string number_text(double v) {
  if (std::abs(v) < 1e-12) v = 0;  // no "-1.2e-17" at a tick meant to be zero
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// A unit to show numbers in: its name and its size in SI.
struct ShownUnit {
  std::string name;
  double factor = 1.0, offset = 0.0;  // SI = factor * shown + offset (an offset only for degC)
  double shown(double si) const { return (si - offset) / factor; }
};

// The unit a field is stated in, from the "(unit)" its description ends with; none if it has none.
std::optional<Dimension> documented_dimension(const std::string& doc) {
  if (doc.empty() || doc.back() != ')') return std::nullopt;
  const std::size_t open = doc.rfind('(');
  if (open == std::string::npos) return std::nullopt;
  auto unit = parse_unit(doc.substr(open + 1, doc.size() - open - 2));
  if (!unit) return std::nullopt;
  return unit->dimension;
}

// "a pressure (Pa)", "dimensionless": for messages.
std::string describe(const Dimension& d) {
  return d.dimensionless() ? "dimensionless" : with_article(d.name()) + " (" + d.si_unit() + ")";
}

// Stresses in MPa and lengths in mm read better than Pa and m; otherwise SI.
ShownUnit default_unit(const std::optional<Dimension>& d) {
  if (!d || d->dimensionless()) return {};
  if (*d == dim::pressure) return {"MPa", 1e6};
  if (*d == dim::length) return {"mm", 1e-3};
  return {d->si_unit(), 1.0};
}

// The largest of s, ms, us, ns not above the end time, so the times of a run read as plain numbers.
ShownUnit time_unit(double end_time) {
  for (auto [name, factor] : {std::pair{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}})
    if (end_time >= factor) return {name, factor};
  return {"ns", 1e-9};
}

// ---- the module ---------------------------------------------------------------------------------

class PictureOutput : public Module {
 public:
  explicit PictureOutput(const ModuleArgs& a)
      : schedule_(a.params.real("interval")),
        field_(a.params.string("field")),
        range_text_(a.params.has("range") ? a.params.string("range") : ""),
        width_(static_cast<int>(a.params.integer("width"))),
        outline_refined_(a.params.boolean("outline_refined")),
        errors_(a.params),
        prefix_(a.params.has("file_prefix") ? a.params.string("file_prefix") : a.block_name) {
    if (a.dimension != 2)
      throw a.params.block_error("output/picture draws 2D runs only, and this deck is " + std::to_string(a.dimension) +
                                     "D",
                                 {"for a 3D run use an output of type vtk and open its .pvd in ParaView"});
  }

  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::output);
    position_ = d.reads<Vector>("position");
    mass_ = d.reads<Scalar>("mass");
    h_ = d.reads<Scalar>("h");
    density_ = d.reads_if_present<Scalar>("density");
  }

  void setup(Simulation& sim) override {
    resolve_field(sim.particles);
    if (!range_text_.empty()) parse_range(sim.variables());
    shown_ = fixed_range_ ? shown_ : default_unit(dimension_);
    time_unit_ = time_unit(sim.settings().end_time);
    dir_ = sim.output_directory();
    schedule_.restart();
  }

  // When to write: on output/vtk's schedule, so the pictures and the .vtp files share their times.
  void run(Stage, Simulation& sim) override {
    if (!schedule_.due(sim)) return;
    write(sim);
    schedule_.wrote(sim.time);
  }

  void save_state(StateWriter& w, const Simulation&) const override {
    w.write("pictures", static_cast<std::int64_t>(written_));
    w.write("last_time", last_time_);
    schedule_.save(w);
  }
  void restore_state(const StateReader& r, Simulation&) override {
    written_ = static_cast<int>(r.integer("pictures"));
    last_time_ = r.real("last_time");
    schedule_.restore(r);
  }

  void finish(Simulation& sim) override {
    if (written_ > 0 && last_time_ < sim.time) write(sim);
    if (written_ > 0)
      sim.log() << "Picture output: " << written_ << " PNG files; the latest is " << (dir_ / (prefix_ + ".png")).string()
                << "\n";
  }

 private:
  enum class Source { component, magnitude, level, group, id, origin };

  void resolve_field(const Particles& p) {
    static const std::vector<std::string> identity = {"level", "group", "id", "origin"};
    std::vector<std::string> available = p.field_names();
    available.insert(available.end(), identity.begin(), identity.end());
    if (auto it = std::find(identity.begin(), identity.end(), field_); it != identity.end()) {
      source_ = static_cast<Source>(static_cast<int>(Source::level) + (it - identity.begin()));
      dimension_ = dim::none;
      return;
    }
    if (p.has_field(field_) && p.field(field_).spec.kind == FieldKind::vector) {
      source_ = Source::magnitude;
      component_.field = field_;
    } else if (p.has_field(field_) && p.field(field_).spec.kind == FieldKind::tensor) {
      throw errors_.param_error("field", "'" + field_ + "' is a tensor field; name one of its components",
                                {"e.g. " + field_ + "_xx, " + field_ + "_xy or " + field_ + "_yy"});
    } else {
      try {
        component_ = find_component(p, field_);
      } catch (const std::invalid_argument& e) {
        throw errors_.param_error("field", e.what(), {suggestion_note(field_, available, "fields in this scene")});
      }
      source_ = Source::component;
    }
    dimension_ = documented_dimension(p.field(component_.field).spec.doc);
  }

  // "min max unit", e.g. '0 400 MPa'; in the field's unit, and min < max.
  void parse_range(const DeckVariables& vars) {
    const std::string example = "e.g. range = '0 400 MPa' for a stress";
    std::vector<Quantity> q;
    try {
      q = evaluate_vector(range_text_, vars);
    } catch (const std::exception& e) {
      throw errors_.param_error("range", e.what(), {"write the lowest and highest value and a unit, " + example});
    }
    if (q.size() != 2)
      throw errors_.param_error("range", "expects two values, the ends of the colour bar, got " +
                                             std::to_string(q.size()), {"write 'min max unit', " + example});
    const ShownUnit shown = default_unit(dimension_);
    if (dimension_)
      for (const Quantity& v : q)
        if (v.dimension_known && v.dimension != *dimension_)
          throw errors_.param_error(
              "range", "'" + field_ + "' is " + describe(*dimension_) + ", but the range is " + describe(v.dimension),
              {"e.g. range = '0 1" + (shown.name.empty() ? "" : " " + shown.name) + "' for '" + field_ + "'"});
    // Numbers are shown in the unit the range was written in.
    const std::size_t last = range_text_.find_last_of(" \t,");
    const std::string tail = last == std::string::npos ? "" : range_text_.substr(last + 1);
    auto unit = tail.empty() || std::isdigit(static_cast<unsigned char>(tail[0])) ? std::nullopt : parse_unit(tail);
    shown_ = unit ? ShownUnit{tail, unit->factor, unit->offset} : default_unit(dimension_);
    if (!(q[0].value < q[1].value))
      throw errors_.param_error("range", "the lowest value must be below the highest, got " +
                                             number_text(shown_.shown(q[0].value)) + " and " +
                                             number_text(shown_.shown(q[1].value)) +
                                             (shown_.name.empty() ? "" : " " + shown_.name));
    range_ = {q[0].value, q[1].value};
    fixed_range_ = true;
  }

  double value(const Particles& p, std::size_t i, const FieldArray* f) const {
    switch (source_) {
      case Source::level: return p.level[i];
      case Source::group: return p.group[i];
      case Source::id: return static_cast<double>(p.id[i]);
      case Source::origin: return static_cast<double>(p.origin[i]);
      case Source::magnitude: {
        double s = 0;
        for (int c = 0; c < f->components; ++c) s += f->at(i)[c] * f->at(i)[c];
        return std::sqrt(s);
      }
      case Source::component: break;
    }
    return f->at(i)[component_.component];
  }

  void write(Simulation& sim) {
    const Particles& p = sim.particles;
    const double* x = position_.in(p);
    const double* m = mass_.in(p);
    const double* h = h_.in(p);
    const double* rho = density_.in(p);
    const FieldArray* f = source_ == Source::component || source_ == Source::magnitude ? &p.field(component_.field) : nullptr;
    std::vector<Dot> dots(p.size());
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    double bx0 = lo, bx1 = -lo, by0 = lo, by1 = -lo;
    for (std::size_t i = 0; i < p.size(); ++i) {
      // In 2D m / rho is the particle's area; without a density the smoothing length stands in.
      const double side = rho && rho[i] > 0 && m[i] > 0 ? std::sqrt(m[i] / rho[i]) : h[i];
      dots[i] = {x[2 * i], x[2 * i + 1], side, value(p, i, f), p.level[i] > 0};
      if (std::isfinite(dots[i].value)) lo = std::min(lo, dots[i].value), hi = std::max(hi, dots[i].value);
      // A run that stopped on a non-finite state is still drawn, from its finite particles.
      if (!std::isfinite(x[2 * i]) || !std::isfinite(x[2 * i + 1]) || !std::isfinite(side)) continue;
      bx0 = std::min(bx0, x[2 * i] - side / 2), bx1 = std::max(bx1, x[2 * i] + side / 2);
      by0 = std::min(by0, x[2 * i + 1] - side / 2), by1 = std::max(by1, x[2 * i + 1] + side / 2);
    }
    ColourScale colour{lo, hi};
    if (fixed_range_) colour = {range_[0], range_[1]};
    else if (!(lo < hi)) {  // a uniform field (or none at all): its value mid-scale
      const double v = std::isfinite(lo) ? lo : 0.0, pad = v != 0 ? 0.5 * std::abs(v) : 1.0;
      colour = {v - pad, v + pad};
    }
    if (!(bx0 < bx1 && by0 < by1) || !std::isfinite(bx1 - bx0) || !std::isfinite(by1 - by0))
      bx0 = by0 = 0, bx1 = by1 = 1;  // nothing finite to frame: an empty picture

    // Layout, top to bottom: title line, the particles, the colour bar and its numbers.
    const int s = std::max(1, width_ / 400);  // screen pixels per font pixel
    const int pad = 8 * s;
    const int plot_w = width_ - 2 * pad;
    const double world_w = bx1 - bx0, world_h = by1 - by0;
    // A tall, thin body is drawn narrower rather than into an image of unbounded height.
    const int plot_h = static_cast<int>(std::clamp(std::round(plot_w * world_h / world_w), 1.0, 2.0 * width_));
    Frame frame{bx0, by1, std::min(plot_w / world_w, plot_h / world_h), pad, pad + kTextHeight * s + 6 * s, plot_w,
                plot_h};
    frame.left += static_cast<int>((plot_w - world_w * frame.scale) / 2);  // a body clamped in height: centred
    const int bar_top = frame.top + plot_h + 8 * s, bar_h = 8 * s;
    const int labels_top = bar_top + bar_h + 4 * s;
    Image img(width_, labels_top + kTextHeight * s + pad);

    rasterise(dots, frame, colour, outline_refined_, img);

    std::string title = field_;
    if (!shown_.name.empty()) title += " [" + shown_.name + "]";
    draw_text(img, pad, pad, title, s, kInk);
    const std::string when = "t = " + number_text(time_unit_.shown(sim.time)) + " " + time_unit_.name;
    draw_text(img, width_ - pad - text_width(when, s), pad, when, s, kInk);

    for (int px = 0; px < plot_w; ++px) {
      const double t = (px + 0.5) / plot_w;
      img.fill(pad + px, bar_top, pad + px + 1, bar_top + bar_h, viridis(t));
    }
    // As many evenly spaced numbers (5, 3 or 2) as fit without touching.
    for (int ticks : {5, 3, 2}) {
      std::vector<std::string> labels;
      int widest = 0;
      for (int k = 0; k < ticks; ++k) {
        const double v = colour.min + (colour.max - colour.min) * k / (ticks - 1);
        labels.push_back(number_text(shown_.shown(v)));
        widest = std::max(widest, text_width(labels.back(), s));
      }
      if (ticks > 2 && (widest + 6 * s) * (ticks - 1) > plot_w - widest) continue;
      for (int k = 0; k < ticks; ++k) {
        const int at = pad + static_cast<int>(std::lround(static_cast<double>(plot_w - 1) * k / (ticks - 1)));
        img.fill(at - s / 2, bar_top + bar_h, at - s / 2 + s, bar_top + bar_h + 3 * s, kInk);
        // The end numbers flush with the bar's ends, the others centred on their ticks.
        const int w = text_width(labels[k], s);
        const int left = k == 0 ? pad : k == ticks - 1 ? pad + plot_w - w : at - w / 2;
        draw_text(img, left, labels_top, labels[k], s, kInk);
      }
      break;
    }

    char num[32];
    std::snprintf(num, sizeof num, "-%04d.png", written_);
    const fs::path file = dir_ / (prefix_ + num);
    output::write_atomically(file, "output/picture", [&](const fs::path& tmp) {
      if (!write_png(img, tmp)) throw RunError("output/picture: cannot write " + file.string());
    });
    // The latest picture under one fixed name, a copy of the one just written.
    const fs::path latest = dir_ / (prefix_ + ".png");
    output::write_atomically(latest, "output/picture", [&](const fs::path& tmp) {
      std::error_code ec;
      fs::copy_file(file, tmp, fs::copy_options::overwrite_existing, ec);
      if (ec) throw RunError("output/picture: cannot write " + latest.string() + ": " + ec.message());
    });
    ++written_;
    last_time_ = sim.time;
  }

  static bool write_png(const Image& img, const fs::path& file) {
    vtkNew<vtkImageData> data;
    data->SetDimensions(img.width, img.height, 1);
    data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    auto* out = static_cast<unsigned char*>(data->GetScalarPointer());
    // VTK's rows run bottom to top.
    for (int y = 0; y < img.height; ++y)
      std::memcpy(out + static_cast<std::size_t>(img.height - 1 - y) * img.width * 3,
                  img.pixels.data() + static_cast<std::size_t>(y) * img.width, static_cast<std::size_t>(img.width) * 3);
    vtkNew<vtkPNGWriter> writer;
    writer->SetFileName(file.c_str());
    writer->SetInputData(data);
    writer->Write();
    return writer->GetErrorCode() == 0 && fs::exists(file);
  }

  output::OutputSchedule schedule_;
  std::string field_, range_text_;
  int width_;
  bool outline_refined_;
  BlockErrors errors_;
  std::string prefix_;

  FieldReader<Vector> position_;
  FieldReader<Scalar> mass_, h_, density_;
  Source source_ = Source::component;
  FieldComponent component_;
  std::optional<Dimension> dimension_;  // none: the field states no unit, any range unit goes
  bool fixed_range_ = false;
  std::array<double, 2> range_{0, 1};
  ShownUnit shown_, time_unit_;

  fs::path dir_;
  double last_time_ = 0.0;
  int written_ = 0;
};

static_assert(sizeof(Rgb) == 3, "pixels are copied to VTK as packed RGB");

}  // namespace

void register_picture(Registrar& r) {
  Schema s("output", "picture",
           "PNG pictures of a 2D run, drawn without a display: each particle a square of its own area (m / rho), "
           "coloured by one field (viridis), refined particles outlined, with a colour bar, the field and the time. "
           "Writes PREFIX-NNNN.png per output time and PREFIX.png, a copy of the latest (PREFIX: file_prefix, by "
           "default the block name).");
  s.string("field",
           "what the colours show: a scalar particle field (von_mises, pressure, plastic_strain, density, mass, h, "
           "...), a component (velocity_y, stress_xy), a vector field by its magnitude (velocity), or level, group, "
           "id, origin")
      .optional("von_mises");
  s.string("range",
           "the values at the two ends of the colour bar, with a unit of the field's, e.g. '0 400 MPa'; values "
           "outside take the end colours; the numbers are shown in this unit (default: each picture's own min to "
           "max, stresses in MPa, lengths in mm, other fields in SI)")
      .optional();
  s.real("interval", dim::time, "simulated time between pictures; 0 draws every step (the last state is always drawn)")
      .optional("0")
      .at_least(0);
  s.integer("width", "picture width in pixels; the height follows the particles' bounding box (at most twice the "
                     "width, a taller body is drawn narrower)")
      .optional("1200")
      .at_least(200)
      .at_most(4000);
  s.boolean("outline_refined", "draw particles made by refinement (level > 0) with a dark rim, so the refined region "
                               "shows")
      .optional("true");
  s.string("file_prefix", "file name prefix (default: the block name)").optional();
  r.add<PictureOutput>(std::move(s));
}

}  // namespace adaptsph
