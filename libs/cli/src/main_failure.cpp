#include <cli/main_failure.hpp>

#include <cstdio>

namespace msk::cli {

int report_failure(const char* program, const std::exception& e, int exit_code) noexcept {
  std::fprintf(stderr, "%s: %s\n", program, e.what());
  return exit_code;
}

}  // namespace msk::cli
