// belay::run — what a result needs to be reproduced beyond its config and plugins: belay's
// version, the compiler it was built with, the host, and the BLAS / LAPACK libraries actually
// loaded into this process (Debian's alternatives decide which file libblas.so.3 is, and MUMPS's
// pivoting, hence the iterates, depend on it). result.json's "environment" block.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace belay::run {

// The resolved paths (symbolic links followed) of the shared objects loaded now whose file name
// names a BLAS or LAPACK (libblas, libopenblas, liblapack, libmkl, libblis, libatlas), sorted.
// Empty when none is loaded (e.g. no solver plugin was used).
std::vector<std::string> loaded_blas();

// {"belay_version", "compiler", "build_type", "system", "blas": [...]}.
nlohmann::json environment_json();

}  // namespace belay::run
