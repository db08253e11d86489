// Small helpers shared by the symbolic sources (not installed).
#pragma once

#include <string>
#include <vector>

namespace costate::symbolic {

// " (did you mean 'mass'?)" for the nearest candidates by edit distance, or "" if none is close.
std::string DidYouMean(const std::string& word, const std::vector<std::string>& candidates);

// GiNaC's parser messages carry a "GiNaC: parse error at line 0, column 0:" prefix and a
// "[function(file:line)]" suffix; keep the part a model author can use.
std::string CleanGinacMessage(const std::string& what);

std::string ReadFileOrThrow(const std::string& path);

// Compiler flags the generated plugins get beyond the optimisation: those of a sanitizer build
// (-DCOSTATE_SANITIZE), so that the plugins are checked like the code that loads them; "" otherwise.
extern const char* const kPluginSanitizeFlags;

// Throws ModelError at the first NUL byte: binary input is refused in costate's words, with the
// file's name, before the YAML parser sees it.
void CheckModelText(const std::string& path, const std::string& text);

}  // namespace costate::symbolic
