#pragma once
/// How numbers are written into every text output (CSV, the scene a run saves): the shortest
/// decimal that reads back to the same double, so two identical runs give byte-identical files.
#include <string>

namespace ptnsb {

/// Appends `value` as a shortest round-trip decimal ("0.1", "1e-05", "inf", "nan").
void append_number(std::string& out, double value);

/// `value` as a shortest round-trip decimal.
std::string format_number(double value);

}  // namespace ptnsb
