#include "ptnsb/model/expression.hpp"

#include <muParser.h>

#include <cmath>
#include <mutex>
#include <numbers>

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
