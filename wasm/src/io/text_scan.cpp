#include "text_scan.h"

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace rigless {

static bool blank(char c) { return c == ' ' || c == '\t' || c == '\f' || c == '\v'; }

TextScanner::TextScanner(std::string_view text) : text_(text) {
  if (text_.size() >= 3 && text_.substr(0, 3) == "\xEF\xBB\xBF") next_line_begin_ = 3;  // UTF-8 BOM
}

bool TextScanner::next_line() {
  if (next_line_begin_ >= text_.size()) {
    pos_ = line_end_ = text_.size();
    return false;
  }
  pos_ = next_line_begin_;
  size_t e = pos_;
  while (e < text_.size() && text_[e] != '\n' && text_[e] != '\r') ++e;
  line_end_ = e;
  if (e < text_.size() && text_[e] == '\r' && e + 1 < text_.size() && text_[e + 1] == '\n') ++e;
  next_line_begin_ = e < text_.size() ? e + 1 : e;
  ++line_;
  return true;
}

bool TextScanner::next_token(std::string_view& out) {
  while (pos_ < line_end_ && blank(text_[pos_])) ++pos_;
  if (pos_ >= line_end_) return false;
  const size_t b = pos_;
  while (pos_ < line_end_ && !blank(text_[pos_])) ++pos_;
  out = text_.substr(b, pos_ - b);
  return true;
}

bool TextScanner::next_token_any_line(std::string_view& out) {
  while (!next_token(out))
    if (!next_line()) return false;
  return true;
}

std::string_view TextScanner::rest_of_line() {
  size_t b = pos_, e = line_end_;
  while (b < e && blank(text_[b])) ++b;
  while (e > b && blank(text_[e - 1])) --e;
  pos_ = line_end_;
  return text_.substr(b, e - b);
}

bool parse_finite(std::string_view token, double& out) {
  char buf[64];
  if (token.empty() || token.size() >= sizeof(buf)) return false;
  token.copy(buf, token.size());
  buf[token.size()] = '\0';
  char* end = nullptr;
  const double v = std::strtod(buf, &end);
  if (end != buf + token.size() || !std::isfinite(v) || std::fabs(v) > FLT_MAX) return false;
  out = v;
  return true;
}

std::string quoted(std::string_view token) {
  std::string out = "'";
  for (size_t i = 0; i < token.size() && i < 40; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    if (c < 0x20 || c == 0x7f) {  // control bytes would vanish or garble the message
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + (token.size() > 40 ? "...'" : "'");
}

std::string utf8_name(std::string_view text) {
  std::string out;
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const size_t n = c < 0x80                        ? 1
                     : (c >> 5) == 0x6 && c >= 0xC2  ? 2
                     : (c >> 4) == 0xE               ? 3
                     : (c >> 3) == 0x1E && c <= 0xF4 ? 4
                                                     : 0;
    bool ok = n > 0 && i + n <= text.size();
    for (size_t k = 1; ok && k < n; ++k) ok = (static_cast<unsigned char>(text[i + k]) & 0xC0) == 0x80;
    if (ok && n == 3) {  // no overlong forms, no surrogates
      const unsigned char d = static_cast<unsigned char>(text[i + 1]);
      ok = !(c == 0xE0 && d < 0xA0) && !(c == 0xED && d >= 0xA0);
    }
    if (ok && n == 4) {  // no overlong forms, nothing above U+10FFFF
      const unsigned char d = static_cast<unsigned char>(text[i + 1]);
      ok = !(c == 0xF0 && d < 0x90) && !(c == 0xF4 && d >= 0x90);
    }
    if (ok) {
      out.append(text.substr(i, n));
      i += n;
    } else {
      out += '?';
      ++i;
    }
  }
  return out;
}

}  // namespace rigless
