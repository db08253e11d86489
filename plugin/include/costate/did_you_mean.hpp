// "Did you mean" suggestions for unknown names (as CasADi suggests them).
//
//   costate::Suggestion("masss", {"mass", "gravity"})  ->  " (did you mean 'mass'?)"
#pragma once

#include <string>
#include <vector>

namespace costate {

// Levenshtein distance (insertions, deletions, substitutions), case-sensitive.
int EditDistance(const std::string& a, const std::string& b);

// " (did you mean 'x'?)" for the closest candidate when it is close enough (distance at most
// max(2, size/3)), otherwise " (known: a, b, c)" for up to 10 candidates, otherwise "".
std::string Suggestion(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace costate
