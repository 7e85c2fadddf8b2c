#pragma once
// A small arithmetic expression, used by the synthetic experiment to give the "measured"
// angle as a formula of the parameters and the drum speed, e.g.
//   "22 + 14*tanh(3*static) + 4*rolling + 0.08*rpm"
// Grammar: sum := product (('+'|'-') product)*; product := power (('*'|'/') power)*;
// power := unary ('^' power)?; unary := '-' unary | primary;
// primary := number | name | name '(' sum (',' sum)* ')' | '(' sum ')'.
// Functions: sqrt exp log tanh sin cos abs min max.
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace grancal::campaign {

class Expression {
 public:
  // Parses text; throws grancal::ParameterError naming the position of a syntax error.
  // Every name that is not a function must be in `variables`.
  Expression(const std::string& text, const std::vector<std::string>& variables);
  ~Expression();
  Expression(Expression&&) noexcept;
  Expression& operator=(Expression&&) noexcept;

  // values are keyed by variable name; a missing variable throws ParameterError.
  double evaluate(const std::map<std::string, double>& values) const;
  const std::string& text() const { return text_; }

  struct Node;

 private:
  std::string text_;
  std::unique_ptr<Node> root_;
};

}  // namespace grancal::campaign
