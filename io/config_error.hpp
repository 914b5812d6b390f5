#pragma once
// Bad input: the message is complete ("file:line:column: what is wrong, what is allowed"); exit 2.

#include <stdexcept>
#include <string>

namespace screendem {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace screendem
