#include "ptnsb/model/expression.hpp"

#include <muParser.h>

#include <cmath>
#include <mutex>
#include <numbers>
#include <string>

namespace ptnsb {

struct Expression::Impl {
  mu::Parser parser;
  // muparser binds variables by address: they live here, beside the parser, and never move.
  double t = 0;
  double i = 0;
  std::mutex lock;  // Expression::operator() only: Evaluators are one run's own

  // Parses `text` with t, i, pi and e defined; muparser's exceptions pass through.
  explicit Impl(const std::string& text) {
    parser.DefineConst("pi", std::numbers::pi);
    parser.DefineConst("e", std::numbers::e);
    parser.DefineVar("t", &t);
    parser.DefineVar("i", &i);
    parser.SetExpr(text);
    parser.Eval();  // parses now: syntax errors and unknown names surface at load time
    // muparser's comma operator: "1,2" is two results, of which Eval() keeps the last, so a typo
    // for a vector would be a silently different formula. One formula is one expression.
    if (parser.GetNumResults() > 1) {
      throw ExpressionError{"one formula is one expression, but ',' separates " +
                                std::to_string(parser.GetNumResults()) +
                                " here (a vector is a YAML list: [\"1\", \"2\"])",
                            top_level_comma(text)};
    }
  }

  // Where the first comma outside parentheses is (a function's arguments are inside them).
  static int top_level_comma(const std::string& text) {
    int depth = 0;
    for (std::size_t k = 0; k < text.size(); ++k) {
      if (text[k] == '(') ++depth;
      if (text[k] == ')') --depth;
      if (text[k] == ',' && depth == 0) return static_cast<int>(k);
    }
    return 0;
  }

  double evaluate(double time, double follower) {
    t = time;
    i = follower;
    try {
      return parser.Eval();
    } catch (const mu::Parser::exception_type&) {
      return std::nan("");  // reported by the non-finite check with the step and follower
    }
  }
};

Expression::Expression(std::string text) : text_(std::move(text)) {
  try {
    impl_ = std::make_unique<Impl>(text_);
    const auto& used = impl_->parser.GetUsedVar();
    depends_on_follower_ = used.count("i") != 0;
  } catch (const mu::Parser::exception_type& error) {
    if (error.GetCode() == mu::ecUNASSIGNABLE_TOKEN) {
      throw ExpressionError{"unknown name '" + error.GetToken() +
                                "' (a formula may use t, i, pi, e and muparser's functions)",
                            static_cast<int>(error.GetPos())};
    }
    throw ExpressionError{error.GetMsg(), static_cast<int>(error.GetPos())};
  }
}

Expression::~Expression() = default;
Expression::Expression(Expression&&) noexcept = default;
Expression& Expression::operator=(Expression&&) noexcept = default;

double Expression::operator()(double t, double i) const {
  const std::lock_guard<std::mutex> hold(impl_->lock);
  return impl_->evaluate(t, i);
}

// The text parsed when the Expression was made, so this does not fail but for memory.
Expression::Evaluator::Evaluator(const Expression& formula) : formula_(&formula) {
  try {
    impl_ = std::make_unique<Impl>(formula.text());
  } catch (const mu::Parser::exception_type& error) {
    throw ExpressionError{error.GetMsg(), static_cast<int>(error.GetPos())};
  }
}
Expression::Evaluator::~Evaluator() = default;
Expression::Evaluator::Evaluator(Evaluator&&) noexcept = default;
Expression::Evaluator& Expression::Evaluator::operator=(Evaluator&&) noexcept = default;

double Expression::Evaluator::operator()(double t, double i) {
  return impl_->evaluate(t, i);
}

}  // namespace ptnsb
