// Numbers in messages and summaries, written as people write them: "300", "0.004", "22030",
// "4294967295", "1234.57" (six significant digits, no trailing zeros, no exponent between 1e-4
// and 1e15).
#pragma once

#include <string>

namespace grotto::graph {

std::string format_number(double value);

}  // namespace grotto::graph
