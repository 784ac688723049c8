// A Journal that hands Ipopt's text to a function (a log sink, or a string collecting errors).
#pragma once

#include <coin/IpJournalist.hpp>

#include <cstdarg>
#include <cstdio>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace belay::ipopt::detail {

class FunctionJournal : public Ipopt::Journal {
 public:
  using Sink = std::function<void(std::string_view)>;

  FunctionJournal(const std::string& name, Ipopt::EJournalLevel level, Sink sink)
      : Ipopt::Journal(name, level), sink_(std::move(sink)) {}

 protected:
  void PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* str) override {
    if (str != nullptr) sink_(str);
  }
  void PrintfImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* format,
                  va_list ap) override {
    va_list copy;
    va_copy(copy, ap);
    char small[512];
    const int len = std::vsnprintf(small, sizeof small, format, copy);
    va_end(copy);
    if (len < 0) return;
    if (static_cast<std::size_t>(len) < sizeof small) {
      sink_(std::string_view(small, static_cast<std::size_t>(len)));
      return;
    }
    std::vector<char> big(static_cast<std::size_t>(len) + 1);
    va_copy(copy, ap);
    std::vsnprintf(big.data(), big.size(), format, copy);
    va_end(copy);
    sink_(std::string_view(big.data(), static_cast<std::size_t>(len)));
  }
  void FlushBufferImpl() override {}

 private:
  Sink sink_;
};

}  // namespace belay::ipopt::detail
