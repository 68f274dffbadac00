#include "commands.hpp"

namespace pavise_cli {
std::vector<Registrar>& registry() {
  static std::vector<Registrar> r;
  return r;
}
int& exit_code_ref() {
  static int code = 0;
  return code;
}
}  // namespace pavise_cli
