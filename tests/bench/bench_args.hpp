#pragma once
// Command-line options the benchmark programs share: --steps K, --repeats R, --sizes a,b,c.
#include <string>
#include <vector>

namespace ptnsb::bench {

struct Args {
  long steps = 0;
  int repeats = 3;
  std::vector<std::string> sizes = {"1k", "10k", "100k"};
};

/// Reads argv[*a] (and its value) into `args` if it is one of the shared options; advances *a
/// past the value and returns true, else returns false and leaves both alone.
inline bool read_shared_option(int argc, char** argv, int* a, Args& args) {
  const std::string arg = argv[*a];
  if (*a + 1 >= argc) return false;
  if (arg == "--steps") {
    args.steps = std::stol(argv[++*a]);
  } else if (arg == "--repeats") {
    args.repeats = std::stoi(argv[++*a]);
  } else if (arg == "--sizes") {
    args.sizes.clear();
    const std::string list = argv[++*a];
    for (std::size_t p = 0; p != std::string::npos;) {
      const std::size_t q = list.find(',', p);
      args.sizes.push_back(list.substr(p, q == std::string::npos ? q : q - p));
      p = q == std::string::npos ? q : q + 1;
    }
  } else {
    return false;
  }
  return true;
}

}  // namespace ptnsb::bench
