#include "engine/model/expression.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <sstream>

namespace camber {

ExprPtr exprConst(double v) {
  auto e = std::make_shared<Expr>();
  e->op = Expr::Op::Const;
  e->c = v;
  return e;
}

ExprPtr exprParam(int index) {
  auto e = std::make_shared<Expr>();
  e->op = Expr::Op::Param;
  e->param = index;
  return e;
}

ExprPtr exprUnary(Expr::Op op, ExprPtr a) {
  auto e = std::make_shared<Expr>();
  e->op = op;
  e->a = std::move(a);
  if (e->a->op == Expr::Op::Const) return exprConst(evaluate<double>(*e, {}));
  return e;
}

ExprPtr exprBinary(Expr::Op op, ExprPtr a, ExprPtr b) {
  auto e = std::make_shared<Expr>();
  e->op = op;
  e->a = std::move(a);
  e->b = std::move(b);
  if (e->a->op == Expr::Op::Const && e->b->op == Expr::Op::Const) return exprConst(evaluate<double>(*e, {}));
  return e;
}

namespace {

// Concatenation without `"literal" + std::string` (GCC 12 reports a false -Wrestrict there).
std::string cat(std::initializer_list<std::string_view> parts) {
  std::string out;
  for (std::string_view p : parts) out.append(p);
  return out;
}

void collect(const Expr& e, std::vector<int>& out) {
  if (e.op == Expr::Op::Param) out.push_back(e.param);
  if (e.a) collect(*e.a, out);
  if (e.b) collect(*e.b, out);
}

struct Function {
  const char* name;
  Expr::Op op;
  int args;
};
constexpr Function kFunctions[] = {
    {"sqrt", Expr::Op::Sqrt, 1}, {"sin", Expr::Op::Sin, 1},     {"cos", Expr::Op::Cos, 1},
    {"tan", Expr::Op::Tan, 1},   {"asin", Expr::Op::Asin, 1},   {"acos", Expr::Op::Acos, 1},
    {"atan", Expr::Op::Atan, 1}, {"abs", Expr::Op::Abs, 1},     {"atan2", Expr::Op::Atan2, 2},
    {"hypot", Expr::Op::Hypot, 2}};

// Recursive descent over the grammar of expression.hpp.
class Parser {
 public:
  Parser(std::string_view s, const std::function<int(const std::string&)>& lookup) : s_(s), lookup_(lookup) {}

  ExprPtr parse() {
    skip();
    if (i_ == s_.size()) fail("an empty expression");
    ExprPtr e = expr();
    skip();
    if (i_ != s_.size()) fail(cat({"expected an operator (+ - * / ^) or the end, found ", found()}));
    return e;
  }

 private:
  std::string_view s_;
  const std::function<int(const std::string&)>& lookup_;
  size_t i_ = 0;
  int depth_ = 0;
  int ops_ = 0;  // operations so far: a long chain (a + a + ...) is a deep tree without nesting

  void op() {
    if (++ops_ > 1000) fail("the expression is too long (more than 1000 operations)");
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw ExpressionError(i_ + 1, "at character " + std::to_string(i_ + 1) + ": " + what);
  }
  void skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool eat(char c) {
    skip();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  std::string found() const {
    return i_ < s_.size() ? cat({"\"", s_.substr(i_, 1), "\""}) : std::string("the end of the expression");
  }
  static bool nameChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

  ExprPtr expr() {
    if (++depth_ > 200) fail("the expression is nested too deeply");
    ExprPtr e = term();
    for (;;) {
      if (eat('+')) op(), e = exprBinary(Expr::Op::Add, e, term());
      else if (eat('-')) op(), e = exprBinary(Expr::Op::Sub, e, term());
      else break;
    }
    --depth_;
    return e;
  }
  ExprPtr term() {
    ExprPtr e = unary();
    for (;;) {
      if (eat('*')) op(), e = exprBinary(Expr::Op::Mul, e, unary());
      else if (eat('/')) op(), e = exprBinary(Expr::Op::Div, e, unary());
      else break;
    }
    return e;
  }
  ExprPtr unary() {
    if (++depth_ > 200) fail("the expression is nested too deeply");
    ExprPtr e;
    if (eat('-')) op(), e = exprUnary(Expr::Op::Neg, unary());
    else if (eat('+')) e = unary();
    else e = power();
    --depth_;
    return e;
  }
  ExprPtr power() {
    ExprPtr base = atom();
    if (!eat('^')) return base;
    op();
    skip();
    const size_t at = i_;
    ExprPtr ex = unary();
    if (ex->op != Expr::Op::Const) {
      i_ = at;
      fail("the exponent of ^ must be a constant (it may not depend on a parameter)");
    }
    auto e = std::make_shared<Expr>();
    e->op = Expr::Op::Pow;
    e->c = ex->c;
    e->a = base;
    if (base->op == Expr::Op::Const) return exprConst(evaluate<double>(*e, {}));
    return e;
  }
  ExprPtr atom() {
    skip();
    if (i_ == s_.size()) fail("expected a number, a parameter \"$name\", a function or \"(\", found the end of the expression");
    const char c = s_[i_];
    if (eat('(')) {
      ExprPtr e = expr();
      if (!eat(')')) fail("expected \")\", found " + found());
      return e;
    }
    if (c == '$') {
      ++i_;
      const size_t b = i_;
      while (i_ < s_.size() && nameChar(s_[i_])) ++i_;
      const std::string name(s_.substr(b, i_ - b));
      if (name.empty()) fail("expected a parameter name after \"$\"");
      const int p = lookup_(name);
      if (p < 0) {
        i_ = b - 1;
        fail("unknown parameter \"" + name + "\" (declare it under /parameters)");
      }
      return exprParam(p);
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      const std::string rest(s_.substr(i_));
      char* end = nullptr;
      const double v = std::strtod(rest.c_str(), &end);
      if (end == rest.c_str()) fail("expected a number, found " + found());
      i_ += static_cast<size_t>(end - rest.c_str());
      if (!std::isfinite(v)) fail("the number is out of range");
      return exprConst(v);
    }
    if (std::isalpha(static_cast<unsigned char>(c))) {
      const size_t b = i_;
      while (i_ < s_.size() && nameChar(s_[i_])) ++i_;
      const std::string name(s_.substr(b, i_ - b));
      if (name == "pi") return exprConst(3.14159265358979323846);
      for (const Function& f : kFunctions) {
        if (name != f.name) continue;
        op();
        if (!eat('(')) fail("expected \"(\" after the function " + name + ", found " + found());
        ExprPtr a = expr();
        if (f.args == 2) {
          if (!eat(',')) fail("the function " + name + " takes two arguments: expected \",\", found " + found());
          ExprPtr b2 = expr();
          if (!eat(')')) fail("expected \")\", found " + found());
          return exprBinary(f.op, a, b2);
        }
        if (!eat(')')) fail("expected \")\" (the function " + name + " takes one argument), found " + found());
        return exprUnary(f.op, a);
      }
      i_ = b;
      fail("unknown name \"" + name + "\" (parameters are written \"$" + name +
           "\"; functions: sqrt sin cos tan asin acos atan abs atan2 hypot; constant: pi)");
    }
    fail("expected a number, a parameter \"$name\", a function or \"(\", found " + found());
  }
};

int precedence(Expr::Op op) {
  switch (op) {
    case Expr::Op::Add: case Expr::Op::Sub: return 1;
    case Expr::Op::Mul: case Expr::Op::Div: return 2;
    case Expr::Op::Neg: return 3;
    case Expr::Op::Pow: return 4;
    default: return 5;
  }
}

}  // namespace

ExprPtr parseExpression(std::string_view text, const std::function<int(const std::string&)>& lookup) {
  return Parser(text, lookup).parse();
}

std::vector<int> expressionParameters(const Expr& e) {
  std::vector<int> out;
  collect(e, out);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

bool isConstant(const Expr& e) { return expressionParameters(e).empty(); }

std::string toString(const Expr& e, const std::function<std::string(int)>& name) {
  auto sub = [&](const Expr& x, int prec, bool right) {
    std::string s = toString(x, name);
    const int px = precedence(x.op);
    if (px < prec || (right && px == prec && prec < 4)) s = cat({"(", s, ")"});
    return s;
  };
  auto number = [](double v) {
    std::ostringstream o;
    o.precision(17);
    o << v;
    return v < 0 ? cat({"(", o.str(), ")"}) : o.str();
  };
  switch (e.op) {
    case Expr::Op::Const: return number(e.c);
    case Expr::Op::Param: return cat({"$", name(e.param)});
    case Expr::Op::Neg: return cat({"-", sub(*e.a, 3, false)});
    case Expr::Op::Add: return cat({sub(*e.a, 1, false), " + ", sub(*e.b, 1, true)});
    case Expr::Op::Sub: return cat({sub(*e.a, 1, false), " - ", sub(*e.b, 1, true)});
    case Expr::Op::Mul: return cat({sub(*e.a, 2, false), " * ", sub(*e.b, 2, true)});
    case Expr::Op::Div: return cat({sub(*e.a, 2, false), " / ", sub(*e.b, 2, true)});
    case Expr::Op::Pow: return cat({sub(*e.a, 5, false), "^", number(e.c)});
    default: break;
  }
  for (const Function& f : kFunctions)
    if (f.op == e.op)
      return cat({f.name, "(", toString(*e.a, name), f.args == 2 ? ", " : "", f.args == 2 ? toString(*e.b, name) : "", ")"});
  return "?";
}

}  // namespace camber
