#pragma once
// The message of the InputError that `f` throws ("" when it throws none), for tests that check
// what an error names.
#include <functional>
#include <string>

#include "core/error.hpp"

namespace sandflow::test {

inline std::string input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace sandflow::test
