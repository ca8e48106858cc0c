#include "sim/io/output_error.hpp"

#include <cerrno>
#include <cstring>

#include "sim/io/input_error.hpp"

namespace uavsec {

bool IsPathMistake(int err) {
  return err == ENOENT || err == ENOTDIR || err == EISDIR || err == ENAMETOOLONG || err == ELOOP;
}

void ThrowCannotWrite(const std::string& path, const std::string& operation, int err, const std::string& noun) {
  const std::string message = "cannot write " + noun + "'" + path + "': " + operation + ": " + std::strerror(err);
  if (IsPathMistake(err)) throw InputError(message);
  throw OutputError(message);
}

}  // namespace uavsec
