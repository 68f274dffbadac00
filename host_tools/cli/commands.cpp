#include "commands.hpp"

#include <filesystem>
#include <stdexcept>

namespace pavise_cli {
std::vector<Registrar>& registry() {
  static std::vector<Registrar> r;
  return r;
}
int& exit_code_ref() {
  static int code = 0;
  return code;
}

void require_directory(const std::string& dir, const char* what) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw std::runtime_error(std::string(what) + " " + dir + ": no such directory");
  }
}

void require_output_folder(const std::string& path, const char* what) {
  if (path.empty()) return;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
    throw std::runtime_error(std::string(what) + " " + path + ": the folder " + parent.string() + " does not exist");
  }
}
}  // namespace pavise_cli
