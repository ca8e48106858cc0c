#pragma once
/// @file
/// Which BLAS and LAPACK this process runs with.
///
/// IPOPT (through MUMPS) and CSDP call the system's libblas.so.3 and
/// liblapack.so.3, which Debian resolves at load time: the alternative the
/// system selects (reference BLAS, OpenBLAS, BLIS, MKL) or whatever comes
/// first on LD_LIBRARY_PATH. Different libraries round differently, and the
/// plans move with them in the last digits (docs/performance.md, "BLAS and
/// rounding"), so `uavsec --version` and the provenance files of each
/// run (compare.json, summary.json, Monte Carlo's run-info.json) say which
/// ones produced it.

#include <string>

#include <nlohmann/json_fwd.hpp>

namespace uavsec {

/// The files the dynamic loader mapped for BLAS and LAPACK, symbolic links
/// resolved (e.g. /usr/lib/x86_64-linux-gnu/openblas-pthread/libblas.so.3);
/// empty when the library is not loaded.
struct LinearAlgebraLibraries {
  std::string blas;
  std::string lapack;
};

/// Scans the objects loaded into this process (dl_iterate_phdr) for the
/// first whose file name starts with libblas.so / liblapack.so.
LinearAlgebraLibraries LoadedLinearAlgebraLibraries();

/// {"blas": path, "lapack": path} of LoadedLinearAlgebraLibraries(), for
/// the provenance block of result files (null for a library not loaded).
nlohmann::json LinearAlgebraJson();

}  // namespace uavsec
