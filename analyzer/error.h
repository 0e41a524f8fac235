// Error types shared by every graspscore library.
#pragma once

#include <stdexcept>
#include <string>

namespace graspscore {

// Bad user input (file, field, value). The CLI maps it to exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Formats "<where>: <field>: <what>" the way every input error in graspscore reads.
std::string InputMessage(const std::string& where, const std::string& field,
                         const std::string& what);

// Throws InputError with InputMessage(where, field, what).
[[noreturn]] void ThrowInput(const std::string& where, const std::string& field,
                             const std::string& what);

}  // namespace graspscore
