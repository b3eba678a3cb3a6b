#include "ptnsb/model/parameters.hpp"

namespace ptnsb {

std::string_view to_string(SignMode mode) {
  switch (mode) {
    case SignMode::sign:
      return "sign";
    case SignMode::implicit:
      return "implicit";
    case SignMode::boundary_layer:
      return "boundary_layer";
  }
  return "sign";
}

bool parse_sign_mode(std::string_view text, SignMode* mode) {
  for (SignMode m : {SignMode::sign, SignMode::implicit, SignMode::boundary_layer}) {
    if (text == to_string(m)) {
      *mode = m;
      return true;
    }
  }
  return false;
}

}  // namespace ptnsb
