#include "graph/param.hpp"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

namespace grotto::graph {
namespace {

using nlohmann::json;

// Whole numbers print without an exponent (1e8 reads as 100000000), others shortest round-trip.
std::string number_text(double v) {
  if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15)
    return std::to_string(static_cast<long long>(v));
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::string("?");
}

std::optional<std::string> check_number(double v, double min, double max, const char* what) {
  if (!std::isfinite(v)) return std::string(what) + " must be a finite number";
  if (v < min) return number_text(v) + " is below min " + number_text(min);
  if (v > max) return number_text(v) + " is above max " + number_text(max);
  return std::nullopt;
}

std::optional<std::string> check_vec3(const Vec3& v, double min, double max) {
  const double c[3] = {v.x, v.y, v.z};
  const char* axis[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    if (auto e = check_number(c[i], min, max, "each component")) return std::string(axis[i]) + " " + *e;
  }
  return std::nullopt;
}

std::optional<std::string> check_cell(const ColumnDecl& col, const Cell& cell) {
  if (std::holds_alternative<std::monostate>(cell)) {
    if (col.is_optional) return std::nullopt;
    return "column \"" + col.name + "\" is required";
  }
  if (col.type == ParamType::kFloat) {
    if (!std::holds_alternative<double>(cell)) return "column \"" + col.name + "\" expects a number";
    if (auto e = check_number(std::get<double>(cell), col.min, col.max, "value"))
      return "column \"" + col.name + "\": " + *e;
    return std::nullopt;
  }
  if (!std::holds_alternative<Vec3>(cell)) return "column \"" + col.name + "\" expects [x, y, z]";
  if (auto e = check_vec3(std::get<Vec3>(cell), col.min, col.max))
    return "column \"" + col.name + "\": " + *e;
  return std::nullopt;
}

// Parses a JSON number; `json` must hold a number. Huge literals parse to inf and are caught by
// the finiteness checks.
Expected<double> json_number(const json& j, const char* what) {
  if (!j.is_number()) return Error{"", "", "", std::string("expects ") + what + ", got " + j.type_name()};
  return j.get<double>();
}

Expected<Vec3> json_vec3(const json& j) {
  if (!j.is_array() || j.size() != 3)
    return Error{"", "", "", "expects [x, y, z], an array of 3 numbers"};
  double c[3];
  for (int i = 0; i < 3; ++i) {
    if (!j[i].is_number()) return Error{"", "", "", "expects [x, y, z], an array of 3 numbers"};
    c[i] = j[i].get<double>();
  }
  return Vec3{c[0], c[1], c[2]};
}

json vec3_json(const Vec3& v) { return json::array({v.x, v.y, v.z}); }

Expected<Cell> cell_from_json(const ColumnDecl& col, const json& j) {
  if (col.type == ParamType::kFloat) {
    auto v = json_number(j, "a number");
    if (!v) return v.error();
    return Cell{v.value()};
  }
  auto v = json_vec3(j);
  if (!v) return v.error();
  return Cell{v.value()};
}

Error plain(std::string message) { return Error{"", "", "", std::move(message)}; }

}  // namespace

int ParamDecl::column_index(std::string_view column) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i].name == column) return static_cast<int>(i);
  return -1;
}

ParamDecl ParamDecl::with_soft_range(double lo, double hi) && {
  soft_min = lo;
  soft_max = hi;
  return std::move(*this);
}

ParamDecl bool_param(std::string name, bool default_value, std::string doc) {
  ParamDecl d;
  d.name = std::move(name);
  d.type = ParamType::kBool;
  d.default_value = default_value;
  d.doc = std::move(doc);
  return d;
}

ParamDecl int_param(std::string name, std::int64_t default_value, std::int64_t min,
                    std::int64_t max, std::string unit, std::string doc) {
  ParamDecl d;
  d.name = std::move(name);
  d.type = ParamType::kInt;
  d.default_value = default_value;
  d.min = static_cast<double>(min);
  d.max = static_cast<double>(max);
  d.unit = std::move(unit);
  d.doc = std::move(doc);
  return d;
}

ParamDecl float_param(std::string name, double default_value, double min, double max,
                      std::string unit, std::string doc) {
  ParamDecl d;
  d.name = std::move(name);
  d.type = ParamType::kFloat;
  d.default_value = default_value;
  d.min = min;
  d.max = max;
  d.unit = std::move(unit);
  d.doc = std::move(doc);
  return d;
}

ParamDecl vec3_param(std::string name, Vec3 default_value, double min, double max,
                     std::string unit, std::string doc) {
  ParamDecl d = float_param(std::move(name), 0, min, max, std::move(unit), std::move(doc));
  d.type = ParamType::kVec3;
  d.default_value = default_value;
  return d;
}

ParamDecl range_param(std::string name, Range default_value, double min, double max,
                      std::string unit, std::string doc) {
  ParamDecl d = float_param(std::move(name), 0, min, max, std::move(unit), std::move(doc));
  d.type = ParamType::kRange;
  d.default_value = default_value;
  return d;
}

ParamDecl enum_param(std::string name, std::string default_value,
                     std::vector<std::string> choices, std::string doc) {
  ParamDecl d;
  d.name = std::move(name);
  d.type = ParamType::kEnum;
  d.default_value = std::move(default_value);
  d.choices = std::move(choices);
  d.doc = std::move(doc);
  return d;
}

ParamDecl string_param(std::string name, std::string default_value, std::size_t max_length,
                       std::string doc) {
  ParamDecl d;
  d.name = std::move(name);
  d.type = ParamType::kString;
  d.default_value = std::move(default_value);
  d.min = 0;
  d.max = static_cast<double>(max_length);
  d.doc = std::move(doc);
  return d;
}

ParamDecl table_param(std::string name, std::vector<ColumnDecl> columns, Table default_value,
                      std::size_t min_rows, std::size_t max_rows, std::string doc) {
  ParamDecl d;
  d.name = std::move(name);
  d.type = ParamType::kTable;
  d.columns = std::move(columns);
  d.default_value = std::move(default_value);
  d.min = static_cast<double>(min_rows);
  d.max = static_cast<double>(max_rows);
  d.doc = std::move(doc);
  return d;
}

const char* param_type_name(ParamType type) {
  switch (type) {
    case ParamType::kBool: return "bool";
    case ParamType::kInt: return "int";
    case ParamType::kFloat: return "float";
    case ParamType::kVec3: return "vec3";
    case ParamType::kRange: return "range";
    case ParamType::kEnum: return "enum";
    case ParamType::kString: return "string";
    case ParamType::kTable: return "table";
  }
  return "?";
}

std::optional<std::string> check_param_value(const ParamDecl& decl, const ParamValue& value) {
  switch (decl.type) {
    case ParamType::kBool:
      if (!std::holds_alternative<bool>(value)) return "expects true or false";
      return std::nullopt;
    case ParamType::kInt:
      if (!std::holds_alternative<std::int64_t>(value)) return "expects a whole number";
      return check_number(static_cast<double>(std::get<std::int64_t>(value)), decl.min, decl.max,
                          "value");
    case ParamType::kFloat:
      if (!std::holds_alternative<double>(value)) return "expects a number";
      return check_number(std::get<double>(value), decl.min, decl.max, "value");
    case ParamType::kVec3:
      if (!std::holds_alternative<Vec3>(value)) return "expects [x, y, z]";
      return check_vec3(std::get<Vec3>(value), decl.min, decl.max);
    case ParamType::kRange: {
      if (!std::holds_alternative<Range>(value)) return "expects [min, max]";
      const Range& r = std::get<Range>(value);
      if (auto e = check_number(r.min, decl.min, decl.max, "min")) return "min " + *e;
      if (auto e = check_number(r.max, decl.min, decl.max, "max")) return "max " + *e;
      if (r.min > r.max)
        return "min " + number_text(r.min) + " is greater than max " + number_text(r.max);
      return std::nullopt;
    }
    case ParamType::kEnum: {
      if (!std::holds_alternative<std::string>(value)) return "expects one of its choices";
      const auto& s = std::get<std::string>(value);
      for (const auto& c : decl.choices)
        if (c == s) return std::nullopt;
      std::string list;
      for (const auto& c : decl.choices) list += (list.empty() ? "" : ", ") + c;
      return "\"" + s.substr(0, 64) + "\" is not one of: " + list;
    }
    case ParamType::kString:
      if (!std::holds_alternative<std::string>(value)) return "expects a string";
      if (static_cast<double>(std::get<std::string>(value).size()) > decl.max)
        return "is longer than " + number_text(decl.max) + " bytes";
      return std::nullopt;
    case ParamType::kTable: {
      if (!std::holds_alternative<Table>(value)) return "expects a list of rows";
      const Table& t = std::get<Table>(value);
      const double n = static_cast<double>(t.rows.size());
      if (n < decl.min)
        return "has " + std::to_string(t.rows.size()) + " rows; at least " +
               number_text(decl.min) + " are needed";
      if (n > decl.max)
        return "has " + std::to_string(t.rows.size()) + " rows; at most " +
               number_text(decl.max) + " are allowed";
      for (std::size_t r = 0; r < t.rows.size(); ++r) {
        if (t.rows[r].size() != decl.columns.size()) return "row " + std::to_string(r) + " is malformed";
        for (std::size_t c = 0; c < decl.columns.size(); ++c)
          if (auto e = check_cell(decl.columns[c], t.rows[r][c]))
            return "row " + std::to_string(r) + ", " + *e;
      }
      return std::nullopt;
    }
  }
  return "has an unknown type";
}

json param_to_json(const ParamDecl& decl, const ParamValue& value) {
  switch (decl.type) {
    case ParamType::kBool: return std::get<bool>(value);
    case ParamType::kInt: return std::get<std::int64_t>(value);
    case ParamType::kFloat: return std::get<double>(value);
    case ParamType::kVec3: return vec3_json(std::get<Vec3>(value));
    case ParamType::kRange: {
      const Range& r = std::get<Range>(value);
      return json::array({r.min, r.max});
    }
    case ParamType::kEnum:
    case ParamType::kString: return std::get<std::string>(value);
    case ParamType::kTable: {
      json rows = json::array();
      for (const auto& row : std::get<Table>(value).rows) {
        json obj = json::object();
        for (std::size_t c = 0; c < decl.columns.size() && c < row.size(); ++c) {
          const Cell& cell = row[c];
          if (std::holds_alternative<double>(cell)) obj[decl.columns[c].name] = std::get<double>(cell);
          if (std::holds_alternative<Vec3>(cell))
            obj[decl.columns[c].name] = vec3_json(std::get<Vec3>(cell));
        }
        rows.push_back(std::move(obj));
      }
      return rows;
    }
  }
  return nullptr;
}

Expected<ParamValue> param_from_json(const ParamDecl& decl, const json& j) {
  ParamValue value;
  switch (decl.type) {
    case ParamType::kBool:
      if (!j.is_boolean()) return plain(std::string("expects true or false, got ") + j.type_name());
      value = j.get<bool>();
      break;
    case ParamType::kInt: {
      if (j.is_number_integer()) {
        // Values beyond int64 arrive as unsigned or are rejected by the range check below.
        if (j.is_number_unsigned() && j.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX))
          return plain("is far above max " + number_text(decl.max));
        value = j.get<std::int64_t>();
      } else if (j.is_number_float()) {
        const double d = j.get<double>();
        if (!std::isfinite(d) || d != std::floor(d)) return plain("expects a whole number");
        if (std::fabs(d) > 9.0e15) return plain(number_text(d) + " is out of range");
        value = static_cast<std::int64_t>(d);
      } else {
        return plain(std::string("expects a whole number, got ") + j.type_name());
      }
      break;
    }
    case ParamType::kFloat: {
      auto v = json_number(j, "a number");
      if (!v) return v.error();
      value = v.value();
      break;
    }
    case ParamType::kVec3: {
      auto v = json_vec3(j);
      if (!v) return v.error();
      value = v.value();
      break;
    }
    case ParamType::kRange: {
      if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number())
        return plain("expects [min, max], an array of 2 numbers");
      value = Range{j[0].get<double>(), j[1].get<double>()};
      break;
    }
    case ParamType::kEnum:
    case ParamType::kString:
      if (!j.is_string()) return plain(std::string("expects a string, got ") + j.type_name());
      value = j.get<std::string>();
      break;
    case ParamType::kTable: {
      if (!j.is_array()) return plain(std::string("expects a list of rows, got ") + j.type_name());
      if (static_cast<double>(j.size()) > decl.max)
        return plain("has " + std::to_string(j.size()) + " rows; at most " + number_text(decl.max) +
                     " are allowed");
      Table t;
      t.rows.reserve(j.size());
      for (std::size_t r = 0; r < j.size(); ++r) {
        const json& row = j[r];
        if (!row.is_object()) return plain("row " + std::to_string(r) + " must be an object");
        for (auto it = row.begin(); it != row.end(); ++it)
          if (decl.column_index(it.key()) < 0)
            return plain("row " + std::to_string(r) + " has unknown column \"" +
                         it.key().substr(0, 64) + "\"");
        std::vector<Cell> cells(decl.columns.size());
        for (std::size_t c = 0; c < decl.columns.size(); ++c) {
          const ColumnDecl& col = decl.columns[c];
          auto it = row.find(col.name);
          if (it == row.end() || it->is_null()) {
            cells[c] = col.is_optional ? Cell{} : col.default_value;
            continue;
          }
          auto cell = cell_from_json(col, *it);
          if (!cell)
            return plain("row " + std::to_string(r) + ", column \"" + col.name + "\" " +
                         cell.error().message);
          cells[c] = cell.value();
        }
        t.rows.push_back(std::move(cells));
      }
      value = std::move(t);
      break;
    }
  }
  if (auto e = check_param_value(decl, value)) return plain(*e);
  return value;
}

Expected<ParamValue> param_from_text(const ParamDecl& decl, const std::string& text) {
  if (decl.type == ParamType::kEnum || decl.type == ParamType::kString) {
    json j;
    try {
      j = json::parse(text, nullptr, false);
    } catch (const json::exception&) {
    }
    return param_from_json(decl, j.is_string() ? j : json(text));
  }
  std::string source = text;
  if ((decl.type == ParamType::kVec3 || decl.type == ParamType::kRange) && !text.empty() &&
      text.front() != '[')
    source = "[" + text + "]";
  json j;
  try {
    j = json::parse(source, nullptr, false);
  } catch (const json::exception&) {  // number overflow throws even without exceptions enabled
    j = json(json::value_t::discarded);
  }
  if (j.is_discarded()) return plain("\"" + text.substr(0, 64) + "\" is not a valid " +
                                     param_type_name(decl.type) + " value");
  return param_from_json(decl, j);
}

std::string param_to_text(const ParamDecl& decl, const ParamValue& value) {
  if (decl.type == ParamType::kTable)
    return std::to_string(std::get<Table>(value).rows.size()) + " rows";
  return param_to_json(decl, value).dump();
}

}  // namespace grotto::graph
