#include "io/json_reader.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/errors.hpp"

namespace nlos {

namespace {

// Recursive descent over the text; depth is bounded so that a hostile file of nested
// brackets ends in an error, not a stack overflow.
class JsonParser {
 public:
  JsonParser(const std::string& text, const std::string& source) : s_(text), source_(source) {}

  Json document() {
    Json v = value(0);
    skip_space();
    if (at_ < s_.size()) fail("text after the JSON value");
    return v;
  }

 private:
  static constexpr int kMaxDepth = 64;

  [[noreturn]] void fail(const std::string& what) const {
    int line = 1;
    for (std::size_t i = 0; i < at_ && i < s_.size(); ++i) line += s_[i] == '\n';
    throw InputError(source_ + ": not JSON at line " + std::to_string(line) + ": " + what);
  }

  void skip_space() {
    while (at_ < s_.size() && (s_[at_] == ' ' || s_[at_] == '\n' || s_[at_] == '\r' || s_[at_] == '\t')) ++at_;
  }

  bool take(char c) {
    skip_space();
    if (at_ < s_.size() && s_[at_] == c) {
      ++at_;
      return true;
    }
    return false;
  }

  void expect(char c) {
    if (!take(c)) fail(std::string("expected '") + c + "'");
  }

  bool take_word(const char* word) {
    const std::string w(word);
    if (s_.compare(at_, w.size(), w) != 0) return false;
    at_ += w.size();
    return true;
  }

  Json value(int depth) {
    if (depth > kMaxDepth) fail("nested more than 64 deep");
    skip_space();
    if (at_ >= s_.size()) fail("the text ends where a value should be");
    const char c = s_[at_];
    if (c == '{') return object(depth);
    if (c == '[') return array(depth);
    if (c == '"') return Json(string());
    if (take_word("true")) return Json(true);
    if (take_word("false")) return Json(false);
    if (take_word("null")) return Json(nullptr);
    return Json(number());
  }

  Json object(int depth) {
    ++at_;  // '{'
    Json obj = Json::object();
    if (take('}')) return obj;
    do {
      skip_space();
      if (at_ >= s_.size() || s_[at_] != '"') fail("expected a member name in quotes");
      const std::string key = string();
      expect(':');
      obj[key] = value(depth + 1);
    } while (take(','));
    expect('}');
    return obj;
  }

  Json array(int depth) {
    ++at_;  // '['
    Json arr = Json::array();
    if (take(']')) return arr;
    do arr.push_back(value(depth + 1));
    while (take(','));
    expect(']');
    return arr;
  }

  std::string string() {
    ++at_;  // opening quote
    std::string out;
    while (true) {
      if (at_ >= s_.size()) fail("a string is not closed");
      const char c = s_[at_++];
      if (c == '"') return out;
      if (static_cast<unsigned char>(c) < 0x20) fail("a control character inside a string");
      if (c != '\\') {
        out += c;
        continue;
      }
      if (at_ >= s_.size()) fail("a string is not closed");
      const char e = s_[at_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': out += unicode_escape(); break;
        default: fail(std::string("unknown escape '\\") + e + "'");
      }
    }
  }

  // \uXXXX as UTF-8 (surrogate pairs joined); the writer only escapes control characters.
  std::string unicode_escape() {
    unsigned code = hex4();
    if (code >= 0xD800 && code <= 0xDBFF) {
      if (!take_word("\\u")) fail("a lone UTF-16 surrogate");
      const unsigned low = hex4();
      if (low < 0xDC00 || low > 0xDFFF) fail("a lone UTF-16 surrogate");
      code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
    }
    std::string out;
    if (code < 0x80) out += static_cast<char>(code);
    else if (code < 0x800) {
      out += static_cast<char>(0xC0 | (code >> 6));
      out += static_cast<char>(0x80 | (code & 0x3F));
    } else if (code < 0x10000) {
      out += static_cast<char>(0xE0 | (code >> 12));
      out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (code & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (code >> 18));
      out += static_cast<char>(0x80 | ((code >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (code & 0x3F));
    }
    return out;
  }

  unsigned hex4() {
    if (at_ + 4 > s_.size()) fail("a \\u escape needs four hex digits");
    unsigned v = 0;
    for (int k = 0; k < 4; ++k) {
      const char h = s_[at_++];
      v <<= 4;
      if (h >= '0' && h <= '9') v |= static_cast<unsigned>(h - '0');
      else if (h >= 'a' && h <= 'f') v |= static_cast<unsigned>(h - 'a' + 10);
      else if (h >= 'A' && h <= 'F') v |= static_cast<unsigned>(h - 'A' + 10);
      else fail("a \\u escape needs four hex digits");
    }
    return v;
  }

  // JSON's number grammar, checked before strtod (which would also take "inf", hex or "1.").
  double number() {
    const std::size_t start = at_;
    auto digits = [&] {
      const std::size_t from = at_;
      while (at_ < s_.size() && s_[at_] >= '0' && s_[at_] <= '9') ++at_;
      return at_ > from;
    };
    if (at_ < s_.size() && s_[at_] == '-') ++at_;
    if (!digits()) fail("expected a value");
    if (at_ < s_.size() && s_[at_] == '.') {
      ++at_;
      if (!digits()) fail("a number needs digits after its point");
    }
    if (at_ < s_.size() && (s_[at_] == 'e' || s_[at_] == 'E')) {
      ++at_;
      if (at_ < s_.size() && (s_[at_] == '+' || s_[at_] == '-')) ++at_;
      if (!digits()) fail("a number needs digits in its exponent");
    }
    const double v = std::strtod(s_.substr(start, at_ - start).c_str(), nullptr);
    if (!std::isfinite(v)) fail("a number out of range");
    return v;
  }

  const std::string& s_;
  const std::string& source_;
  std::size_t at_ = 0;
};

}  // namespace

Json parse_json(const std::string& text, const std::string& source) { return JsonParser(text, source).document(); }

Json read_json_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();  // a read that fails part-way leaves text the parser refuses, naming the file
  return parse_json(text.str(), path);
}

}  // namespace nlos
