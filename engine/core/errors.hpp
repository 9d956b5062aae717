// Error types shared by the whole engine.
//
// InputError means "the user's input is wrong" (a file, a variable, a flag, the data itself).
// The command-line tool prints its message as one line and exits with status 2; anything else
// that escapes is a defect of ours and exits with status 1.
#pragma once

#include <stdexcept>
#include <string>

namespace nlos {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace nlos
