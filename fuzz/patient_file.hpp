#pragma once
// The patient-landmark readers take a path: fuzz inputs go through one scratch file per
// process (in /dev/shm when there is one, so no disk I/O).
#include <unistd.h>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

inline std::filesystem::path fuzz_scratch_file(const uint8_t* data, size_t size, const char* extension) {
  const std::filesystem::path dir =
      std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
  const auto path = dir / ("msk-fuzz-" + std::to_string(::getpid()) + extension);
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}
