// Node parameters: their declared types, defaults and ranges, and their values.
// Declarations are the single source of truth read by the loader, `--set`, `grotto nodes`, the
// inspector and tooltips (STYLE.md §4).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "graph/error.hpp"

namespace grotto::graph {

struct Vec3 {
  double x = 0, y = 0, z = 0;
  bool operator==(const Vec3&) const = default;
};

// A closed interval [min, max], e.g. a scale range.
struct Range {
  double min = 0, max = 0;
  bool operator==(const Range&) const = default;
};

enum class ParamType { kBool, kInt, kFloat, kVec3, kRange, kEnum, kString, kTable };

// One cell of a table row; std::monostate means "absent" (only in optional columns).
using Cell = std::variant<std::monostate, double, Vec3>;

// Rows of cells, one cell per declared column, in column order.
struct Table {
  std::vector<std::vector<Cell>> rows;
  bool operator==(const Table&) const = default;
};

// Enum values are stored as their string choice.
using ParamValue = std::variant<bool, std::int64_t, double, Vec3, Range, std::string, Table>;

constexpr double kNoLimit = std::numeric_limits<double>::infinity();

struct ColumnDecl {
  std::string name;           // snake_case, stable once shipped
  ParamType type = ParamType::kFloat;  // kFloat or kVec3
  bool is_optional = false;   // may be absent in a row (e.g. a tangent derived when missing)
  Cell default_value;         // used when a non-optional cell is missing in a file
  double min = -kNoLimit;     // bounds on the value (every component for kVec3)
  double max = kNoLimit;
  std::string unit;
  std::string doc;
  // The values designers use, for the editor's slider (see ParamDecl::soft_min).
  double soft_min = -kNoLimit;
  double soft_max = kNoLimit;
};

struct ParamDecl {
  std::string name;  // snake_case, stable once shipped
  ParamType type = ParamType::kFloat;
  ParamValue default_value;
  // kInt/kFloat/kVec3/kRange: bounds on the value(s). kTable: bounds on the row count.
  // kString: max is the maximum length in bytes.
  double min = -kNoLimit;
  double max = kNoLimit;
  std::vector<std::string> choices;  // kEnum only
  std::vector<ColumnDecl> columns;   // kTable only
  std::string unit;
  std::string doc;  // one line, for a level designer
  // kString only: a file path. In a graph file it is relative to that file, and it must stay
  // inside the top-level graph's folder or an asset root (graph/compose.hpp).
  bool is_file_path = false;
  // kInt/kFloat/kVec3/kRange: the soft range, the values designers use (e.g. a noise amplitude of
  // 0..200 cm of a hard 0..100000). The editor's slider and drag span it; a typed value may go
  // past it up to min/max. Only the editor reads it: it never checks or changes a value. Infinite
  // when not declared (the slider then spans min..max).
  double soft_min = -kNoLimit;
  double soft_max = kNoLimit;

  int column_index(std::string_view column) const;  // -1 when absent
  // The declaration with soft range [lo, hi], which must lie within [min, max]:
  // `float_param("amplitude", 1, 0, 1e5, "cm", "...").with_soft_range(0, 200)`.
  ParamDecl with_soft_range(double lo, double hi) &&;
};

ParamDecl bool_param(std::string name, bool default_value, std::string doc);
ParamDecl int_param(std::string name, std::int64_t default_value, std::int64_t min,
                    std::int64_t max, std::string unit, std::string doc);
ParamDecl float_param(std::string name, double default_value, double min, double max,
                      std::string unit, std::string doc);
ParamDecl vec3_param(std::string name, Vec3 default_value, double min, double max,
                     std::string unit, std::string doc);
ParamDecl range_param(std::string name, Range default_value, double min, double max,
                      std::string unit, std::string doc);
ParamDecl enum_param(std::string name, std::string default_value,
                     std::vector<std::string> choices, std::string doc);
ParamDecl string_param(std::string name, std::string default_value, std::size_t max_length,
                       std::string doc);
ParamDecl table_param(std::string name, std::vector<ColumnDecl> columns, Table default_value,
                      std::size_t min_rows, std::size_t max_rows, std::string doc);

const char* param_type_name(ParamType type);

// Checks a value against its declaration (type, finiteness, range, choices, row count).
// Returns a sentence without the node/param prefix, e.g. "-1 is below min 0".
std::optional<std::string> check_param_value(const ParamDecl& decl, const ParamValue& value);

// JSON conversion. Values are written in a canonical form (floats round-trip exactly).
nlohmann::json param_to_json(const ParamDecl& decl, const ParamValue& value);
// Parses and checks a value; the error message has no node/param prefix.
Expected<ParamValue> param_from_json(const ParamDecl& decl, const nlohmann::json& json);
// Parses a `--set` value: JSON, or for strings/enums the raw text, or "x,y,z" / "min,max".
Expected<ParamValue> param_from_text(const ParamDecl& decl, const std::string& text);
// A short human-readable rendering, for messages and `grotto nodes`.
std::string param_to_text(const ParamDecl& decl, const ParamValue& value);

}  // namespace grotto::graph
