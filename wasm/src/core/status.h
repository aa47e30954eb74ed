// Errors are values: every fallible core function returns a Status (or fills one) instead of
// throwing, because the WASM build has no exceptions and a throw would abort the module.
#pragma once
#include <string>
#include <utility>

namespace rigless {

struct Status {
  bool ok = true;
  std::string message;  // what failed, naming the input and, for files, where in the file

  static Status success() { return {}; }
  static Status error(std::string msg) { return {false, std::move(msg)}; }
  explicit operator bool() const { return ok; }
};

}  // namespace rigless
