#include "graph/format.hpp"

#include <cmath>
#include <cstdio>

namespace grotto::graph {

std::string format_number(double value) {
  if (!std::isfinite(value)) return std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
  if (value == 0) return "0";
  const double magnitude = std::abs(value);
  char text[64];
  if (magnitude < 1e18 && (magnitude >= 1e4 || value == std::round(value))) {
    std::snprintf(text, sizeof text, "%.0f", value);
    return text;
  }
  if (magnitude < 1e-4 || magnitude >= 1e15) {
    std::snprintf(text, sizeof text, "%.6g", value);
    return text;
  }
  const int digits = magnitude >= 1 ? static_cast<int>(std::floor(std::log10(magnitude))) + 1 : 0;
  const int decimals = digits >= 6 ? 0 : 6 - digits;
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  std::string out = text;
  if (out.find('.') != std::string::npos) {
    while (out.back() == '0') out.pop_back();
    if (out.back() == '.') out.pop_back();
  }
  if (out == "-0") out = "0";
  return out;
}

}  // namespace grotto::graph
