// The pbrt tokenizer and parameter-list parser: token streams, numbers against strtod, the CS348B files,
// and every malformed-input case giving "file:line: message".
#include "io/pbrt_lexer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/error_message.h"
#include "support/shared_data.h"
#include "util/rng.h"

using namespace hfe::pbrt;
using hfe::test::errorOf;

namespace {

std::vector<Token> tokens(Lexer& lex) {
  std::vector<Token> out;
  while (lex.peek().kind != TokenKind::End) out.push_back(lex.next());
  return out;
}

std::vector<Param> paramsOf(const std::string& text) {
  Lexer lex(text, "t.pbrt");
  auto p = parseParams(lex);
  EXPECT_EQ(lex.peek().kind, TokenKind::End);
  return p;
}

std::string paramError(const std::string& text) {
  return errorOf([&] {
    Lexer lex(text, "t.pbrt");
    parseParams(lex);
    // A parser that stopped early without error leaves tokens behind: that is no error for parseParams,
    // but every malformed case below is one that must throw.
  });
}

}  // namespace

TEST(PbrtLexer, TokenKindsTextAndLines) {
  Lexer lex("Shape \"height field\" # comment [ \"x\n  [ 1 -2.5 .5 -.5 +3 1e3 ]\r\nWorldEnd", "a.pbrt");
  const auto t = tokens(lex);
  ASSERT_EQ(t.size(), 11u);
  EXPECT_EQ(t[0].kind, TokenKind::Identifier);
  EXPECT_EQ(t[0].text, "Shape");
  EXPECT_EQ(t[1].kind, TokenKind::String);
  EXPECT_EQ(t[1].text, "height field");
  EXPECT_EQ(t[0].line, 1);
  EXPECT_EQ(t[1].line, 1);
  EXPECT_EQ(t[2].kind, TokenKind::LeftBracket);
  EXPECT_EQ(t[2].line, 2);
  const double expected[] = {1, -2.5, .5, -.5, 3, 1000};
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(t[3 + k].kind, TokenKind::Number);
    EXPECT_EQ(t[3 + k].number, expected[k]);
    EXPECT_EQ(t[3 + k].line, 2);
  }
  EXPECT_EQ(t[9].kind, TokenKind::RightBracket);
  EXPECT_EQ(t[10].text, "WorldEnd");
  EXPECT_EQ(t[10].line, 3);
  EXPECT_EQ(lex.next().kind, TokenKind::End);
  EXPECT_EQ(lex.next().kind, TokenKind::End);  // End repeats
}

TEST(PbrtLexer, BracketsNeedNoSpaces) {
  Lexer lex("\"float a\"[1 2]\"string b\"[\"x\"]", "a.pbrt");
  const auto t = tokens(lex);
  ASSERT_EQ(t.size(), 9u);
  EXPECT_EQ(t[1].kind, TokenKind::LeftBracket);
  EXPECT_EQ(t[3].number, 2);
  EXPECT_EQ(t[4].kind, TokenKind::RightBracket);
  EXPECT_EQ(t[7].text, "x");
}

TEST(PbrtLexer, StringEscapes) {
  Lexer lex(R"("a\"b\\c\td")", "a.pbrt");
  EXPECT_EQ(lex.next().text, "a\"b\\c\td");
}

TEST(PbrtLexer, TokensSurviveMovingTheLexer) {
  Lexer a("\"short\" \"with \\\" escape\"", "a.pbrt");
  const Token s1 = a.next();
  const Token s2 = a.next();
  Lexer b = std::move(a);
  EXPECT_EQ(s1.text, "short");
  EXPECT_EQ(s2.text, "with \" escape");
}

// Numbers must agree bit for bit with strtod, the C library's correctly rounded conversion.
TEST(PbrtLexer, NumbersMatchStrtod) {
  hfe::util::SplitMix64 rng(7);
  std::ostringstream text;
  std::vector<std::string> written;
  char buf[64];
  for (int k = 0; k < 20000; ++k) {
    const double mantissa = -10 + 20 * rng.uniform(), exponent = double(rng.next() % 61) - 30;
    const double v = mantissa * std::pow(10.0, exponent);
    const char* fmt = k % 3 == 0 ? "%.17g" : k % 3 == 1 ? "%.6f" : "%.3e";
    std::snprintf(buf, sizeof buf, fmt, v);
    written.emplace_back(buf);
    text << buf << ((k % 100 == 99) ? "\r\n" : " ");
  }
  Lexer lex(text.str(), "n.pbrt");
  for (size_t k = 0; k < written.size(); ++k) {
    const Token t = lex.next();
    ASSERT_EQ(t.kind, TokenKind::Number) << written[k];
    EXPECT_EQ(t.number, std::strtod(written[k].c_str(), nullptr)) << written[k];
    EXPECT_EQ(t.line, int(k / 100) + 1);
  }
  EXPECT_EQ(lex.next().kind, TokenKind::End);
}

TEST(PbrtLexer, OneMillionNumbersOnOneLine) {
  std::string text = "\"float Pz\" [";
  hfe::util::SplitMix64 rng(3);
  std::vector<float> values(1000000);
  char buf[32];
  for (float& v : values) {
    v = -1 + 2 * rng.uniformFloat();
    std::snprintf(buf, sizeof buf, " %.9g", v);
    text += buf;
  }
  text += " ]\n";
  const auto p = paramsOf(text);
  ASSERT_EQ(p.size(), 1u);
  ASSERT_EQ(p[0].numbers.size(), values.size());
  for (size_t k = 0; k < values.size(); ++k) ASSERT_EQ(float(p[0].numbers[k]), values[k]) << k;
}

// A heightfield-sized list in every way a number is written (digits past the fast path's 19, exponents
// past its 22, leading zeros, signs, a point at either end) reads bit for bit as strtod reads each word,
// and as float through it.
TEST(PbrtLexer, BigArrayMatchesStrtod) {
  hfe::util::SplitMix64 rng(11);
  std::string text = "\"float Pz\" [";
  std::vector<std::string> words;
  char buf[64];
  const char* formats[] = {"%.9g", "%.17g", "%.6f", "%.3e", "%+.4f", "%.0f.", "%.25f", "%.12e", "%.1f"};
  for (int k = 0; k < 300000; ++k) {
    const double scale = std::pow(10.0, double(int(rng.next() % 61) - 30));
    const double v = (-1 + 2 * rng.uniform()) * (k % 2 ? 1.0 : scale);
    std::snprintf(buf, sizeof buf, formats[k % 9], k % 9 == 5 ? std::fabs(v) : v);
    std::string w = buf;
    if (k % 7 == 0 && w.size() > 2 && w[0] == '0') w = w.substr(1);  // ".5"
    if (k % 11 == 0) {                                               // leading zeros, after the sign
      const size_t sign = w[0] == '-' || w[0] == '+';
      w = w.substr(0, sign) + "000" + w.substr(sign);
    }
    words.push_back(w);
    text += (k % 1000 == 999 ? "\n" : " ") + w;
  }
  text += " ]";
  const auto p = paramsOf(text);
  ASSERT_EQ(p.size(), 1u);
  ASSERT_EQ(p[0].numbers.size(), words.size());
  for (size_t k = 0; k < words.size(); ++k) {
    const double d = std::strtod(words[k].c_str(), nullptr);
    ASSERT_EQ(std::signbit(p[0].numbers[k]), std::signbit(d)) << words[k];
    ASSERT_EQ(p[0].numbers[k], d) << words[k];
    ASSERT_EQ(float(p[0].numbers[k]), float(d)) << words[k];
  }
}

// A malformed value deep inside a long list is reported at its own line.
TEST(PbrtParams, ErrorInTheMiddleOfALongListNamesItsLine) {
  for (const char* bad : {"0.5x", "1.2.3", "--1", "1e", "1e99999", "nan"}) {
    std::string text = "\"float Pz\" [\n";
    for (int line = 2; line <= 6000; ++line)
      text += line == 4321 ? std::string("0.25 ") + bad + " 1\n" : "0.25 -1.5 3e-2\n";
    text += "]\n";
    const std::string msg = paramError(text);
    EXPECT_NE(msg.find("t.pbrt:4321: "), std::string::npos) << bad << ": " << msg;
    EXPECT_NE(msg.find(bad), std::string::npos) << bad << ": " << msg;
  }
}

// The list's capacity hint counts words up to the first ']', here inside a comment: a guess, and the values
// are the tokens' all the same.
TEST(PbrtParams, CommentsInsideAListDoNotChangeItsValues) {
  const auto p = paramsOf("\"float a\" [ 1 # 2 3 ] x\n 4 ] \"float b\" [ 5\n6 ]");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].numbers, (std::vector<double>{1, 4}));
  EXPECT_EQ(p[1].numbers, (std::vector<double>{5, 6}));
}

TEST(PbrtParams, KindsAndBareValues) {
  const auto p = paramsOf(
      "\"integer nu\" [4] \"float fov\" 45 \"string filename\" \"sky.exr\" \"bool flip\" \"true\"\n"
      "\"color Kd\" [.4 .2 .1] \"texture Kd\" \"sky\" \"point P\" [0 0 0 1 1 1] \"bool b\" [\"false\" \"true\"]\n"
      "\"spectrum s\" \"metal.spd\" \"spectrum t\" [400 1 500 2] \"point2 uv\" [0 1]");
  ASSERT_EQ(p.size(), 11u);
  EXPECT_EQ(p[0].type, "integer");
  EXPECT_EQ(p[0].name, "nu");
  EXPECT_EQ(p[0].numbers, std::vector<double>{4});
  EXPECT_EQ(p[1].numbers, std::vector<double>{45});
  EXPECT_EQ(p[2].strings, std::vector<std::string>{"sky.exr"});
  EXPECT_TRUE(p[2].numbers.empty());
  EXPECT_EQ(p[3].bools, std::vector<bool>{true});
  EXPECT_EQ(p[4].numbers, (std::vector<double>{.4, .2, .1}));
  EXPECT_EQ(p[4].line, 2);
  EXPECT_EQ(p[5].strings, std::vector<std::string>{"sky"});
  EXPECT_EQ(p[6].numbers.size(), 6u);
  EXPECT_EQ(p[7].bools, (std::vector<bool>{false, true}));
  EXPECT_EQ(p[8].strings, std::vector<std::string>{"metal.spd"});
  EXPECT_EQ(p[9].numbers.size(), 4u);
  EXPECT_EQ(p[10].line, 3);
  EXPECT_EQ(findParam(p, "fov"), &p[1]);
  EXPECT_EQ(findParam(p, "nothere"), nullptr);
}

TEST(PbrtParams, StopsAtTheNextDirective) {
  Lexer lex("\"float fov\" [50]\nWorldBegin", "t.pbrt");
  const auto p = parseParams(lex);
  EXPECT_EQ(p.size(), 1u);
  EXPECT_EQ(lex.peek().text, "WorldBegin");
  EXPECT_EQ(lex.peek().line, 2);
}

TEST(PbrtParams, ReadNumbersBareAndBracketed) {
  Lexer lex("Translate -2 -.5 1\nConcatTransform [1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1]", "t.pbrt");
  lex.next();
  EXPECT_EQ(readNumbers(lex, 3), (std::vector<double>{-2, -.5, 1}));
  lex.next();
  EXPECT_EQ(readNumbers(lex, 16).size(), 16u);
  EXPECT_EQ(lex.peek().kind, TokenKind::End);
  Lexer shortList("Translate 1 2 WorldBegin", "t.pbrt");
  shortList.next();
  EXPECT_NE(errorOf([&] { readNumbers(shortList, 3); }).find("t.pbrt:1: expected 3 numbers, found identifier"),
            std::string::npos);
}

struct BadCase {
  const char* text;
  const char* message;  // expected fragment, with file:line
};

TEST(PbrtLexer, MalformedInputNamesFileAndLine) {
  const BadCase cases[] = {
      {"Shape \"heightfield\n\"integer nu\" 4", "t.pbrt:1: unterminated string"},
      {"\n\n\"abc", "t.pbrt:3: unterminated string at end of file"},
      {"Translate 1.2.3", "t.pbrt:1: malformed number '1.2.3'"},
      {"\n-", "t.pbrt:2: malformed number '-'"},
      {"1e999", "t.pbrt:1: number out of range"},
      {"-inf", "t.pbrt:1: malformed number '-inf'"},
      {"+-1", "t.pbrt:1: malformed number '+-1'"},
      {"Shape @", "t.pbrt:1: unexpected character '@'"},
      {"\"a\\q\"", "t.pbrt:1: unknown escape"},
  };
  for (const BadCase& c : cases) {
    const std::string msg = errorOf([&] {
      Lexer lex(c.text, "t.pbrt");
      tokens(lex);
    });
    EXPECT_NE(msg.find(c.message), std::string::npos) << "input: " << c.text << "\nmessage: " << msg;
  }
}

TEST(PbrtParams, MalformedListsNameFileAndLine) {
  const BadCase cases[] = {
      {"\"float\" [1]", "t.pbrt:1: parameter declaration \"float\" is not of the form \"type name\""},
      {"\"float a b\" [1]", "is not of the form"},
      {"\n\"quaternion q\" [1]", "t.pbrt:2: unknown parameter type 'quaternion'"},
      {"\"float fov\" [\"wide\"]", "t.pbrt:1: parameter \"float fov\" expects numbers, found string \"wide\""},
      {"\"string f\"\n[ 3 ]", "t.pbrt:2: parameter \"string f\" expects strings, found number 3"},
      {"\"bool b\" \"yes\"", "expects \"true\" or \"false\""},
      {"\"integer nu\" [4.5]", "t.pbrt:1: parameter \"integer nu\" 4.5 is not an integer"},
      {"\"point P\" [0 0 0 1]", "t.pbrt:1: parameter \"point P\" has 4 numbers, not a multiple of 3"},
      {"\"float fov\" WorldBegin", "t.pbrt:1: parameter \"float fov\" has no value (found identifier"},
      {"\"float fov\"", "has no value (found end of file)"},
      {"\"float fov\" []", "t.pbrt:1: parameter \"float fov\" has an empty [ ]"},
      {"\"float Pz\" [ 1 2\n3\n", "t.pbrt:3: end of file inside the [ ] of parameter \"float Pz\" opened at line 1"},
      {"\"float Pz\" [ 1 2\nWorldEnd", "t.pbrt:2: expected a value or ']' in parameter \"float Pz\""},
      {"\"float Pz\" [ 1 [ 2 ]", "expected a value or ']'"},
      {"\"spectrum s\" [400 \"x.spd\"]", "expects numbers, found string"},
  };
  for (const BadCase& c : cases) {
    const std::string msg = paramError(c.text);
    EXPECT_NE(msg.find(c.message), std::string::npos) << "input: " << c.text << "\nmessage: " << msg;
  }
}

TEST(PbrtLexer, MissingFile) {
  const std::string msg = errorOf([] { Lexer::fromFile("/nonexistent/x.pbrt"); });
  EXPECT_NE(msg.find("/nonexistent/x.pbrt: cannot open file"), std::string::npos) << msg;
}

// fromFile maps a regular file; a directory and an empty file take the read path, with its messages.
TEST(PbrtLexer, FromFileAsFromText) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "hfe_lexer_from_file";
  std::filesystem::create_directories(dir);
  const std::string text = "Shape \"heightfield\" \"float Pz\" [ 1 -2.5\r\n3e-2 ]\n";
  std::ofstream(dir / "a.pbrt", std::ios::binary) << text;
  std::ofstream(dir / "empty.pbrt", std::ios::binary).flush();
  Lexer fromText(text, "a.pbrt"), fromFile = Lexer::fromFile((dir / "a.pbrt").string());
  const std::vector<Token> a = tokens(fromText), b = tokens(fromFile);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].kind, b[k].kind);
    EXPECT_EQ(a[k].text, b[k].text);
    EXPECT_EQ(a[k].number, b[k].number);
    EXPECT_EQ(a[k].line, b[k].line);
  }
  Lexer moved = std::move(fromFile);  // the mapping moves with it; the views stay valid
  EXPECT_EQ(b[1].text, "heightfield");
  Lexer empty = Lexer::fromFile((dir / "empty.pbrt").string());
  EXPECT_EQ(empty.next().kind, TokenKind::End);
  const std::string msg = errorOf([&] { Lexer::fromFile(dir.string()); });
  EXPECT_NE(msg.find(": is a directory, not a file"), std::string::npos) << msg;
  std::filesystem::remove_all(dir);
}

// The CS348B files, against an independent reading: whitespace-split words after the '[' of "float Pz".
static std::vector<double> naivePz(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = all.find("\"float Pz\"");
  std::istringstream words(all.substr(all.find('[', at) + 1));
  std::vector<double> out;
  std::string w;
  while (words >> w && w != "]") out.push_back(std::strtod(w.c_str(), nullptr));
  return out;
}

TEST(PbrtLexer, CS348BLand) {
  HFE_REQUIRE_SHARED(path, "scenes/cs348b/land.pbrt");
  Lexer lex = Lexer::fromFile(path.string());
  EXPECT_EQ(lex.next().text, "Shape");
  EXPECT_EQ(lex.expectString(), "heightfield");
  const auto p = parseParams(lex);
  EXPECT_EQ(lex.peek().kind, TokenKind::End);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(findParam(p, "nu")->numbers, std::vector<double>{64});
  EXPECT_EQ(findParam(p, "nv")->numbers, std::vector<double>{64});
  EXPECT_EQ(findParam(p, "Pz")->numbers, naivePz(path));
  EXPECT_EQ(findParam(p, "Pz")->numbers.size(), 4096u);
}

TEST(PbrtLexer, CS348BCrlf) {
  HFE_REQUIRE_SHARED(path, "scenes/cs348b/hf4x4.pbrt");
  Lexer lex = Lexer::fromFile(path.string());
  lex.next();
  lex.next();
  const auto p = parseParams(lex);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[2].line, 1);
  EXPECT_EQ(p[2].numbers, naivePz(path));
  EXPECT_EQ(p[2].numbers.size(), 16u);
  EXPECT_EQ(lex.peek().kind, TokenKind::End);
  EXPECT_EQ(lex.peek().line, 8);  // seven CRLF-ended lines
}

// Every scene of the set tokenizes and its directives' parameter lists parse.
TEST(PbrtLexer, CS348BScenesParse) {
  HFE_REQUIRE_SHARED(dir, "scenes/cs348b");
  int shapes = 0, shapeWords = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".pbrt") continue;
    std::ifstream in(entry.path());
    for (std::string w; in >> w;) shapeWords += w == "Shape";
    Lexer lex = Lexer::fromFile(entry.path().string());
    while (lex.peek().kind != TokenKind::End) {
      const Token d = lex.expect(TokenKind::Identifier);
      // Leading arguments: numbers (Translate, LookAt), or strings that are not "type name" declarations.
      while (lex.peek().kind == TokenKind::Number) lex.next();
      while (lex.peek().kind == TokenKind::String && lex.peek().text.find(' ') == std::string_view::npos) lex.next();
      parseParams(lex);
      shapes += d.text == "Shape";
    }
  }
  EXPECT_EQ(shapes, shapeWords);
  EXPECT_GT(shapes, 0);
}
