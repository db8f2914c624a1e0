// What a program's main does with an exception nothing inside it handled: one line on stderr
// and a failing exit code, rather than std::terminate.
#pragma once

#include <exception>

namespace msk::cli {

/// Prints "<program>: <what()>" to stderr and returns `exit_code`; the body of a main's
/// outermost handler:
///
///     int main(int argc, char** argv) try {
///       ...
///     } catch (const std::exception& e) {
///       return msk::cli::report_failure("msk-fibres", e);
///     }
int report_failure(const char* program, const std::exception& e, int exit_code = 1) noexcept;

}  // namespace msk::cli
