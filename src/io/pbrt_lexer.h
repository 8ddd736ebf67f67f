// A tokenizer for pbrt-v1/v2 scene files and a parser for their parameter lists. Internal to hfembree_io
// and the tracer (not installed): targets in this tree reach it through hfembree_io_internal.
//
// Tokens: identifiers (directives such as Shape, WorldBegin), "quoted strings" (with \" \\ \n \t
// escapes; a string may not span lines), numbers (integer or floating point, optional sign, as
// 1 -2 .5 -.5 1e-3), and the brackets [ ]. '#' starts a comment up to the end of the line. Spaces, tabs,
// CR and LF separate tokens, so CRLF files read as LF files; lines may be of any length. Every token
// carries the 1-based line it starts on.
//
// Every error is an hfe::Error whose message reads "file:line: what went wrong".
//
// Typical use by a scene parser:
//   hfe::pbrt::Lexer lex = hfe::pbrt::Lexer::fromFile("scene.pbrt");
//   while (lex.peek().kind != hfe::pbrt::TokenKind::End) {
//     hfe::pbrt::Token directive = lex.next();            // must be an Identifier
//     if (directive.text == "Shape") {
//       std::string type(lex.expectString());              // "heightfield"
//       std::vector<hfe::pbrt::Param> params = hfe::pbrt::parseParams(lex);
//       ...
//     } else if (directive.text == "Translate") {
//       std::vector<double> t = hfe::pbrt::readNumbers(lex, 3);
//     } else ...
//   }
#pragma once

#include <hfembree/hfembree.h>

#include <cstddef>
#include <deque>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace hfe::pbrt {

enum class TokenKind { Identifier, String, Number, LeftBracket, RightBracket, End };

// A printable name of a kind, for messages: "identifier", "string", "number", "'['", "']'", "end of file".
const char* kindName(TokenKind kind);

struct Token {
  TokenKind kind = TokenKind::End;
  // Identifier: its name. String: its contents, without the quotes, escapes resolved. Number: the number as
  // written. Brackets: "[" or "]". End: empty. The view stays valid as long as the Lexer that made it.
  std::string_view text;
  double number = 0;  // Number only; always finite
  int line = 0;       // where the token starts (End: the last line of the file)
};

class Lexer {
 public:
  // Lexes text; filename is used only in messages (and by the caller to resolve Include paths).
  Lexer(std::string text, std::string filename);
  // Lexes the whole file (mapped into memory when it is a regular file). Throws hfe::Error
  // "path: cannot open file" if it cannot be read.
  static Lexer fromFile(const std::string& path);

  // The next token, without consuming it. At the end of the text: a token of kind End, for ever.
  const Token& peek();
  // The next token, consumed.
  Token next();

  // next(), which must be of the kind given, else an error "expected <kind>, found <token>".
  Token expect(TokenKind kind);
  std::string_view expectString() { return expect(TokenKind::String).text; }
  double expectNumber() { return expect(TokenKind::Number).number; }

  // A capacity hint for the [ ] list just opened: the words (runs of bytes other than white space) from
  // here to the next ']', or 0 when no ']' follows. Comments and strings make it a guess, never an error.
  size_t wordsBeforeBracket() const;

  const std::string& filename() const { return filename_; }
  // Throws hfe::Error("file:line: message").
  [[noreturn]] void error(int line, const std::string& message) const;
  // "file:line", for messages the caller builds.
  std::string location(int line) const;

 private:
  Lexer(std::shared_ptr<const void> owner, std::string_view text, std::string filename);
  Token lex();
  Token lexString(size_t start);
  Token lexNumber(size_t start);

  // The bytes lexed and what keeps them alive (a string on the heap or a file mapping): neither moves
  // with the Lexer, so tokens' views survive moving it.
  std::shared_ptr<const void> owner_;
  std::string_view text_;
  std::deque<std::string> unescaped_;  // strings that had escapes; deque: stable addresses
  std::string filename_;
  size_t pos_ = 0;
  int line_ = 1;
  Token peeked_;
  bool hasPeeked_ = false;
};

// One "type name" value(s) entry of a parameter list.
struct Param {
  std::string type, name;
  // Exactly one of these is filled, according to the type:
  //   numbers: integer float point point2 point3 vector vector2 vector3 normal normal3 color rgb xyz
  //            blackbody, and spectrum given as numbers
  //   strings: string texture, and spectrum given as a file name
  //   bools:   bool (written "true" / "false", quoted)
  std::vector<double> numbers;
  std::vector<std::string> strings;
  std::vector<bool> bools;
  int line = 0;  // the line of the "type name" string
};

// Parses the parameter list that follows a directive's leading arguments: while the next token is a
// string, reads it as "type name" and then its values, either one bare value or a [ bracketed ] list of
// one or more. Stops before the first token that is not a string (the next directive, or End).
// Errors (hfe::Error "file:line: ..."): a declaration that is not two words, an unknown type, values of
// the wrong kind (a string for a float, a number for a string, anything but "true"/"false" for a bool),
// a non-integer value for an integer, a count that is not a multiple of the type's tuple size (3 for
// point/vector/normal/color/rgb, 2 for point2/vector2), a declaration with no value, an empty or
// unterminated [ ], and the end of the file inside a list.
std::vector<Param> parseParams(Lexer& lexer);

// The parameter of that name, or nullptr.
const Param* findParam(const std::vector<Param>& params, std::string_view name);

// Reads exactly count numbers, bare (Translate 1 2 3) or in brackets (ConcatTransform [ ... ]), for
// directives whose arguments are numbers. Errors name the directive's line and what was found instead.
std::vector<double> readNumbers(Lexer& lexer, size_t count);

}  // namespace hfe::pbrt
