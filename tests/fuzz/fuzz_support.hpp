// Shared by the fuzz harnesses (tests/fuzz/README.md): the input as a file, because every reader
// of user input takes a path, and the rule that decides what is a finding.
//
// A harness calls one reader on the bytes. The reader's documented error types (InputError,
// ModelError, ...) are the expected answer to bad input, and their message must name the file
// (RequireNamesFile); any other exception escapes the harness and aborts (a finding), as do an
// error that does not name its file, crashes, hangs (-timeout) and sanitizer reports.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

namespace costate_fuzz {

// The bytes written to a per-process file with the given suffix (".yaml", ".csv", ...), reused
// between inputs.
inline std::string WriteInput(const uint8_t* data, size_t size, const std::string& suffix) {
  const std::string path = "/tmp/costate-fuzz-" + std::to_string(::getpid()) + suffix;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// Aborts (a finding) when the message of a reader's error does not contain the name of the file
// it read: every error about user input says where it is.
inline void RequireNamesFile(const std::exception& error, const std::string& file) {
  if (std::string(error.what()).find(file) == std::string::npos) {
    std::fprintf(stderr, "error message without the file name '%s': %s\n", file.c_str(), error.what());
    std::abort();
  }
}

}  // namespace costate_fuzz
