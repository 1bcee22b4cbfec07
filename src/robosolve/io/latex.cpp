#include "robosolve/io/latex.hpp"

#include "robosolve/core/text.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <set>

#include <fmt/format.h>

namespace robosolve::io {
namespace {

bool alpha(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; }
bool digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }
bool alnum(char c) { return alpha(c) || digit(c); }

// ------------------------------------------------------------------------------------------- tokens
enum class Tok { Space, Word, Number, Op, Open, Close, Punct, Quote, Other };
struct Token {
  Tok kind;
  std::string s;
};

// A word: letters, digits, _, a braced subscript (J_{phi+elbow}), ",x" inside a subscript (K_P,1),
// ".x" between letters (a_t.q) and a trailing prime (t').
size_t wordEnd(const std::string& s, size_t i) {
  bool sub = false;
  while (i < s.size()) {
    char c = s[i];
    if (alnum(c)) {
      ++i;
    } else if (c == '_' && i + 1 < s.size() && s[i + 1] == '{') {
      size_t depth = 0, j = i + 1;
      for (; j < s.size(); ++j) {
        depth += s[j] == '{' ? 1 : s[j] == '}' ? -1 : 0;
        if (depth == 0) break;
      }
      if (j >= s.size()) return i;
      i = j + 1;
      sub = true;
    } else if (c == '_' && i + 1 < s.size() && alnum(s[i + 1])) {
      ++i;
      sub = true;
    } else if ((c == ',' && sub) || c == '.') {
      if (i + 1 < s.size() && alnum(s[i + 1]) && alnum(s[i - 1]) && (c == '.' ? alpha(s[i + 1]) : true))
        ++i;
      else
        break;
    } else if (c == '\'') {
      ++i;
    } else {
      break;
    }
  }
  return i;
}

size_t numberEnd(const std::string& s, size_t i) {
  while (i < s.size() && digit(s[i])) ++i;
  if (i + 1 < s.size() && s[i] == '.' && digit(s[i + 1])) {
    ++i;
    while (i < s.size() && digit(s[i])) ++i;
  }
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    size_t j = i + 1;
    if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
    if (j < s.size() && digit(s[j])) {
      while (j < s.size() && digit(s[j])) ++j;
      i = j;
    }
  }
  return i;
}

std::vector<Token> lex(const std::string& s) {
  std::vector<Token> out;
  for (size_t i = 0; i < s.size();) {
    char c = s[i];
    size_t j = i + 1;
    Tok kind = Tok::Other;
    if (std::isspace(static_cast<unsigned char>(c))) {
      while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j]))) ++j;
      out.push_back({Tok::Space, " "});
      i = j;
      continue;
    }
    if (alpha(c)) {
      j = wordEnd(s, i);
      kind = Tok::Word;
    } else if (digit(c)) {
      j = numberEnd(s, i);
      kind = Tok::Number;
      size_t k = j;
      while (k < s.size() && (s[k] == 'R' || s[k] == 'P')) ++k;
      if (k > j && (k == s.size() || !alnum(s[k]))) j = k, kind = Tok::Word;  // 4R, 11R: a robot
    } else if (s.compare(i, 3, "...") == 0) {
      j = i + 3;
      kind = Tok::Op;
    } else if (s.compare(i, 2, ">=") == 0 || s.compare(i, 2, "<=") == 0 || s.compare(i, 2, "||") == 0 ||
               s.compare(i, 2, "..") == 0 || s.compare(i, 2, "->") == 0 || s.compare(i, 2, "!=") == 0) {
      j = i + 2;
      kind = Tok::Op;
    } else if (std::string("|=+-*/^<>").find(c) != std::string::npos) {
      kind = Tok::Op;
    } else if (c == '(' || c == '[' || c == '{') {
      kind = Tok::Open;
    } else if (c == ')' || c == ']' || c == '}') {
      kind = Tok::Close;
    } else if (std::string(",;:.?!").find(c) != std::string::npos) {
      kind = Tok::Punct;
    } else if (c == '"') {
      kind = Tok::Quote;
    } else if (static_cast<unsigned char>(c) >= 0x80) {
      while (j < s.size() && (static_cast<unsigned char>(s[j]) & 0xC0) == 0x80) ++j;  // one UTF-8 character
    }
    out.push_back({kind, s.substr(i, j - i)});
    i = j;
  }
  return out;
}

// ------------------------------------------------------------------------------------- vocabulary
const std::set<std::string>& greek() {
  static const std::set<std::string> g = {
      "alpha", "beta", "gamma", "delta", "epsilon", "zeta",  "eta",   "theta", "iota",  "kappa",
      "lambda", "mu",  "nu",    "xi",    "pi",      "rho",   "sigma", "tau",   "phi",   "chi",
      "psi",   "omega", "Gamma", "Delta", "Theta",  "Lambda", "Xi",   "Pi",    "Sigma", "Phi",
      "Psi",   "Omega"};
  return g;
}
bool isGreek(const std::string& w) { return greek().count(w) > 0; }

// Operators written upright: \max, \operatorname{sign}.
std::string operatorName(const std::string& w) {
  static const std::set<std::string> builtin = {"max", "min", "det", "cos", "sin", "tan", "exp", "log", "sup", "inf"};
  static const std::set<std::string> named = {"sign", "adj", "diag", "dls", "sgn", "atan2"};
  if (builtin.count(w)) return "\\" + w;
  if (named.count(w)) return "\\operatorname{" + w + "}";
  if (w == "sum") return "\\sum";
  return "";
}

// qdot, Jdot, thetadot, qddot: a one-letter (or Greek) name with a dot or two on top.
bool dotted(const std::string& w, std::string& stem, bool& twice) {
  for (const char* suffix : {"ddot", "dot"}) {
    std::string sfx = suffix;
    if (w.size() > sfx.size() && w.compare(w.size() - sfx.size(), sfx.size(), sfx) == 0) {
      stem = w.substr(0, w.size() - sfx.size());
      twice = sfx == "ddot";
      return stem.size() == 1 || isGreek(stem);
    }
  }
  return false;
}

// Short names robosolve's notes use for its own symbols: stem and subscript.
bool shortName(const std::string& w, std::string& stem, std::string& sub) {
  static const std::vector<std::array<const char*, 3>> table = {
      {"qd", "q", "d"}, {"qdn", "q", "d,n"}, {"kp", "k", "P"}, {"mp", "m", "p"}, {"Fv", "F", "v"},
      {"Fc", "F", "c"}, {"qdd", "\\ddot{q}", ""}, {"dqr", "\\dot{q}", "r"}, {"ddqr", "\\ddot{q}", "r"},
      {"ddq", "\\ddot{q}", ""}, {"dq", "\\dot{q}", ""}};
  for (const auto& [name, st, sb] : table)
    if (w == name) {
      stem = st;
      sub = sb;
      return true;
    }
  return false;
}

// Short English words: prose, not products of italic letters (a longer word is prose unless it is mathematics).
bool shortEnglishWord(const std::string& w) {
  static const std::set<std::string> words = {"of", "in", "at", "is", "to", "by", "on", "be", "no", "or", "an",
                                              "as", "if", "it", "up", "so", "we", "do", "DH", "vs", "On", "At",
                                              "In", "If", "No", "By", "To", "Is", "An", "As", "Or", "It",
                                              "none", "yes", "all", "any", "one", "two", "the", "and", "not",
                                              "max", "min"};
  return words.count(w) > 0;
}

bool isMathWordName(const std::string& w) {
  std::string stem, sub;
  bool twice = false;
  return isGreek(w) || !operatorName(w).empty() || w == "pinv" || w == "sqrt" || dotted(w, stem, twice) ||
         shortName(w, stem, sub);
}

bool isProseWord(const std::string& w) {
  if (digit(w[0])) return true;                                                      // 4R
  if (size_t a = w.find('\''); a != std::string::npos && a + 1 < w.size() && alpha(w[a + 1]))
    return isProseWord(w.substr(0, a));                                              // the case's
  if (w.size() == 2 && std::isupper(static_cast<unsigned char>(w[0])) && std::isupper(static_cast<unsigned char>(w[1])))
    return true;                                                                     // PD, DH
  if (w.size() >= 2 && w.find_first_not_of("RP") == std::string::npos) return true;  // RR, RPR joints
  if (w.find('.') != std::string::npos) return isProseWord(w.substr(0, w.find('.')));  // values.vdot_d
  if (w.find_first_of("_{'") != std::string::npos) return false;
  size_t letters = 0;
  while (letters < w.size() && alpha(w[letters])) ++letters;
  std::string stem = w.substr(0, letters);
  if (letters < w.size()) return stem.size() >= 4 && !isMathWordName(stem);  // dopri5, not alpha2 or dc1
  if (isMathWordName(w)) return false;
  return w.size() >= 3 || shortEnglishWord(w);
}

// --------------------------------------------------------------------------------- text mode
std::string latexLetters(const std::string& s);  // below, with the letters it knows

std::string escapeText(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '\\': out += "\\textbackslash{}"; break;
      case '{': out += "\\{"; break;
      case '}': out += "\\}"; break;
      case '$': out += "\\$"; break;
      case '&': out += "\\&"; break;
      case '#': out += "\\#"; break;
      case '%': out += "\\%"; break;
      case '_': out += "\\_"; break;
      case '^': out += "\\^{}"; break;
      case '~': out += "\\~{}"; break;
      case '<': out += "$<$"; break;   // OT1 has no < > | in text: the math ones
      case '>': out += "$>$"; break;
      case '|': out += "$|$"; break;
      default: out += c;
    }
  }
  return out;
}

// ------------------------------------------------------------------------------------ math mode
std::string subscriptTex(const std::string& sub);

std::string subscriptPart(const std::string& p) {
  if (p.empty() || digit(p[0])) return p;
  if (isGreek(p)) return "\\" + p;
  if (p == "min" || p == "max") return "\\" + p;
  if (p.size() >= 4) return "\\mathrm{" + p + "}";
  return p;
}

// phi+elbow -> \phi+\mathrm{elbow}; P,min -> P,\min; max_i -> \max,i.
std::string subscriptTex(const std::string& sub) {
  std::string s = sub;
  if (s.size() >= 2 && s.front() == '{' && s.back() == '}') s = s.substr(1, s.size() - 2);
  std::string out, part;
  for (char c : s) {
    if (alnum(c)) {
      part += c;
      continue;
    }
    out += subscriptPart(part);
    part.clear();
    out += c == '_' ? ',' : c;
  }
  return out + subscriptPart(part);
}

std::string joinSub(const std::string& a, const std::string& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return a + "," + b;
}

// One identifier: q2 -> q_{2}, dc1 -> d_{c1}, qdot0 -> \dot{q}_{0}, K_P,1 -> K_{P,1}, J_y_dot -> \dot{J}_{y}.
std::string identifierTex(const std::string& word) {
  std::string w = word, prime;
  while (!w.empty() && w.back() == '\'') {
    prime += "'";
    w.pop_back();
  }
  if (size_t dot = w.find('.'); dot != std::string::npos)  // a_t.q: a dot product
    return identifierTex(w.substr(0, dot)) + " \\cdot " + identifierTex(w.substr(dot + 1)) + prime;
  bool overDot = false;
  if (w.size() > 4 && w.compare(w.size() - 4, 4, "_dot") == 0) {
    overDot = true;
    w = w.substr(0, w.size() - 4);
  }
  std::string name = w, sub;
  if (size_t u = w.find('_'); u != std::string::npos) {
    name = w.substr(0, u);
    sub = subscriptTex(w.substr(u + 1));
  }
  size_t cut = name.size();
  while (cut > 0 && digit(name[cut - 1])) --cut;
  std::string letters = name.substr(0, cut), digits = name.substr(cut);
  std::string stem, pre, dstem;
  bool twice = false;
  if (isGreek(letters)) {
    stem = "\\" + letters;
  } else if (std::string op = operatorName(letters); !op.empty()) {
    stem = op;
  } else if (!(letters == "dq" && digits.empty()) && shortName(letters, stem, pre)) {  // dq1 is a rate, dg/dq a derivative
  } else if (dotted(letters, dstem, twice)) {
    stem = std::string(twice ? "\\ddot{" : "\\dot{") + (isGreek(dstem) ? "\\" + dstem : dstem) + "}";
  } else if (!digits.empty() && letters.size() >= 2) {  // dc1 -> d_{c1}, as the symbols' TeX names
    stem = letters.substr(0, 1);
    pre = letters.substr(1) + digits;
    digits.clear();
  } else {
    stem = letters;
  }
  if (overDot) stem = "\\dot{" + stem + "}";
  std::string all = joinSub(joinSub(pre, digits), sub);
  return stem + (all.empty() ? "" : "_{" + all + "}") + prime;
}

// 1.58e-09 -> 1.58 \cdot 10^{-9}
std::string numberTex(const std::string& n) {
  size_t e = n.find_first_of("eE");
  if (e == std::string::npos) return n;
  std::string mant = n.substr(0, e), ex = n.substr(e + 1);
  std::string sign;
  if (!ex.empty() && (ex[0] == '+' || ex[0] == '-')) {
    if (ex[0] == '-') sign = "-";
    ex = ex.substr(1);
  }
  ex.erase(0, std::min(ex.find_first_not_of('0'), ex.size() - 1));
  std::string pow = "10^{" + sign + ex + "}";
  return mant == "1" ? pow : mant + " \\cdot " + pow;
}

struct MathWriter {
  const std::vector<Token>& t;

  size_t prevSolid(size_t i, size_t from) const {
    while (i > from && t[i - 1].kind == Tok::Space) --i;
    return i > from ? i - 1 : SIZE_MAX;
  }
  size_t nextSolid(size_t i, size_t to) const {
    ++i;
    while (i < to && t[i].kind == Tok::Space) ++i;
    return i < to ? i : SIZE_MAX;
  }
  size_t matching(size_t open, size_t to) const {
    int depth = 0;
    for (size_t k = open; k < to; ++k) {
      depth += t[k].kind == Tok::Open ? 1 : t[k].kind == Tok::Close ? -1 : 0;
      if (depth == 0) return k;
    }
    return SIZE_MAX;
  }

  // Tokens [from, to) as mathematics.
  std::string write(size_t from, size_t to) const {
    std::string out;
    int norms = 0;
    for (size_t k = from; k < to; ++k) norms += t[k].s == "||";
    bool pairNorms = norms % 2 == 0;
    int normsSeen = 0;
    auto kindAt = [&](size_t i) { return i == SIZE_MAX ? Tok::Space : t[i].kind; };
    for (size_t k = from; k < to; ++k) {
      const Token& tok = t[k];
      switch (tok.kind) {
        case Tok::Space: {
          // [E F]: the blocks of a bracketed matrix keep their space, which math mode would drop (J W is a product)
          const auto matrixName = [&](size_t i) {
            return t[i].kind == Tok::Word && t[i].s.size() == 1 && std::isupper(static_cast<unsigned char>(t[i].s[0]));
          };
          int brackets = 0;
          for (size_t i = from; i < k; ++i) brackets += t[i].s == "[" ? 1 : t[i].s == "]" ? -1 : 0;
          if (brackets > 0 && k > from && k + 1 < to && matrixName(k - 1) && matrixName(k + 1))
            out += "\\; ";
          else if (!out.empty() && out.back() != ' ')
            out += ' ';
          break;
        }
        case Tok::Word: {
          size_t nx = k + 1 < to && t[k + 1].kind == Tok::Open && t[k + 1].s == "(" ? k + 1 : SIZE_MAX;
          size_t close = nx == SIZE_MAX ? SIZE_MAX : matching(nx, to);
          if ((tok.s == "pinv" || tok.s == "pinv_W" || tok.s == "sqrt") && close != SIZE_MAX) {
            std::string inner = write(nx + 1, close);
            bool single = close == nx + 2 && t[nx + 1].kind == Tok::Word;
            if (tok.s == "sqrt")
              out += "\\sqrt{" + inner + "}";
            else if (tok.s == "pinv")
              out += (single ? inner : "(" + inner + ")") + "^{\\#}";
            else
              out += (single && t[nx + 1].s.find('_') == std::string::npos ? inner : "(" + inner + ")") + "_{W}^{\\#}";
            k = close;
            break;
          }
          size_t p = prevSolid(k, from), n = nextSolid(k, to);
          if (tok.s == "x" && kindAt(p) == Tok::Number && kindAt(n) == Tok::Number) {
            out += "\\times ";
          } else if (tok.s == "s" && kindAt(p) == Tok::Number && (n == SIZE_MAX || t[n].kind == Tok::Punct || t[n].kind == Tok::Close)) {
            out += "\\,\\mathrm{s}";  // seconds
          } else {
            out += identifierTex(tok.s);
          }
          break;
        }
        case Tok::Number:
          out += numberTex(tok.s);
          break;
        case Tok::Op:
          if (tok.s == ">=") out += "\\geq ";
          else if (tok.s == "<=") out += "\\leq ";
          else if (tok.s == "!=") out += "\\neq ";
          else if (tok.s == "->") out += "\\to ";
          else if (tok.s == ".." || tok.s == "...") out += "\\ldots ";
          else if (tok.s == "*") out += " ";
          else if (tok.s == "||") out += pairNorms ? (normsSeen++ % 2 == 0 ? "\\lVert " : "\\rVert ") : "\\| ";
          else if (tok.s == "^") {
            size_t n = k + 1;
            if (n < to && t[n].kind == Tok::Open) {
              size_t c = matching(n, to);
              if (c != SIZE_MAX) {
                out += "^{" + write(n + 1, c) + "}";
                k = c;
                break;
              }
            }
            std::string sign;
            if (n < to && t[n].s == "-") sign = "-", ++n;
            if (n < to && (t[n].kind == Tok::Word || t[n].kind == Tok::Number)) {
              out += "^{" + sign + (t[n].kind == Tok::Word ? identifierTex(t[n].s) : t[n].s) + "}";
              k = n;
            } else if (n < to && t[n].s == "#") {
              out += "^{\\#}";
              k = n;
            } else {
              out += "\\hat{}";
            }
          } else {
            out += tok.s;
          }
          break;
        case Tok::Open:
        case Tok::Close:
          out += tok.s == "{" ? "\\{" : tok.s == "}" ? "\\}" : tok.s;
          break;
        case Tok::Punct:
          out += tok.s;
          break;
        case Tok::Quote:
          out += "\\text{\"}";
          break;
        case Tok::Other:
          if (tok.s == "#") out += "^{\\#}";
          else if (tok.s == "~") out += "\\sim ";
          else if (tok.s == "\\") out += "\\backslash ";
          else if (tok.s == "%" || tok.s == "&" || tok.s == "$") out += "\\" + tok.s;
          else out += "\\text{" + latexLetters(escapeText(tok.s)) + "}";  // a letter outside ASCII, as in prose
          break;
      }
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out;
  }
};

// ------------------------------------------------------------------------------------ segmenting
enum class Role { Text, Math };

// Which tokens are mathematics: runs from a mathematical word or operator up to the next prose word,
// cut at ", " ";" ":" outside parentheses so that TeX can break the line between them.
std::vector<Role> roles(const std::vector<Token>& t) {
  const size_t n = t.size();
  enum class C { Prose, Math, Neutral };
  std::vector<C> cls(n, C::Neutral);
  bool quoted = false;  // "pg", "limits": the case's own words, literally
  for (size_t i = 0; i < n; ++i) {
    if (t[i].kind == Tok::Quote) quoted = !quoted;
    if (t[i].kind == Tok::Word) cls[i] = quoted || isProseWord(t[i].s) ? C::Prose : C::Math;
    if (t[i].kind == Tok::Op) cls[i] = C::Math;
  }
  // Slotine-Li, abs/rel, rad/s: a - or / between words without spaces continues the prose
  for (size_t i = 1; i + 1 < n; ++i)
    if (t[i].kind == Tok::Op && (t[i].s == "-" || t[i].s == "/") && cls[i - 1] == C::Prose &&
        t[i + 1].kind == Tok::Word) {
      cls[i] = C::Prose;
      cls[i + 1] = C::Prose;
    }
  // "a": the vector a next to mathematics, else the article
  auto solid = [&](size_t i, int step) {
    for (long k = static_cast<long>(i) + step; k >= 0 && k < static_cast<long>(n); k += step)
      if (t[k].kind != Tok::Space) return static_cast<size_t>(k);
    return SIZE_MAX;
  };
  for (size_t i = 0; i < n; ++i)
    if (t[i].kind == Tok::Word && t[i].s == "a") {
      size_t p = solid(i, -1), q = solid(i, +1);
      bool math = (p != SIZE_MAX && cls[p] == C::Math) || (q != SIZE_MAX && t[q].kind == Tok::Op && cls[q] == C::Math);
      cls[i] = math ? C::Math : C::Prose;
    }
  auto endsRun = [&](size_t i, int depth) {
    if (cls[i] == C::Prose || t[i].kind == Tok::Quote) return true;
    if (t[i].kind == Tok::Close && depth <= 0) return true;
    return t[i].kind == Tok::Punct && depth <= 0 && (i + 1 == n || t[i + 1].kind == Tok::Space || t[i].s != ".");
  };
  std::vector<Role> role(n, Role::Text);
  for (size_t i = 0; i < n;) {
    if (cls[i] != C::Math) {
      ++i;
      continue;
    }
    // start: an unclosed parenthesis before it (q = (pi/3, q2)), or the number before an operator (3 < 4)
    size_t start = i, open = SIZE_MAX;
    int back = 0;
    for (size_t k = i; k-- > 0;) {
      if (role[k] == Role::Math || cls[k] == C::Prose || t[k].kind == Tok::Quote ||
          (t[k].kind == Tok::Punct && back == 0 && t[k].s != ","))
        break;
      if (t[k].kind == Tok::Close) ++back;
      if (t[k].kind == Tok::Open && back-- == 0) {
        open = k;
        break;
      }
    }
    if (open != SIZE_MAX) {
      start = open;
    } else if (t[i].kind == Tok::Op || t[i].s == "x") {
      size_t p = solid(i, -1);
      if (p != SIZE_MAX && t[p].kind == Tok::Number && role[p] == Role::Text) start = p;
    }
    int depth = 0;
    size_t end = start;
    for (; end < n; ++end) {
      if (end >= i && endsRun(end, depth)) break;
      depth += t[end].kind == Tok::Open ? 1 : t[end].kind == Tok::Close ? -1 : 0;
    }
    // a parenthesis that closes in the prose after it is a remark, not part of the formula
    std::vector<size_t> opened;
    for (size_t k = start; k < end; ++k) {
      if (t[k].kind == Tok::Open) opened.push_back(k);
      if (t[k].kind == Tok::Close && !opened.empty()) opened.pop_back();
    }
    if (!opened.empty() && opened.front() > i + 1 && t[opened.front() - 1].kind == Tok::Space) end = opened.front() - 1;
    while (end > i + 1 && (t[end - 1].kind == Tok::Space || t[end - 1].kind == Tok::Open)) --end;
    for (size_t k = start; k < end; ++k) role[k] = Role::Math;
    i = end;
  }
  return role;
}

template <class TextFn, class MathFn>
std::string render(const std::string& ascii, TextFn text, MathFn math) {
  std::vector<Token> t = lex(ascii);
  std::vector<Role> role = roles(t);
  MathWriter mw{t};
  std::string out;
  bool openQuote = true;
  for (size_t i = 0; i < t.size();) {
    size_t j = i;
    while (j < t.size() && role[j] == role[i]) ++j;
    if (role[i] == Role::Math) {
      out += math(mw.write(i, j));
    } else {
      std::string seg;
      for (size_t k = i; k < j; ++k) {
        if (t[k].kind == Tok::Quote) {
          seg += openQuote ? "``" : "''";
          openQuote = !openQuote;
        } else {
          seg += escapeText(t[k].s);
        }
      }
      out += text(seg);
    }
    i = j;
  }
  return out;
}

// ------------------------------------------------------------------------------------------ width
struct Width {
  const std::string& s;
  size_t i = 0;

  std::string command() {
    size_t j = i + 1;
    if (j < s.size() && !alpha(s[j])) {
      i = j + 1;
      return s.substr(j, 1);
    }
    while (j < s.size() && alpha(s[j])) ++j;
    std::string c = s.substr(i + 1, j - i - 1);
    i = j;
    return c;
  }
  // one argument: {...} or a single character
  double argument(double scale, bool text) {
    while (i < s.size() && s[i] == ' ') ++i;
    if (i >= s.size()) return 0;
    if (s[i] == '{') {
      ++i;
      double w = run(scale, text, true);
      return w;
    }
    size_t save = i;
    double w = item(scale, text);
    if (i == save) ++i;
    return w;
  }
  double item(double scale, bool text) {
    char c = s[i];
    if (c == '\\') {
      std::string cmd = command();
      if (cmd == "frac") return std::max(argument(scale, text), argument(scale, text));
      if (cmd == "text" || cmd == "mathrm" || cmd == "operatorname") return argument(scale, true) + (cmd == "operatorname" ? 3 : 0);
      if (cmd == "dot" || cmd == "ddot" || cmd == "hat" || cmd == "mathit") return argument(scale, text);
      if (cmd == "sqrt") return 8 * scale + argument(scale, text);
      if (cmd == "left" || cmd == "right" || cmd == "bigl" || cmd == "bigr") return 0;
      if (cmd == "quad") return 10;
      if (cmd == "qquad") return 20;
      if (cmd == "," || cmd == ":" || cmd == ";" || cmd == " ") return 2.5;
      if (cmd == "geq" || cmd == "leq" || cmd == "neq" || cmd == "to" || cmd == "sim") return 13.4 * scale;
      if (cmd == "cdot" || cmd == "times") return 12 * scale;
      if (cmd == "ldots") return 13 * scale;
      if (cmd == "cos" || cmd == "sin" || cmd == "det" || cmd == "max" || cmd == "min" || cmd == "log" || cmd == "exp" || cmd == "tan")
        return (5.0 * static_cast<double>(cmd.size()) + 2) * scale;
      if (cmd == "sum") return 12 * scale;
      if (cmd == "lVert" || cmd == "rVert" || cmd == "|") return 5 * scale;
      return 6 * scale;  // \alpha, \#, \{
    }
    ++i;
    if (c == '{') return run(scale, text, true);
    if (c == '_' || c == '^') return argument(scale * 0.7, text);
    if (c == ' ') return text ? 3.3 : 0;
    if (text) return 5 * scale;
    if (c == '+' || c == '-') return scale < 1 ? 7.8 * scale : 12.2;
    if (c == '=' || c == '<' || c == '>') return scale < 1 ? 7.8 * scale : 13.4;
    if (c == ',' || c == ';') return 4.5 * scale;
    if (c == '(' || c == ')' || c == '[' || c == ']' || c == '|' || c == '.' || c == '\'') return 3.9 * scale;
    if (c == '&') return 0;
    return 5.7 * scale;
  }
  double run(double scale, bool text, bool group) {
    double w = 0;
    while (i < s.size()) {
      if (s[i] == '}') {
        ++i;
        if (group) return w;
        continue;
      }
      w += item(scale, text);
    }
    return w;
  }
};

}  // namespace

namespace {

// Text outside ASCII for pdflatex without extra packages: Greek letters as math symbols (a case named "Robot μ"),
// Latin-1 letters as utf8 inputenc reads them, anything else as its code point.
std::string latexLetters(const std::string& s) {
  static const char* const greek[] = {"alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta",
                                      "iota", "kappa", "lambda", "mu", "nu", "xi", "o", "pi", "rho", "varsigma",
                                      "sigma", "tau", "upsilon", "phi", "chi", "psi", "omega"};
  static const char* const greekUpper[] = {"A", "B", "\\Gamma", "\\Delta", "E", "Z", "H", "\\Theta", "I", "K",
                                           "\\Lambda", "M", "N", "\\Xi", "O", "\\Pi", "P", "", "\\Sigma", "T",
                                           "\\Upsilon", "\\Phi", "X", "\\Psi", "\\Omega"};
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    const std::size_t len = core::utf8Length(s, i);
    if (b < 0x80 || len < 2) {
      out += s[i++];
      continue;
    }
    unsigned cp = len == 2 ? (b & 0x1F) : len == 3 ? (b & 0x0F) : (b & 0x07);
    for (std::size_t k = 1; k < len; ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
    if (cp >= 0x3B1 && cp <= 0x3C9) {
      const std::string name = greek[cp - 0x3B1];
      out += name == "o" ? "o" : "\\ensuremath{\\" + name + "}";
    } else if (cp >= 0x391 && cp <= 0x3A9 && *greekUpper[cp - 0x391]) {
      const std::string name = greekUpper[cp - 0x391];
      out += name[0] == '\\' ? "\\ensuremath{" + name + "}" : name;
    } else if (cp == 0xD0 || cp == 0xF0 || cp == 0xDE || cp == 0xFE) {
      // Ð ð Þ þ exist in T1 fonts only (OT1, LaTeX's default, has no glyph: "\dh unavailable in encoding OT1")
      out += std::string("{\\fontencoding{T1}\\selectfont\\") + (cp == 0xD0 ? "DH" : cp == 0xF0 ? "dh" : cp == 0xDE ? "TH" : "th") + "}";
    } else if (cp >= 0xC0 && cp <= 0xFF && cp != 0xD7 && cp != 0xF7) {
      out += s.substr(i, len);  // é, ü, ñ: utf8 inputenc has them
    } else {
      out += fmt::format("[U+{:04X}]", cp);
    }
    i += len;
  }
  return out;
}

}  // namespace

std::string latexProse(const std::string& text) {
  // control characters as their one-line escapes (\n, \x01): nothing from a case ends a comment or a paragraph
  const std::string ascii = core::oneLine(text);
  return render(ascii, [](const std::string& s) { return latexLetters(s); },
                [](const std::string& m) {
                  // q = (1/10, ..., 1/10): a line may break after the commas of a formula in a paragraph
                  std::string out;
                  for (size_t i = 0; i < m.size(); ++i) out += m.compare(i, 2, ", ") == 0 ? ",\\allowbreak" : std::string(1, m[i]);
                  return "$" + out + "$";
                });
}

std::string latexValueText(const std::string& text) {
  // a case's option value on its own (method: pinv, pg, sns): a keyword, not a product of italic letters
  const bool keyword = text.size() >= 2 && text.size() <= 4 &&
                       std::all_of(text.begin(), text.end(), [](char ch) { return ch >= 'a' && ch <= 'z'; }) &&
                       !isGreek(text) && operatorName(text).empty() && !shortEnglishWord(text);
  return keyword ? "\\texttt{" + text + "}" : latexProse(text);
}

std::string latexMath(const std::string& ascii) {
  return render(
      ascii,
      [](const std::string& s) {
        if (s.find_first_not_of(' ') == std::string::npos) return std::string(" ");
        return "\\text{" + s + "}";
      },
      [](const std::string& m) { return m; });
}

double latexWidth(const std::string& tex) {
  Width w{tex};
  return w.run(1.0, false, false);
}

std::vector<std::string> latexTerms(const std::string& tex, std::vector<int>* depths) {
  std::vector<std::string> pieces;
  if (depths) depths->clear();
  int brace = 0, left = 0, paren = 0, cutDepth = 0;
  size_t begin = 0;
  for (size_t i = 0; i < tex.size(); ++i) {
    char c = tex[i];
    if (c == '\\') {
      if (tex.compare(i, 5, "\\left") == 0 && (i + 5 >= tex.size() || !alpha(tex[i + 5]))) ++left, i += 5;
      else if (tex.compare(i, 6, "\\right") == 0 && (i + 6 >= tex.size() || !alpha(tex[i + 6]))) --left, i += 6;
      else ++i;  // \{ \( and the first letter of a command
      continue;
    }
    if (c == '{') ++brace;
    if (c == '}') --brace;
    if (c == '(') ++paren;
    if (c == ')') --paren;
    if (c == ' ' && brace == 0 && left == 0 && i > begin && i + 2 < tex.size() && (tex[i + 1] == '+' || tex[i + 1] == '-') &&
        tex[i + 2] == ' ') {
      pieces.push_back(tex.substr(begin, i - begin));
      if (depths) depths->push_back(cutDepth);
      begin = i;
      cutDepth = paren;
    }
  }
  pieces.push_back(tex.substr(begin));
  if (depths) depths->push_back(cutDepth);
  return pieces;
}

namespace {

size_t groupEnd(const std::string& s, size_t open) {
  int depth = 0;
  for (size_t i = open; i < s.size(); ++i) {
    if (s[i] == '\\') {
      ++i;
      continue;
    }
    depth += s[i] == '{' ? 1 : s[i] == '}' ? -1 : 0;
    if (depth == 0) return i;
  }
  return std::string::npos;
}

// \frac{N}{D} with a numerator wider than the line -> \frac{1}{D} (N); \sqrt{X} -> (X)^{1/2}: so that
// the numerator's terms can go on separate lines (nothing inside braces can be broken).
std::string openWide(const std::string& tex, double width) {
  std::string out;
  int brace = 0;
  for (size_t i = 0; i < tex.size();) {
    bool frac = tex.compare(i, 6, "\\frac{") == 0, root = tex.compare(i, 6, "\\sqrt{") == 0;
    if (brace == 0 && (frac || root)) {
      size_t a = i + 5, aEnd = groupEnd(tex, a), next = aEnd + 1;
      std::string num = aEnd == std::string::npos ? "" : tex.substr(a + 1, aEnd - a - 1), den;
      if (frac && aEnd != std::string::npos && next < tex.size() && tex[next] == '{') {
        size_t dEnd = groupEnd(tex, next);
        if (dEnd != std::string::npos) den = tex.substr(next + 1, dEnd - next - 1), next = dEnd + 1;
      }
      bool wideDen = frac && latexWidth(den) > 0.6 * width;
      if (aEnd != std::string::npos && (root || !den.empty()) && (wideDen || latexWidth(num) > width)) {
        std::string inner = "(" + openWide(num, width) + ")";
        if (wideDen)  // N/D -> (N) (D)^{-1}
          out += (num == "1" ? "" : inner + " ") + "(" + openWide(den, width) + ")^{-1}";
        else
          out += frac ? "\\frac{1}{" + den + "} " + inner : inner + "^{1/2}";
        i = next;
        continue;
      }
    }
    if (tex[i] == '\\' && i + 1 < tex.size()) {
      out += tex.substr(i, 2);
      i += 2;
      continue;
    }
    brace += tex[i] == '{' ? 1 : tex[i] == '}' ? -1 : 0;
    out += tex[i++];
  }
  return out;
}

}  // namespace

std::vector<std::string> latexLines(const std::string& wide, double width) {
  std::vector<int> depth;
  const std::string tex = latexWidth(wide) > width ? openWide(wide, width) : wide;
  std::vector<std::string> pieces = latexTerms(tex, &depth);
  std::vector<double> w(pieces.size());
  for (size_t k = 0; k < pieces.size(); ++k) w[k] = latexWidth(pieces[k]);
  std::vector<std::string> lines;
  size_t first = 0;
  while (first < pieces.size()) {
    // as many pieces as fit; then prefer to cut at a top-level term if that keeps the line half full
    size_t last = first + 1;
    double used = w[first];
    while (last < pieces.size() && used + w[last] <= width) used += w[last++];
    if (last < pieces.size() && depth[last] > 0) {
      double upTo = w[first];
      size_t best = 0;
      for (size_t k = first + 1; k < last; ++k) {
        if (depth[k] == 0 && upTo >= 0.5 * width) best = k;
        upTo += w[k];
      }
      if (best) last = best;
    }
    std::string line;
    for (size_t k = first; k < last; ++k) line += pieces[k];
    size_t lead = line.find_first_not_of(' ');
    line = lead == std::string::npos ? "" : line.substr(lead);
    if (first > 0) line = "{}" + line;
    lines.push_back(line);
    first = last;
  }
  return lines;
}

}  // namespace robosolve::io
