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
/// The constants pi and e are defined. An Expression is immutable and may be shared by runs in
/// several threads (a Model is): muparser evaluates through variables it holds by address, so
/// each run evaluates through its own Evaluator (the Stepper has one per formula), and
/// operator() evaluates under the formula's own lock.
class Expression {
 public:
  /// Parses `text`; throws ExpressionError on a syntax error or an unknown name.
  explicit Expression(std::string text);
  ~Expression();
  Expression(Expression&&) noexcept;
  Expression& operator=(Expression&&) noexcept;

  /// The value at (t, i). Thread-safe (one lock per call); a loop that evaluates a formula many
  /// times in one thread uses an Evaluator instead.
  double operator()(double t, double i = 0.0) const;
  const std::string& text() const { return text_; }
  /// True if the formula uses the variable `i` (so it must be evaluated per follower).
  bool depends_on_follower() const { return depends_on_follower_; }

 private:
  struct Impl;  // a parser and the variables it reads

 public:
  /// One run's evaluation state of a formula: its own parser with its own `t` and `i`, so runs
  /// of one Model in several threads share nothing mutable, and evaluation takes no lock. One
  /// Evaluator is used by one thread at a time. It gives the same values, bit for bit, as the
  /// Expression it was made from (the same text, parsed the same way).
  class Evaluator {
   public:
    explicit Evaluator(const Expression& formula);
    ~Evaluator();
    Evaluator(Evaluator&&) noexcept;
    Evaluator& operator=(Evaluator&&) noexcept;
    double operator()(double t, double i = 0.0);
    /// The formula it evaluates (which must outlive it).
    const Expression& formula() const { return *formula_; }

   private:
    const Expression* formula_;
    std::unique_ptr<Impl> impl_;
  };

 private:
  std::string text_;
  bool depends_on_follower_ = false;
  std::unique_ptr<Impl> impl_;
};

/// Two formulas, one per component of a planar vector.
struct VectorExpression {
  std::shared_ptr<const Expression> x, y;
};

}  // namespace ptnsb
