// Numbers in messages, summaries and the editor, written as people write them: "300", "0.004",
// "22030", "4294967295", "1234.57" (whole numbers from 1e4 up, else six significant digits; no
// trailing zeros; no exponent between 1e-4 and 1e18).
#pragma once

#include <string>

namespace grotto::graph {

std::string format_number(double value);

}  // namespace grotto::graph
