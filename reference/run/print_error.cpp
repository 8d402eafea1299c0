#include <iostream>

#include "reference/run/exit_codes.hpp"

namespace revmesh {
void print_error(const std::string& message) {
  // One line: the message's own newlines (multi-line reports) are kept after the first.
  std::cerr << "revmesh: error: " << message
            << (message.empty() || message.back() != '\n' ? "\n" : "");
}
}  // namespace revmesh
