#include "graph/error.hpp"

namespace grotto::graph {

std::string Error::to_string() const {
  std::string out;
  if (!node.empty()) out += "node \"" + node + "\"";
  if (!port.empty()) out += (out.empty() ? "" : ", ") + std::string("port \"") + port + "\"";
  if (!param.empty()) out += (out.empty() ? "" : ", ") + std::string("param \"") + param + "\"";
  if (!out.empty()) out += ": ";
  return out + message;
}

Error node_error(std::string node, std::string message) {
  return Error{std::move(node), "", "", std::move(message)};
}
Error param_error(std::string node, std::string param, std::string message) {
  return Error{std::move(node), "", std::move(param), std::move(message)};
}
Error port_error(std::string node, std::string port, std::string message) {
  return Error{std::move(node), std::move(port), "", std::move(message)};
}

}  // namespace grotto::graph
