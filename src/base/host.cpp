#include "ptnsb/base/host.hpp"

#include <unistd.h>

namespace ptnsb {

std::string hostname() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

}  // namespace ptnsb
