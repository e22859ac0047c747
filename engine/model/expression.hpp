#pragma once
// Parameter expressions of the model file: arithmetic on named parameters, e.g. a hardpoint's
// coordinate "$track / 2 + $arm_length" or "-$lower_ball_y", evaluated in the model's scalar type
// so that automatic differentiation carries the dependency on every parameter it names.
//
// Grammar (docs/model-format.md, "Parameter expressions"):
//   expr   := term { ("+" | "-") term }
//   term   := unary { ("*" | "/") unary }
//   unary  := ("-" | "+") unary | power
//   power  := atom [ "^" unary ]          exponent: a constant (it may be an expression of numbers)
//   atom   := number | "$" name | "pi" | function "(" expr [ "," expr ] ")" | "(" expr ")"
//   function: sqrt sin cos tan asin acos atan abs (one argument), atan2 hypot (two)
// Angles are in radians. A parse error names the character position (from 1) and what was found.
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <functional>
#include <vector>

#include <cmath>

namespace camber {

struct Expr {
  enum class Op : unsigned char {
    Const, Param, Neg, Add, Sub, Mul, Div, Pow, Sqrt, Sin, Cos, Tan, Asin, Acos, Atan, Abs, Atan2, Hypot
  };
  Op op = Op::Const;
  double c = 0.0;  // Const: the value; Pow: the (constant) exponent
  int param = -1;  // Param: index into Model::parameters
  std::shared_ptr<const Expr> a, b;
};
using ExprPtr = std::shared_ptr<const Expr>;

class ExpressionError : public std::runtime_error {
 public:
  ExpressionError(size_t position, const std::string& what) : std::runtime_error(what), position_(position) {}
  size_t position() const { return position_; }  // 1-based character position in the text
 private:
  size_t position_;
};

// Parses `text`; `lookup` maps a parameter name to its index (or -1: unknown, an error).
ExprPtr parseExpression(std::string_view text, const std::function<int(const std::string&)>& lookup);

// Builders (constant folding where both operands are constants).
ExprPtr exprConst(double v);
ExprPtr exprParam(int index);
ExprPtr exprUnary(Expr::Op op, ExprPtr a);
ExprPtr exprBinary(Expr::Op op, ExprPtr a, ExprPtr b);

// The indices of the parameters an expression depends on (sorted, unique).
std::vector<int> expressionParameters(const Expr& e);
// Whether it is a constant (no parameter).
bool isConstant(const Expr& e);

// The expression as text that parses back to the same value (for messages and saved files).
std::string toString(const Expr& e, const std::function<std::string(int)>& name);

// Value in scalar S given the parameter values (double, adouble, adtl::adouble, camber::Fwd).
template <class S>
S evaluate(const Expr& e, const std::vector<S>& params) {
  using std::fabs;
  using std::acos;
  using std::asin;
  using std::atan;
  using std::atan2;
  using std::cos;
  using std::pow;
  using std::sin;
  using std::sqrt;
  using std::tan;
  switch (e.op) {
    case Expr::Op::Const: return S(e.c);
    case Expr::Op::Param: return params[static_cast<size_t>(e.param)];
    default: break;
  }
  const S x = evaluate(*e.a, params);
  switch (e.op) {
    case Expr::Op::Neg: return S(-x);
    case Expr::Op::Sqrt: return S(sqrt(x));
    case Expr::Op::Sin: return S(sin(x));
    case Expr::Op::Cos: return S(cos(x));
    case Expr::Op::Tan: return S(tan(x));
    case Expr::Op::Asin: return S(asin(x));
    case Expr::Op::Acos: return S(acos(x));
    case Expr::Op::Atan: return S(atan(x));
    case Expr::Op::Abs: return S(fabs(x));
    case Expr::Op::Pow: {
      if (e.c == 2.0) return S(x * x);
      return S(pow(x, e.c));
    }
    default: break;
  }
  const S y = evaluate(*e.b, params);
  switch (e.op) {
    case Expr::Op::Add: return S(x + y);
    case Expr::Op::Sub: return S(x - y);
    case Expr::Op::Mul: return S(x * y);
    case Expr::Op::Div: return S(x / y);
    case Expr::Op::Atan2: return S(atan2(x, y));
    case Expr::Op::Hypot: return S(sqrt(x * x + y * y));
    default: break;
  }
  throw std::logic_error("expression: unknown operation");
}

}  // namespace camber
