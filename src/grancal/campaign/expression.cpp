#include "grancal/campaign/expression.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "grancal/core/error.hpp"

namespace grancal::campaign {

struct Expression::Node {
  enum class Kind { number, variable, negate, add, subtract, multiply, divide, power, call };
  Kind kind = Kind::number;
  double value = 0.0;
  std::string name;
  std::vector<std::unique_ptr<Node>> args;
};

namespace {

using Node = Expression::Node;
using NodePtr = std::unique_ptr<Node>;

const std::vector<std::string>& function_names() {
  static const std::vector<std::string> names{"sqrt", "exp", "log", "tanh", "sin", "cos", "abs", "min", "max"};
  return names;
}

bool is_function(const std::string& name) {
  const auto& f = function_names();
  return std::find(f.begin(), f.end(), name) != f.end();
}

NodePtr make(Node::Kind kind, NodePtr a, NodePtr b) {
  auto n = std::make_unique<Node>();
  n->kind = kind;
  n->args.push_back(std::move(a));
  if (b) n->args.push_back(std::move(b));
  return n;
}

class Parser {
 public:
  Parser(const std::string& text, const std::vector<std::string>& variables) : text_(text), variables_(variables) {}

  NodePtr parse() {
    NodePtr root = sum();
    skip_space();
    if (pos_ != text_.size()) fail("unexpected '" + std::string(1, text_[pos_]) + "'");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw ParameterError("synthetic angle formula", "'" + text_ + "': " + what + " at character " + std::to_string(pos_ + 1));
  }
  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  bool accept(char c) {
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  NodePtr sum() {
    NodePtr left = product();
    for (;;) {
      if (accept('+')) left = make(Node::Kind::add, std::move(left), product());
      else if (accept('-')) left = make(Node::Kind::subtract, std::move(left), product());
      else return left;
    }
  }
  NodePtr product() {
    NodePtr left = power();
    for (;;) {
      if (accept('*')) left = make(Node::Kind::multiply, std::move(left), power());
      else if (accept('/')) left = make(Node::Kind::divide, std::move(left), power());
      else return left;
    }
  }
  NodePtr power() {
    NodePtr base = unary();
    if (accept('^')) return make(Node::Kind::power, std::move(base), power());
    return base;
  }
  NodePtr unary() {
    if (accept('-')) return make(Node::Kind::negate, unary(), nullptr);
    return primary();
  }
  NodePtr primary() {
    skip_space();
    if (pos_ >= text_.size()) fail("expected a number, a name or '('");
    if (accept('(')) {
      NodePtr inner = sum();
      if (!accept(')')) fail("expected ')'");
      return inner;
    }
    const char c = text_[pos_];
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return number();
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') return name();
    fail("expected a number, a name or '('");
  }
  NodePtr number() {
    std::size_t used = 0;
    auto n = std::make_unique<Node>();
    try {
      n->value = std::stod(text_.substr(pos_), &used);
    } catch (const std::exception&) {
      fail("bad number");
    }
    pos_ += used;
    return n;
  }
  NodePtr name() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) ++pos_;
    auto n = std::make_unique<Node>();
    n->name = text_.substr(start, pos_ - start);
    if (accept('(')) {
      if (!is_function(n->name)) fail("unknown function '" + n->name + "'");
      n->kind = Node::Kind::call;
      do n->args.push_back(sum());
      while (accept(','));
      if (!accept(')')) fail("expected ')'");
      const bool two = n->name == "min" || n->name == "max";
      if (n->args.size() != (two ? 2u : 1u)) fail("wrong number of arguments to '" + n->name + "'");
      return n;
    }
    if (std::find(variables_.begin(), variables_.end(), n->name) == variables_.end())
      fail("unknown name '" + n->name + "'");
    n->kind = Node::Kind::variable;
    return n;
  }

  const std::string& text_;
  const std::vector<std::string>& variables_;
  std::size_t pos_ = 0;
};

double call(const std::string& f, double a, double b) {
  if (f == "sqrt") return std::sqrt(a);
  if (f == "exp") return std::exp(a);
  if (f == "log") return std::log(a);
  if (f == "tanh") return std::tanh(a);
  if (f == "sin") return std::sin(a);
  if (f == "cos") return std::cos(a);
  if (f == "abs") return std::abs(a);
  if (f == "min") return std::min(a, b);
  return std::max(a, b);
}

double eval(const Node& n, const std::map<std::string, double>& values) {
  auto arg = [&](std::size_t i) { return eval(*n.args[i], values); };
  switch (n.kind) {
    case Node::Kind::number: return n.value;
    case Node::Kind::variable: {
      auto it = values.find(n.name);
      if (it == values.end()) throw ParameterError(n.name, "no value given for formula variable");
      return it->second;
    }
    case Node::Kind::negate: return -arg(0);
    case Node::Kind::add: return arg(0) + arg(1);
    case Node::Kind::subtract: return arg(0) - arg(1);
    case Node::Kind::multiply: return arg(0) * arg(1);
    case Node::Kind::divide: return arg(0) / arg(1);
    case Node::Kind::power: return std::pow(arg(0), arg(1));
    case Node::Kind::call: return call(n.name, arg(0), n.args.size() > 1 ? arg(1) : 0.0);
  }
  return 0.0;
}

}  // namespace

Expression::Expression(const std::string& text, const std::vector<std::string>& variables)
    : text_(text), root_(Parser(text_, variables).parse()) {}
Expression::~Expression() = default;
Expression::Expression(Expression&&) noexcept = default;
Expression& Expression::operator=(Expression&&) noexcept = default;

double Expression::evaluate(const std::map<std::string, double>& values) const { return eval(*root_, values); }

}  // namespace grancal::campaign
