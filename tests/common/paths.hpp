// Where the repository is, for tests that read graphs/ or the corpus.
#pragma once

#include <cstdlib>
#include <string>

namespace grotto::tests {

// $GROTTO_SOURCE_DIR (set by CTest), else the source folder compiled into the test binary.
inline std::string source_dir() {
  const char* dir = std::getenv("GROTTO_SOURCE_DIR");
  return dir ? dir : GROTTO_SOURCE_DIR_DEFAULT;
}

}  // namespace grotto::tests
