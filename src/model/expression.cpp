#include "ptnsb/model/expression.hpp"

#include <muParser.h>

#include <cmath>
#include <numbers>

namespace ptnsb {

struct Expression::Impl {
  mu::Parser parser;
  // muparser binds variables by address: they live here, beside the parser, and never move.
  mutable double t = 0;
  mutable double i = 0;
};

Expression::Expression(std::string text) : text_(std::move(text)), impl_(std::make_unique<Impl>()) {
  try {
    impl_->parser.DefineConst("pi", std::numbers::pi);
    impl_->parser.DefineConst("e", std::numbers::e);
    impl_->parser.DefineVar("t", &impl_->t);
    impl_->parser.DefineVar("i", &impl_->i);
    impl_->parser.SetExpr(text_);
    impl_->parser.Eval();  // parses now: syntax errors and unknown names surface at load time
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
  impl_->t = t;
  impl_->i = i;
  try {
    return impl_->parser.Eval();
  } catch (const mu::Parser::exception_type&) {
    return std::nan("");  // reported by the non-finite check with the step and follower
  }
}

}  // namespace ptnsb
