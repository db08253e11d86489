// An output stream that writes to two others (either may be null): the terminal and a log file,
// or a run's log and its progress lines.
#pragma once

#include <ostream>
#include <streambuf>

namespace costate {

class TeeStream : public std::ostream {
 public:
  TeeStream(std::ostream* a, std::ostream* b) : std::ostream(&buffer_), buffer_(a ? a->rdbuf() : nullptr, b ? b->rdbuf() : nullptr) {}

 private:
  class Buffer : public std::streambuf {
   public:
    Buffer(std::streambuf* a, std::streambuf* b) : a_(a), b_(b) {}

   protected:
    int overflow(int ch) override {
      if (ch == traits_type::eof()) return traits_type::not_eof(ch);
      if (a_) a_->sputc(static_cast<char>(ch));
      if (b_) b_->sputc(static_cast<char>(ch));
      return ch;
    }
    int sync() override {
      if (a_) a_->pubsync();
      if (b_) b_->pubsync();
      return 0;
    }

   private:
    std::streambuf* a_;
    std::streambuf* b_;
  };
  Buffer buffer_;
};

}  // namespace costate
