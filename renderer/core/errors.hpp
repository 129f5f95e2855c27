#pragma once
// Errors caused by the user's input (files, configs, command line). main() prints what() as one
// line and exits non-zero; every message names the file and line or the config key.
#include <stdexcept>
#include <string>

namespace oqbench {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace oqbench
