#include "costate/did_you_mean.hpp"

#include <algorithm>
#include <vector>

namespace costate {

int EditDistance(const std::string& a, const std::string& b) {
  // Two-row dynamic programme; names are short.
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int substitute = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, substitute});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string Suggestion(const std::string& name, const std::vector<std::string>& candidates) {
  if (candidates.empty()) return "";
  int best = -1;
  int best_distance = 0;
  for (size_t i = 0; i < candidates.size(); ++i) {
    const int d = EditDistance(name, candidates[i]);
    if (best < 0 || d < best_distance) {
      best = static_cast<int>(i);
      best_distance = d;
    }
  }
  const int limit = std::max(2, static_cast<int>(name.size()) / 3);
  if (best_distance <= limit) return " (did you mean '" + candidates[best] + "'?)";
  if (candidates.size() > 10) return "";
  std::string known = " (known: ";
  for (size_t i = 0; i < candidates.size(); ++i) known += (i ? ", " : "") + candidates[i];
  return known + ")";
}

}  // namespace costate
