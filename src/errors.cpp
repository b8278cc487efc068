#include <lpvbox/errors.hpp>

#include <string>

namespace lpvbox::detail {

void throw_internal_error(const char* condition, const char* file, int line) {
  throw InternalError(std::string("lpvbox internal error: ") + condition + " failed at " + file +
                      ":" + std::to_string(line) + " (please report this bug)");
}

}  // namespace lpvbox::detail
