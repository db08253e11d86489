#include "symbolic_util.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "costate/abi.h"
#include "costate/symbolic/generator.hpp"

// A sanitizer build (COSTATE_SANITIZE): CLN and GiNaC keep static tables for the life of the
// process, which LeakSanitizer would report at the exit of every program that links them. Every
// such program links this file (the model hash, the errors), so the suppression lives here.
#if defined(__SANITIZE_ADDRESS__)
#define COSTATE_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define COSTATE_ADDRESS_SANITIZER 1
#endif
#endif
#ifdef COSTATE_ADDRESS_SANITIZER
extern "C" const char* __lsan_default_suppressions() { return "leak:libcln.so\nleak:libginac.so\n"; }
// Without the table of used suppressions at exit, which would change every command's output.
extern "C" const char* __lsan_default_options() { return "print_suppressions=0"; }
#endif

namespace costate::symbolic {

namespace {
int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      int up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}
}  // namespace

std::string DidYouMean(const std::string& word, const std::vector<std::string>& candidates) {
  int best = 1 << 30;
  std::vector<std::string> nearest;
  for (const auto& c : candidates) {
    int d = EditDistance(word, c);
    if (d < best) {
      best = d;
      nearest = {c};
    } else if (d == best && std::find(nearest.begin(), nearest.end(), c) == nearest.end()) {
      nearest.push_back(c);
    }
  }
  int limit = std::max(1, static_cast<int>(word.size()) / 3);
  if (nearest.empty() || best > limit) return "";
  std::string s = " (did you mean ";
  for (size_t i = 0; i < nearest.size() && i < 3; ++i) s += (i ? " or '" : "'") + nearest[i] + "'";
  return s + "?)";
}

std::string CleanGinacMessage(const std::string& what) {
  std::string s = what;
  auto colon = s.find("column ");
  if (s.rfind("GiNaC: parse error", 0) == 0 && colon != std::string::npos) {
    auto after = s.find(": ", colon);
    if (after != std::string::npos) s = s.substr(after + 2);
  }
  auto bracket = s.find("\n[");
  if (bracket != std::string::npos) s = s.substr(0, bracket);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

std::string HashHex(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : bytes) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string ReadFileOrThrow(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path, 0, 0, "cannot open the model file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void CheckModelText(const std::string& path, const std::string& text) {
  const size_t nul = text.find('\0');
  if (nul == std::string::npos) return;
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(nul), '\n'));
  const size_t line_start = text.rfind('\n', nul);
  const int column = static_cast<int>(nul - (line_start == std::string::npos ? 0 : line_start + 1)) + 1;
  throw ModelError(path, line, column, "the model file is not text (a NUL byte at offset " + std::to_string(nul) +
                                           "): a model file is YAML, see docs/model-format.md");
}

ModelError::ModelError(const std::string& file, int line, int column, const std::string& message)
    : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) + ":" + std::to_string(column) : std::string()) +
                         ": error: " + message),
      file_(file), line_(line), column_(column), message_(message) {}

const char* const kGeneratorVersion = "costate-gen 0.1.0";

extern const char* const kGeneratorSourceHash;  // generator_id.cpp, written by generator_id.cmake

const char* const kPluginSanitizeFlags = COSTATE_PLUGIN_SANITIZE;

std::string ModelHash(const std::string& model_path) {
  // The ABI's table size and the generator's own source hash are part of the key, so a changed ABI
  // or a changed generator (same version string, other derivation) never reuses an old plugin; so
  // are the sanitizer flags, so that a sanitizer build and a plain one never share a cached plugin.
  return HashHex(std::string(kGeneratorVersion) + " " + kGeneratorSourceHash + " abi " + std::to_string(COSTATE_ABI_VERSION) + " size " +
                 std::to_string(sizeof(costate_model)) + " flags " + kPluginSanitizeFlags + '\0' + ReadFileOrThrow(model_path));
}

}  // namespace costate::symbolic
