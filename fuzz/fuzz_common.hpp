#pragma once
// Shared helpers of the fuzz targets (fuzz/, issue 8). Header-only on purpose:
// each target is one translation unit plus the ctamp libraries it exercises.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace ctamp::fuzz {

/// Prints an expected error when CTAMP_FUZZ_VERBOSE is set (to see why a
/// reproduced input is refused); silent while fuzzing.
inline void note(const std::exception& e) {
  static const bool verbose = std::getenv("CTAMP_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "expected error: %s\n", e.what());
}

inline std::string as_string(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace ctamp::fuzz
