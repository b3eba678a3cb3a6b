#pragma once
/// A formula of time, parsed once by muparser and evaluated many times.
#include <memory>
#include <string>
#include <vector>

namespace ptnsb {

/// Thrown when a formula does not parse or names an unknown variable; `position` is the 0-based
/// character offset in the formula text where muparser stopped.
struct ExpressionError {
  std::string message;
  int position = 0;
};

/// A compiled scalar formula of `t` (time) and `i` (1-based follower number, 0 for the leader).
/// The constants pi and e are defined. Evaluation is not thread-safe: the simulation evaluates
/// formulas only in the serial phase of a step.
class Expression {
 public:
  /// Parses `text`; throws ExpressionError on a syntax error or an unknown name.
  explicit Expression(std::string text);
  ~Expression();
  Expression(Expression&&) noexcept;
  Expression& operator=(Expression&&) noexcept;

  double operator()(double t, double i = 0.0) const;
  const std::string& text() const { return text_; }
  /// True if the formula uses the variable `i` (so it must be evaluated per follower).
  bool depends_on_follower() const { return depends_on_follower_; }

 private:
  struct Impl;
  std::string text_;
  bool depends_on_follower_ = false;
  std::unique_ptr<Impl> impl_;
};

/// Two formulas, one per component of a planar vector.
struct VectorExpression {
  std::shared_ptr<const Expression> x, y;
};

}  // namespace ptnsb
