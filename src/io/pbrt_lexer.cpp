// Tokenizer and parameter-list parser for pbrt-v1/v2 scene syntax (see pbrt_lexer.h).
#include "io/pbrt_lexer.h"

#include "io/read_file.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace hfe::pbrt {

namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }
bool isDigit(char c) { return c >= '0' && c <= '9'; }
bool isIdentStart(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool isIdentChar(char c) { return isIdentStart(c) || isDigit(c); }
// Characters that end a number: anything that starts another token or separates tokens.
bool endsNumber(char c) { return isSpace(c) || c == '[' || c == ']' || c == '"' || c == '#'; }

// Clinger's fast path, for the plain decimals of heightfields: a number written as a sign, digits, a point,
// digits and an exponent, of at most 19 significant digits, is w * 10^e exactly. With w <= 2^53 and
// |e| <= 22 both w and 10^e are doubles, so one multiplication or division, correctly rounded, gives the
// double from_chars gives, without its general algorithm (a third of the parse's instructions). Returns
// the end of what it read, or nullptr for anything else (more digits, a larger exponent, no digit, "inf"),
// which from_chars then reads, errors included.
const char* fastDecimal(const char* p, const char* last, double* out) {
  static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                      1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const bool negative = p < last && *p == '-';
  if (p < last && (*p == '-' || *p == '+')) ++p;
  uint64_t w = 0;
  int digits = 0, exponent = 0;  // significant digits in w; the power of ten that scales it
  bool any = false;
  const auto digit = [&](char c) {
    if (w == 0 && c == '0') return true;  // a leading zero adds no significant digit
    if (++digits > 19) return false;      // w could overflow
    w = w * 10 + uint64_t(c - '0');
    return true;
  };
  for (; p < last && isDigit(*p); ++p, any = true)
    if (!digit(*p)) return nullptr;
  if (p < last && *p == '.')
    for (++p; p < last && isDigit(*p); ++p, any = true, --exponent)
      if (!digit(*p)) return nullptr;
  if (!any) return nullptr;
  if (p < last && (*p == 'e' || *p == 'E')) {
    ++p;
    const bool negativeExponent = p < last && *p == '-';
    if (p < last && (*p == '-' || *p == '+')) ++p;
    int e = 0, count = 0;
    for (; p < last && isDigit(*p); ++p) {
      if (++count > 4) return nullptr;
      e = e * 10 + (*p - '0');
    }
    if (count == 0) return nullptr;
    exponent += negativeExponent ? -e : e;
  }
  if (w > (uint64_t(1) << 53) || exponent < -22 || exponent > 22) return nullptr;
  const double v = exponent < 0 ? double(w) / kPow10[-exponent] : double(w) * kPow10[exponent];
  *out = negative ? -v : v;
  return p;
}

std::string describe(const Token& t) {
  switch (t.kind) {
    case TokenKind::Identifier: return "identifier '" + std::string(t.text) + "'";
    case TokenKind::String: return "string \"" + std::string(t.text) + "\"";
    case TokenKind::Number: return "number " + std::string(t.text);
    default: return kindName(t.kind);
  }
}

}  // namespace

const char* kindName(TokenKind kind) {
  switch (kind) {
    case TokenKind::Identifier: return "identifier";
    case TokenKind::String: return "string";
    case TokenKind::Number: return "number";
    case TokenKind::LeftBracket: return "'['";
    case TokenKind::RightBracket: return "']'";
    case TokenKind::End: return "end of file";
  }
  return "?";
}

Lexer::Lexer(std::shared_ptr<const void> owner, std::string_view text, std::string filename)
    : owner_(std::move(owner)), text_(text), filename_(std::move(filename)) {}

Lexer::Lexer(std::string text, std::string filename) : filename_(std::move(filename)) {
  auto owned = std::make_shared<const std::string>(std::move(text));
  text_ = *owned;
  owner_ = std::move(owned);
}

// A mapping instead of a read: reading landsea-big's 11 MB sea into a string zero-filled it, faulted in
// fresh pages and copied the page cache into them, a third of the parse. Anything but a non-empty
// regular file (a directory, a pipe, an empty file) goes through readFile and its messages.
Lexer Lexer::fromFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw Error(path + ": cannot open file");
  struct stat st {};
  void* map = MAP_FAILED;
  size_t size = 0;
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
    size = size_t(st.st_size);
    map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
  }
  ::close(fd);  // the mapping outlives the descriptor
  if (map == MAP_FAILED) return Lexer(io::detail::readFile(path), path);
  std::shared_ptr<const void> owner(map, [size](const void* p) { ::munmap(const_cast<void*>(p), size); });
  return Lexer(std::move(owner), std::string_view(static_cast<const char*>(map), size), path);
}

std::string Lexer::location(int line) const { return filename_ + ":" + std::to_string(line); }

void Lexer::error(int line, const std::string& message) const { throw Error(location(line) + ": " + message); }

const Token& Lexer::peek() {
  if (!hasPeeked_) {
    peeked_ = lex();
    hasPeeked_ = true;
  }
  return peeked_;
}

Token Lexer::next() {
  if (hasPeeked_) {
    hasPeeked_ = false;
    return peeked_;
  }
  return lex();
}

Token Lexer::expect(TokenKind kind) {
  Token t = next();
  if (t.kind != kind) error(t.line, std::string("expected ") + kindName(kind) + ", found " + describe(t));
  return t;
}

size_t Lexer::wordsBeforeBracket() const {
  const std::string_view s = text_;
  const size_t end = s.find(']', pos_);
  if (end == std::string_view::npos) return 0;
  // Word starts: a byte above ' ' after one at or below it (white space and control bytes alike, as a hint
  // may). Branch-free so that it vectorizes: a per-byte isSpace cost as many instructions as the lexing.
  const auto word = [&](size_t i) { return static_cast<unsigned char>(s[i]) > ' '; };
  size_t words = pos_ < end && word(pos_);
  for (size_t i = pos_ + 1; i < end; ++i) words += int(word(i)) & int(!word(i - 1));
  return words;
}

Token Lexer::lex() {
  const std::string_view s = text_;
  const size_t n = s.size();
  // Skip white space and comments, counting lines.
  while (pos_ < n) {
    const char c = s[pos_];
    if (c == '\n') {
      ++line_;
      ++pos_;
    } else if (isSpace(c)) {
      ++pos_;
    } else if (c == '#') {
      while (pos_ < n && s[pos_] != '\n') ++pos_;
    } else {
      break;
    }
  }
  Token t;
  t.line = line_;
  if (pos_ >= n) return t;  // End

  const size_t start = pos_;
  const char c = s[pos_];
  if (c == '[' || c == ']') {
    t.kind = c == '[' ? TokenKind::LeftBracket : TokenKind::RightBracket;
    t.text = s.substr(start, 1);
    ++pos_;
    return t;
  }
  if (c == '"') return lexString(start);
  if (isDigit(c) || c == '-' || c == '+' || c == '.') return lexNumber(start);
  if (isIdentStart(c)) {
    while (pos_ < n && isIdentChar(s[pos_])) ++pos_;
    t.kind = TokenKind::Identifier;
    t.text = s.substr(start, pos_ - start);
    return t;
  }
  if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) >= 127)
    error(
        line_, "unexpected byte 0x" + [&] {
          char hex[3];
          std::snprintf(hex, sizeof hex, "%02x", static_cast<unsigned char>(c));
          return std::string(hex);
        }());
  error(line_, std::string("unexpected character '") + c + "'");
}

Token Lexer::lexString(size_t start) {
  const std::string_view s = text_;
  const size_t n = s.size();
  Token t;
  t.kind = TokenKind::String;
  t.line = line_;
  size_t i = start + 1;
  bool escaped = false;
  while (i < n && s[i] != '"') {
    if (s[i] == '\n' || s[i] == '\r') error(t.line, "unterminated string (a string may not span lines)");
    if (s[i] == '\\') {
      escaped = true;
      ++i;  // the escaped character, checked on the next turn only for the end of the text
      if (i < n && (s[i] == '\n' || s[i] == '\r')) error(t.line, "unterminated string (a string may not span lines)");
    }
    ++i;
  }
  if (i >= n) error(t.line, "unterminated string at end of file");
  pos_ = i + 1;
  const std::string_view raw = s.substr(start + 1, i - start - 1);
  if (!escaped) {
    t.text = raw;
    return t;
  }
  std::string out;
  out.reserve(raw.size());
  for (size_t k = 0; k < raw.size(); ++k) {
    if (raw[k] != '\\') {
      out += raw[k];
      continue;
    }
    const char e = raw[++k];
    switch (e) {
      case 'n': out += '\n'; break;
      case 't': out += '\t'; break;
      case 'r': out += '\r'; break;
      case '\\': out += '\\'; break;
      case '"': out += '"'; break;
      case '\'': out += '\''; break;
      default: error(t.line, std::string("unknown escape '\\") + e + "' in string");
    }
  }
  unescaped_.push_back(std::move(out));
  t.text = unescaped_.back();
  return t;
}

Token Lexer::lexNumber(size_t start) {
  const std::string_view s = text_;
  const size_t n = s.size();
  Token t;
  t.kind = TokenKind::Number;
  t.line = line_;
  // The fast path's number is the token when a separator (or the end) follows it; else the token runs to
  // the next separator and from_chars judges it.
  if (const char* end = fastDecimal(s.data() + start, s.data() + n, &t.number);
      end && (end == s.data() + n || endsNumber(*end))) {
    pos_ = size_t(end - s.data());
    t.text = s.substr(start, pos_ - start);
    return t;
  }
  while (pos_ < n && !endsNumber(s[pos_])) ++pos_;
  t.text = s.substr(start, pos_ - start);
  // from_chars takes no leading '+'; a second sign after it ("+-1") is then caught as malformed.
  const char* first = s.data() + start;
  const char* last = s.data() + pos_;
  bool plus = *first == '+';
  if (plus) ++first;
  const auto [end, ec] = std::from_chars(first, last, t.number, std::chars_format::general);
  // from_chars would also accept "-inf" and "-nan": pbrt has no use for them and they are never heights.
  if (ec == std::errc::result_out_of_range) error(t.line, "number out of range: " + std::string(t.text));
  if (ec != std::errc() || end != last || (plus && *first == '-') || !std::isfinite(t.number))
    error(t.line, "malformed number '" + std::string(t.text) + "'");
  return t;
}

namespace {

enum class ValueKind { Numbers, Strings, Bools, NumbersOrStrings };

struct TypeInfo {
  const char* name;
  ValueKind kind;
  int tuple;  // values per element; 0: no check
  bool integer = false;
};

constexpr TypeInfo kTypes[] = {
    {"integer", ValueKind::Numbers, 1, true},
    {"float", ValueKind::Numbers, 1},
    {"point", ValueKind::Numbers, 3},
    {"point3", ValueKind::Numbers, 3},
    {"point2", ValueKind::Numbers, 2},
    {"vector", ValueKind::Numbers, 3},
    {"vector3", ValueKind::Numbers, 3},
    {"vector2", ValueKind::Numbers, 2},
    {"normal", ValueKind::Numbers, 3},
    {"normal3", ValueKind::Numbers, 3},
    {"color", ValueKind::Numbers, 3},
    {"rgb", ValueKind::Numbers, 3},
    {"xyz", ValueKind::Numbers, 3},
    {"blackbody", ValueKind::Numbers, 0},
    {"spectrum", ValueKind::NumbersOrStrings, 2},
    {"string", ValueKind::Strings, 1},
    {"texture", ValueKind::Strings, 1},
    {"bool", ValueKind::Bools, 1},
};

const TypeInfo* findType(std::string_view name) {
  for (const TypeInfo& t : kTypes)
    if (name == t.name) return &t;
  return nullptr;
}

// Splits "type name" at white space into exactly two words.
bool splitDeclaration(std::string_view decl, std::string* type, std::string* name) {
  std::string_view words[2];
  int count = 0;
  size_t i = 0;
  while (i < decl.size()) {
    while (i < decl.size() && isSpace(decl[i])) ++i;
    if (i == decl.size()) break;
    const size_t b = i;
    while (i < decl.size() && !isSpace(decl[i])) ++i;
    if (count == 2) return false;
    words[count++] = decl.substr(b, i - b);
  }
  if (count != 2) return false;
  *type = std::string(words[0]);
  *name = std::string(words[1]);
  return true;
}

class ParamBuilder {
 public:
  ParamBuilder(Lexer& lexer, Param& p, const TypeInfo& info) : lexer_(lexer), p_(p), info_(info) {}

  void add(const Token& v) {
    if (v.kind == TokenKind::Number) {
      if (info_.kind == ValueKind::Strings || info_.kind == ValueKind::Bools || !p_.strings.empty())
        fail(v, "expects " + expected() + ", found " + describe(v));
      if (info_.integer && v.number != std::floor(v.number)) fail(v, std::string(v.text) + " is not an integer");
      p_.numbers.push_back(v.number);
    } else if (v.kind == TokenKind::String) {
      if (info_.kind == ValueKind::Bools) {
        if (v.text == "true")
          p_.bools.push_back(true);
        else if (v.text == "false")
          p_.bools.push_back(false);
        else
          fail(v, "expects \"true\" or \"false\", found " + describe(v));
      } else if (info_.kind == ValueKind::Numbers || !p_.numbers.empty()) {
        fail(v, "expects " + expected() + ", found " + describe(v));
      } else {
        p_.strings.emplace_back(v.text);
      }
    } else {
      fail(v, "expects " + expected() + ", found " + describe(v));
    }
  }

  void finish() {
    const size_t n = p_.numbers.size();
    if (info_.tuple > 1 && n % size_t(info_.tuple) != 0)
      lexer_.error(p_.line, "parameter \"" + p_.type + " " + p_.name + "\" has " + std::to_string(n) +
                                " numbers, not a multiple of " + std::to_string(info_.tuple));
  }

 private:
  std::string expected() const {
    switch (info_.kind) {
      case ValueKind::Numbers: return "numbers";
      case ValueKind::Strings: return "strings";
      case ValueKind::Bools: return "\"true\" or \"false\"";
      case ValueKind::NumbersOrStrings: return p_.numbers.empty() ? "numbers or a file name" : "numbers";
    }
    return "?";
  }
  [[noreturn]] void fail(const Token& at, const std::string& what) const {
    lexer_.error(at.line, "parameter \"" + p_.type + " " + p_.name + "\" " + what);
  }

  Lexer& lexer_;
  Param& p_;
  const TypeInfo& info_;
};

}  // namespace

std::vector<Param> parseParams(Lexer& lexer) {
  std::vector<Param> params;
  while (lexer.peek().kind == TokenKind::String) {
    const Token decl = lexer.next();
    Param p;
    p.line = decl.line;
    if (!splitDeclaration(decl.text, &p.type, &p.name))
      lexer.error(decl.line,
                  "parameter declaration \"" + std::string(decl.text) + "\" is not of the form \"type name\"");
    const TypeInfo* info = findType(p.type);
    if (!info) lexer.error(decl.line, "unknown parameter type '" + p.type + "' in \"" + std::string(decl.text) + "\"");
    ParamBuilder builder(lexer, p, *info);

    const Token& first = lexer.peek();
    if (first.kind == TokenKind::LeftBracket) {
      const int open = lexer.next().line;
      // Reserved, not grown: growing landsea-big's million heights copied them and faulted in twice the
      // memory, two fifths of its parse.
      if (info->kind == ValueKind::Numbers) p.numbers.reserve(lexer.wordsBeforeBracket());
      size_t count = 0;
      for (;;) {
        const Token v = lexer.next();
        if (v.kind == TokenKind::RightBracket) break;
        if (v.kind == TokenKind::End)
          lexer.error(v.line, "end of file inside the [ ] of parameter \"" + std::string(decl.text) +
                                  "\" opened at line " + std::to_string(open) + " (missing ']')");
        if (v.kind == TokenKind::Identifier || v.kind == TokenKind::LeftBracket)
          lexer.error(v.line, "expected a value or ']' in parameter \"" + std::string(decl.text) +
                                  "\" (opened at line " + std::to_string(open) + "), found " + describe(v));
        builder.add(v);
        ++count;
      }
      if (count == 0) lexer.error(open, "parameter \"" + std::string(decl.text) + "\" has an empty [ ]");
    } else if (first.kind == TokenKind::Number || first.kind == TokenKind::String) {
      builder.add(lexer.next());
    } else {
      lexer.error(first.line,
                  "parameter \"" + std::string(decl.text) + "\" has no value (found " + describe(first) + ")");
    }
    builder.finish();
    params.push_back(std::move(p));
  }
  return params;
}

const Param* findParam(const std::vector<Param>& params, std::string_view name) {
  for (const Param& p : params)
    if (p.name == name) return &p;
  return nullptr;
}

std::vector<double> readNumbers(Lexer& lexer, size_t count) {
  std::vector<double> out;
  out.reserve(count);
  const int line = lexer.peek().line;
  const bool bracketed = lexer.peek().kind == TokenKind::LeftBracket;
  if (bracketed) lexer.next();
  while (out.size() < count) {
    const Token t = lexer.next();
    if (t.kind != TokenKind::Number)
      lexer.error(t.line, "expected " + std::to_string(count) + " numbers, found " + describe(t) + " after " +
                              std::to_string(out.size()));
    out.push_back(t.number);
  }
  if (bracketed) {
    const Token t = lexer.next();
    if (t.kind != TokenKind::RightBracket)
      lexer.error(t.line, "expected ']' after " + std::to_string(count) + " numbers (list opened at line " +
                              std::to_string(line) + "), found " + describe(t));
  }
  return out;
}

}  // namespace hfe::pbrt
