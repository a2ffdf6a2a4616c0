// The value every kernel returns: its output, or an error code and a sentence (STYLE.md §3).
#pragma once

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace grotto::kernels {

enum class KernelErrc {
  kInvalidInput,  // the caller's params or input break the kernel's stated preconditions
  kTooLarge,      // the output would exceed a resource bound; refused before allocating
  kFailed,        // the algorithm could not produce a valid output for valid input
};

struct KernelError {
  KernelErrc code = KernelErrc::kFailed;
  std::string field;    // the params field or input at fault ("subdivisions", "points[3]"), or ""
  std::string message;  // one sentence for a level designer: what is wrong and what to change
};

template <class T>
class KernelResult {
 public:
  KernelResult(T value) : state_(std::move(value)) {}                // NOLINT: implicit on purpose
  KernelResult(KernelError error) : state_(std::move(error)) {}      // NOLINT: implicit on purpose

  bool ok() const { return std::holds_alternative<T>(state_); }
  const T& value() const& {
    assert(ok() && "KernelResult::value() called on an error");
    return std::get<T>(state_);
  }
  T&& value() && {
    assert(ok() && "KernelResult::value() called on an error");
    return std::get<T>(std::move(state_));
  }
  const KernelError& error() const {
    assert(!ok() && "KernelResult::error() called on a value");
    return std::get<KernelError>(state_);
  }

 private:
  std::variant<T, KernelError> state_;
};

inline KernelError invalid_input(std::string field, std::string message) {
  return KernelError{KernelErrc::kInvalidInput, std::move(field), std::move(message)};
}
inline KernelError too_large(std::string field, std::string message) {
  return KernelError{KernelErrc::kTooLarge, std::move(field), std::move(message)};
}

}  // namespace grotto::kernels
