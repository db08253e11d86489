#include "costate/registry/option_table.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "costate/did_you_mean.hpp"

namespace costate {

namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

std::string NearestNames(const std::string& name, const std::vector<std::string>& candidates, int max_names) {
  // Close in edit distance (the did_you_mean.hpp limit), or one containing the other
  // ("iterations" -> "max_iterations"); nearest first.
  const int limit = std::max(2, static_cast<int>(name.size()) / 3);
  std::vector<std::pair<int, std::string>> near;
  const std::string lname = Lower(name);
  for (const auto& c : candidates) {
    const std::string lc = Lower(c);
    int d = EditDistance(lname, lc);
    const bool contains = !lname.empty() && (lc.find(lname) != std::string::npos || lname.find(lc) != std::string::npos);
    if (d <= limit || contains) near.emplace_back(contains ? std::min(d, limit) : d, c);
  }
  std::stable_sort(near.begin(), near.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  if (static_cast<int>(near.size()) > max_names) near.resize(max_names);
  std::string out;
  if (!near.empty()) {
    out = " (did you mean ";
    for (size_t i = 0; i < near.size(); ++i)
      out += (i == 0 ? "" : i + 1 == near.size() ? " or " : ", ") + ("'" + near[i].second + "'");
    return out + "?)";
  }
  if (candidates.empty()) return "";
  out = " (known: ";
  for (size_t i = 0; i < candidates.size(); ++i) out += (i ? ", " : "") + candidates[i];
  return out + ")";
}

std::string FormatExactDouble(double value) {
  char buf[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, value);
    if (std::strtod(buf, nullptr) == value || std::isnan(value)) return buf;
  }
  return buf;
}

std::string OptionTable::Prefix(const std::string& name) const {
  return "option '" + name + "'" + (solver_.empty() ? std::string() : " of solver '" + solver_ + "'");
}

void OptionTable::AddDouble(const std::string& name, double* field, const std::string& help) {
  OptionEntry e;
  e.name = name;
  e.type = "double";
  e.help = help;
  const std::string prefix = Prefix(name);
  e.set = [field, prefix](const std::string& value, std::string* why) {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || errno == ERANGE || std::isnan(v)) {
      if (why) *why = prefix + " expects a number, got '" + value + "'";
      return false;
    }
    *field = v;
    return true;
  };
  e.get = [field] { return FormatExactDouble(*field); };
  entries_.push_back(std::move(e));
}

void OptionTable::AddInt(const std::string& name, int* field, const std::string& help) {
  OptionEntry e;
  e.name = name;
  e.type = "int";
  e.help = help;
  const std::string prefix = Prefix(name);
  e.set = [field, prefix](const std::string& value, std::string* why) {
    errno = 0;
    char* end = nullptr;
    const long v = std::strtol(value.c_str(), &end, 10);
    if (value.empty() || *end != '\0' || errno == ERANGE || v < INT_MIN || v > INT_MAX) {
      if (why) *why = prefix + " expects an integer, got '" + value + "'";
      return false;
    }
    *field = static_cast<int>(v);
    return true;
  };
  e.get = [field] { return std::to_string(*field); };
  entries_.push_back(std::move(e));
}

void OptionTable::AddBool(const std::string& name, bool* field, const std::string& help) {
  OptionEntry e;
  e.name = name;
  e.type = "bool";
  e.help = help;
  const std::string prefix = Prefix(name);
  e.set = [field, prefix](const std::string& value, std::string* why) {
    const std::string v = Lower(value);
    if (v == "true" || v == "1" || v == "yes" || v == "on") {
      *field = true;
    } else if (v == "false" || v == "0" || v == "no" || v == "off") {
      *field = false;
    } else {
      if (why) *why = prefix + " expects true or false, got '" + value + "'";
      return false;
    }
    return true;
  };
  e.get = [field] { return std::string(*field ? "true" : "false"); };
  entries_.push_back(std::move(e));
}

void OptionTable::AddChoice(const std::string& name, const std::vector<std::string>& choices,
                            std::function<void(const std::string&)> set_value, std::function<std::string()> get_value,
                            const std::string& help) {
  OptionEntry e;
  e.name = name;
  e.help = help;
  e.type = "one of ";
  for (size_t i = 0; i < choices.size(); ++i) e.type += (i ? "|" : "") + choices[i];
  const std::string prefix = Prefix(name);
  e.set = [choices, set_value, prefix](const std::string& value, std::string* why) {
    const std::string v = Lower(value);
    for (const auto& c : choices)
      if (Lower(c) == v) {
        set_value(c);
        return true;
      }
    if (why) {
      std::string list;
      for (size_t i = 0; i < choices.size(); ++i) list += (i ? ", " : "") + choices[i];
      std::string hint = NearestNames(value, choices, 1);
      if (hint.rfind(" (did you mean", 0) != 0) hint.clear();
      *why = prefix + " expects one of " + list + ", got '" + value + "'" + hint;
    }
    return false;
  };
  e.get = std::move(get_value);
  entries_.push_back(std::move(e));
}

const OptionEntry* OptionTable::Find(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.name == name) return &e;
  return nullptr;
}

std::vector<std::string> OptionTable::Names() const {
  std::vector<std::string> names;
  for (const auto& e : entries_) names.push_back(e.name);
  return names;
}

bool OptionTable::Set(const std::string& name, const std::string& value, std::string* why) const {
  const OptionEntry* e = Find(name);
  if (!e) {
    if (why)
      *why = "unknown option '" + name + "'" + (solver_.empty() ? std::string() : " of solver '" + solver_ + "'") +
             NearestNames(name, Names(), 3);
    return false;
  }
  return e->set(value, why);
}

std::vector<std::pair<std::string, std::string>> OptionTable::Values() const {
  std::vector<std::pair<std::string, std::string>> values;
  for (const auto& e : entries_) values.emplace_back(e.name, e.get());
  return values;
}

}  // namespace costate
