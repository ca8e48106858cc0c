#include "sim/linked_libraries.hpp"

#include <link.h>

#include <filesystem>
#include <system_error>

#include <nlohmann/json.hpp>

namespace uavsec {
namespace {

bool StartsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

int Visit(struct dl_phdr_info* info, std::size_t /*size*/, void* data) {
  auto& libs = *static_cast<LinearAlgebraLibraries*>(data);
  if (info->dlpi_name == nullptr || info->dlpi_name[0] == '\0') return 0;  // the executable itself
  const std::filesystem::path loaded(info->dlpi_name);
  const std::string base = loaded.filename().string();
  std::string* slot = nullptr;
  if (StartsWith(base, "libblas.so")) slot = &libs.blas;
  if (StartsWith(base, "liblapack.so")) slot = &libs.lapack;
  if (slot == nullptr || !slot->empty()) return 0;
  // The loader names the path it opened (/lib/x86_64-linux-gnu/libblas.so.3
  // through the alternatives' links); the resolved file says which library it is.
  std::error_code ec;
  const std::filesystem::path real = std::filesystem::canonical(loaded, ec);
  *slot = ec ? loaded.string() : real.string();
  return 0;
}

}  // namespace

LinearAlgebraLibraries LoadedLinearAlgebraLibraries() {
  LinearAlgebraLibraries libs;
  dl_iterate_phdr(Visit, &libs);
  return libs;
}

nlohmann::json LinearAlgebraJson() {
  const LinearAlgebraLibraries libs = LoadedLinearAlgebraLibraries();
  auto path = [](const std::string& p) { return p.empty() ? nlohmann::json(nullptr) : nlohmann::json(p); };
  return {{"blas", path(libs.blas)}, {"lapack", path(libs.lapack)}};
}

}  // namespace uavsec
