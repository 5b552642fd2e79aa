#include "results/report/colours.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace stancesweep::results::report {

namespace {

// HSL (CSS Color 3, section 4.2.4) to 8-bit RGB: written out so standalone SVG
// files carry plain hex colours every viewer reads.
std::string hsl_to_hex(double hue_deg, double saturation, double lightness) {
  double chroma = (1.0 - std::abs(2.0 * lightness - 1.0)) * saturation;
  double sector = std::fmod(hue_deg, 360.0) / 60.0;
  double second = chroma * (1.0 - std::abs(std::fmod(sector, 2.0) - 1.0));
  const std::array<std::array<double, 3>, 6> by_sector{
      {{chroma, second, 0}, {second, chroma, 0}, {0, chroma, second}, {0, second, chroma}, {second, 0, chroma}, {chroma, 0, second}}};
  const std::array<double, 3>& rgb = by_sector[static_cast<std::size_t>(std::clamp(static_cast<int>(sector), 0, 5))];
  double offset = lightness - chroma / 2.0;
  auto byte = [&](double c) { return static_cast<int>(std::lround(std::clamp(c + offset, 0.0, 1.0) * 255.0)); };
  return fmt::format("#{:02x}{:02x}{:02x}", byte(rgb[0]), byte(rgb[1]), byte(rgb[2]));
}

}  // namespace

std::string shade(double hue_deg, double darkness) {
  constexpr double kPalest = 0.78, kDarkest = 0.18;
  return hsl_to_hex(hue_deg, 0.80, kPalest - (kPalest - kDarkest) * std::clamp(darkness, 0.0, 1.0));
}

double muscle_model_hue(const std::string& muscle_model) {
  if (muscle_model == "hill") return 212.0;
  if (muscle_model == "srs") return 14.0;
  if (muscle_model == "hill-srs") return 280.0;
  return 135.0;
}

std::string muscle_model_colour(const std::string& muscle_model) {
  return shade(muscle_model_hue(muscle_model), 0.6);
}

std::string categorical_colour(std::size_t index) {
  static const std::array<const char*, 10> colours{"#1f5fa8", "#d9541a", "#2a9141", "#b8860b", "#7b3fa0",
                                                   "#c2185b", "#00838f", "#6d4c41", "#546e7a", "#9e9d24"};
  return colours[index % colours.size()];
}

LineStyle categorical_style(std::size_t index) {
  static const std::array<LineStyle, 3> styles{LineStyle::Solid, LineStyle::Dashed, LineStyle::Dotted};
  return styles[(index / 10) % styles.size()];
}

std::string joint_colour(const std::string& joint) {
  if (joint == "hip") return "#2a9141";
  if (joint == "knee") return "#1f5fa8";
  return "#d9541a";
}

}  // namespace stancesweep::results::report
