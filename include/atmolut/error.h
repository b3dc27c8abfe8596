#pragma once
// The one exception type atmolut throws at its API boundary. Messages name the input at fault
// (a JSON field, a file, a CSV line) so that a caller can show them as they are.
#include <stdexcept>
#include <string>

namespace atmolut {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// Thrown by a bake whose progress callback returned false. Nothing the bake made is kept.
class Cancelled : public Error {
 public:
  Cancelled() : Error("bake cancelled by the progress callback") {}
};

}  // namespace atmolut
