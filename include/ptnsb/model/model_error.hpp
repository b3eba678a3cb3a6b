#pragma once
/// The error every check of a model throws, in the scene's own terms, so the scene loader can
/// point at the file position of the element at fault and a program can name its own field.
#include <stdexcept>
#include <string>

namespace ptnsb {

/// A model that is not valid. `path` names the element as a scene key path (`parameters.R`,
/// `followers[2].start`, `graph.edges[1].to`, `time.dt`); `expected` says what was expected;
/// `got` is the offending value as text, empty when the problem is not one value.
/// what() is "path: expected, got value".
class ModelError : public std::invalid_argument {
 public:
  ModelError(std::string path, std::string expected, std::string got = {})
      : std::invalid_argument(path + ": " + expected + (got.empty() ? "" : ", got " + got)),
        path_(std::move(path)),
        expected_(std::move(expected)),
        got_(std::move(got)) {}
  const std::string& path() const { return path_; }
  const std::string& expected() const { return expected_; }
  const std::string& got() const { return got_; }

 private:
  std::string path_, expected_, got_;
};

}  // namespace ptnsb
