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

// Throws Error "PATH: not found" or "PATH: is a folder / a FIFO, device or socket, not a FILE_KIND"
// unless `path` names a regular file (after symlinks): reading a FIFO would block, a device
// never end.
void require_regular_file(const std::string& path, const std::string& file_kind);

// `text` for a message: whole when short, else its first 40 characters and its length, so that
// a 200 MB field is not echoed whole.
std::string quote_for_message(const std::string& text);

}  // namespace atmolut
