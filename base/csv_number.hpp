// Numbers in CSV outputs: 17 significant digits, the bytes of printf's %.17g.
#pragma once

#include <charconv>
#include <cstddef>
#include <string>
#include <string_view>

namespace snake::io {

/// Room format_number needs at `first`: the text is at most 24 characters
/// ("-1.2345678901234567e-308"), but it writes up to 40 (fixed-size copies).
inline constexpr int kNumberChars = 48;

/// Writes v as printf's "%.17g" does (the same bytes as std::to_chars(first, last, v,
/// std::chars_format::general, 17)) into [first, first + kNumberChars) and returns the end of the
/// text. Exact: the 17 digits are the binary value rounded half to even, from integer arithmetic
/// (v times 10^k as a 128- or 192-bit product, or a 128-bit division) for |v| from 1e-39 to
/// 2^128 and for zeros; subnormals, other magnitudes, infinities and NaN go to std::to_chars.
/// About a quarter of to_chars' instructions (tests/io_csv_number_test.cpp compares the two).
char* format_number(char* first, double v);

/// Appends v with 17 significant digits (format_number).
inline void append_number(std::string& s, double v) {
  char buf[kNumberChars];
  s.append(buf, format_number(buf, v));
}

/// A CSV row built in place, numbers written straight into it: reserve() once for the widest
/// row (then nothing allocates), clear(), put the fields, write view().
class CsvRow {
 public:
  /// Room for `numbers` numbers and `text` further characters.
  void reserve(std::size_t numbers, std::size_t text) {
    buf_.resize((numbers + 1) * (kNumberChars + 1) + text);
  }
  void clear() { end_ = 0; }
  void number(double v) {
    room(kNumberChars);
    end_ = static_cast<std::size_t>(format_number(buf_.data() + end_, v) - buf_.data());
  }
  /// ",v"
  void field(double v) {
    put(',');
    number(v);
  }
  void put(char c) {
    room(1);
    buf_[end_++] = c;
  }
  void text(std::string_view t) {
    room(t.size());
    t.copy(buf_.data() + end_, t.size());
    end_ += t.size();
  }
  void integer(int i) {
    room(12);
    end_ = static_cast<std::size_t>(
        std::to_chars(buf_.data() + end_, buf_.data() + buf_.size(), i).ptr - buf_.data());
  }
  std::string_view view() const { return {buf_.data(), end_}; }

 private:
  void room(std::size_t n) {  // grows only if reserve() was too small
    if (buf_.size() - end_ < n) buf_.resize(2 * buf_.size() + n);
  }
  std::string buf_;
  std::size_t end_ = 0;
};

}  // namespace snake::io
