#include <filesystem>

#include "atmolut/error.h"

namespace atmolut {

void require_regular_file(const std::string& path, const std::string& file_kind) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw Error(path + ": file not found");
  if (fs::is_directory(st)) throw Error(path + ": is a folder, not " + file_kind);
  if (!fs::is_regular_file(st)) throw Error(path + ": is a FIFO, device or socket, not " + file_kind);
}

std::string quote_for_message(const std::string& text) {
  constexpr size_t kShown = 40;
  std::string quoted(1, '"');
  quoted.append(text, 0, kShown);
  if (text.size() <= kShown) return quoted.append(1, '"');
  return quoted.append("...\" (").append(std::to_string(text.size())).append(" bytes)");
}

}  // namespace atmolut
