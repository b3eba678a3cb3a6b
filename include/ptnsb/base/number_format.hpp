#pragma once
/// How numbers are written into every text output (CSV, the scene a run saves): the shortest
/// decimal that reads back to the same double, so two identical runs give byte-identical files.
#include <string>

namespace ptnsb {

/// Appends `value` as a shortest round-trip decimal ("0.1", "1e-05", "inf", "nan").
void append_number(std::string& out, double value);

/// `value` as a shortest round-trip decimal.
std::string format_number(double value);

/// Appends `value` as the shortest decimal that reads back to the same float ("0.3", not
/// "0.30000001192092896"): for numbers that come from Box2D, which computes in float32.
void append_float(std::string& out, float value);

/// For a value that may have come from a float (Box2D's positions, read back into doubles): the
/// float's shortest decimal when `value` is exactly a float32, else the double's (append_number).
/// A double computed in double is almost never exactly a float, and when it is (0.5, 3) both
/// decimals are the same.
void append_number_or_float(std::string& out, double value);

}  // namespace ptnsb
