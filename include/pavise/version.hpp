#pragma once
//! @file version.hpp
//! The one place the library version is written; CMake reads it from here.

#define PAVISE_VERSION_MAJOR 0
#define PAVISE_VERSION_MINOR 1
#define PAVISE_VERSION_PATCH 0
#define PAVISE_VERSION_STRING "0.1.0"

namespace pavise {
//! The library version as a string, e.g. "0.1.0".
inline constexpr const char* kVersion = PAVISE_VERSION_STRING;
}  // namespace pavise
