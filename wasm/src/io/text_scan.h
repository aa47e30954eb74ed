// Line and token scanning for the text formats (BVH, OBJ): any of "\n", "\r\n" or a lone "\r"
// ends a line (real files mix them), tokens are separated by spaces and tabs, and every position
// has a 1-based line number for error messages.
#pragma once
#include <string>
#include <string_view>

namespace rigless {

class TextScanner {
 public:
  explicit TextScanner(std::string_view text);

  // Moves to the next line (the first one on the first call); false at the end of the text.
  bool next_line();
  // Next token on the current line; false when the line has no more.
  bool next_token(std::string_view& out);
  // Next token, moving on to following lines as needed; false at the end of the text.
  bool next_token_any_line(std::string_view& out);
  // The rest of the current line without surrounding blanks; consumes it.
  std::string_view rest_of_line();
  int line() const { return line_; }  // 1-based number of the current line, 0 before the first
  std::string where() const { return "line " + std::to_string(line_); }

 private:
  std::string_view text_;
  size_t next_line_begin_ = 0;  // start of the line after the current one
  size_t pos_ = 0;              // scan position inside the current line
  size_t line_end_ = 0;         // end of the current line (before its terminator)
  int line_ = 0;
};

// True when the whole token is a number that is finite as a float (rejects "nan", "inf", "1e99",
// "1.2.3", "12abc").
bool parse_finite(std::string_view token, double& out);

// The token quoted for an error message: shortened if long, control bytes as \xNN.
std::string quoted(std::string_view token);

// A name from a text file as valid UTF-8: each byte that is not part of a well-formed sequence
// becomes '?'. glTF JSON must be UTF-8, and its writer aborts on anything else.
std::string utf8_name(std::string_view text);

}  // namespace rigless
