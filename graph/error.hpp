// Errors about a graph, a node, a port or a parameter, and the Expected<T> that carries them.
// graph/ may throw internally, but every public function returns these instead.
#pragma once

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace grotto::graph {

struct Error {
  std::string node;     // node id at fault, or "" for the whole graph / file
  std::string port;     // port name at fault, or ""
  std::string param;    // parameter name at fault, or ""
  std::string message;  // one sentence for a level designer: what is wrong and what to change
  bool is_bad_input = true;  // false for an evaluation failure on valid input (CLI exit 1)

  // `node "sweep", param "inner_radius": 300 must be less than outer_radius (250)`
  std::string to_string() const;
};

Error node_error(std::string node, std::string message);
Error param_error(std::string node, std::string param, std::string message);
Error port_error(std::string node, std::string port, std::string message);

template <class T>
class Expected {
 public:
  Expected(T value) : state_(std::move(value)) {}      // NOLINT: implicit on purpose
  Expected(Error error) : state_(std::move(error)) {}  // NOLINT: implicit on purpose

  bool ok() const { return std::holds_alternative<T>(state_); }
  explicit operator bool() const { return ok(); }
  T& value() & {
    assert(ok() && "Expected::value() on an error");
    return std::get<T>(state_);
  }
  const T& value() const& {
    assert(ok() && "Expected::value() on an error");
    return std::get<T>(state_);
  }
  T&& value() && {
    assert(ok() && "Expected::value() on an error");
    return std::get<T>(std::move(state_));
  }
  const Error& error() const {
    assert(!ok() && "Expected::error() on a value");
    return std::get<Error>(state_);
  }

 private:
  std::variant<T, Error> state_;
};

struct Ok {};
using Status = Expected<Ok>;
inline Status ok_status() { return Ok{}; }

}  // namespace grotto::graph
