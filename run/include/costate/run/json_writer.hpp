// A minimal JSON writer for summary.json and the verification reports (objects, arrays, strings, numbers, booleans).
#pragma once

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace costate {

class JsonWriter {
 public:
  JsonWriter& BeginObject(const std::string& key = "") { Open(key, '{'); return *this; }
  JsonWriter& EndObject() { Close('}'); return *this; }
  JsonWriter& BeginArray(const std::string& key = "") { Open(key, '['); return *this; }
  JsonWriter& EndArray() { Close(']'); return *this; }
  JsonWriter& Field(const std::string& key, const std::string& value) { Key(key); s_ << Quote(value); return *this; }
  JsonWriter& Field(const std::string& key, const char* value) { return Field(key, std::string(value)); }
  JsonWriter& Field(const std::string& key, double value) { Key(key); s_ << Number(value); return *this; }
  JsonWriter& Field(const std::string& key, int value) { Key(key); s_ << value; return *this; }
  JsonWriter& Field(const std::string& key, bool value) { Key(key); s_ << (value ? "true" : "false"); return *this; }
  JsonWriter& Value(double value) { Key(""); s_ << Number(value); return *this; }
  JsonWriter& Value(int value) { Key(""); s_ << value; return *this; }
  JsonWriter& Value(const std::string& value) { Key(""); s_ << Quote(value); return *this; }
  std::string str() const { return s_.str() + "\n"; }

  static std::string Quote(const std::string& v) {
    std::string out = "\"";
    for (unsigned char ch : v) {
      if (ch == '"' || ch == '\\') { out += '\\'; out += static_cast<char>(ch); }
      else if (ch == '\n') out += "\\n";
      else if (ch == '\t') out += "\\t";
      else if (ch < 0x20) { char buf[8]; std::snprintf(buf, sizeof buf, "\\u%04x", ch); out += buf; }
      else out += static_cast<char>(ch);
    }
    return out + "\"";
  }
  // JSON has no NaN or infinity: they become null.
  static std::string Number(double v) {
    if (!std::isfinite(v)) return "null";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
  }

 private:
  void Key(const std::string& key) {
    if (!first_.empty()) {
      if (!first_.back()) s_ << ",";
      first_.back() = false;
      s_ << "\n" << std::string(2 * first_.size(), ' ');
    }
    if (!key.empty()) s_ << Quote(key) << ": ";
  }
  void Open(const std::string& key, char bracket) {
    Key(key);
    s_ << bracket;
    first_.push_back(true);
  }
  void Close(char bracket) {
    bool empty = first_.back();
    first_.pop_back();
    if (!empty) s_ << "\n" << std::string(2 * first_.size(), ' ');
    s_ << bracket;
  }
  std::ostringstream s_;
  std::vector<bool> first_;
};

}  // namespace costate
