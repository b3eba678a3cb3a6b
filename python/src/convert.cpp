// JSON and arrays to Python.
#include <algorithm>
#include <functional>
#include <numeric>
#include <stdexcept>
#include <thread>

#include "bindings.hpp"
#include "ptnsb/base/csv_schema.hpp"

namespace ptnsb::python {

py::object to_python(const nlohmann::json& value) {
  using nlohmann::json;
  switch (value.type()) {
    case json::value_t::null:
    case json::value_t::discarded:
      return py::none();
    case json::value_t::boolean:
      return py::bool_(value.get<bool>());
    case json::value_t::number_integer:
      return py::int_(value.get<std::int64_t>());
    case json::value_t::number_unsigned:
      return py::int_(value.get<std::uint64_t>());
    case json::value_t::number_float:
      return py::float_(value.get<double>());
    case json::value_t::string:
      return py::str(value.get_ref<const std::string&>());
    case json::value_t::array: {
      py::list list;
      for (const json& item : value) list.append(to_python(item));
      return list;
    }
    case json::value_t::object: {
      py::dict dict;
      for (const auto& [key, item] : value.items()) dict[py::str(key)] = to_python(item);
      return dict;
    }
    case json::value_t::binary:
      break;
  }
  throw std::runtime_error("ptnsb: a JSON value of a type Python has no equivalent for");
}

py::array_t<double> to_array(const std::vector<double>& values, std::vector<py::ssize_t> shape) {
  py::array_t<double> array(shape);
  const auto size =
      std::accumulate(shape.begin(), shape.end(), py::ssize_t{1}, std::multiplies<py::ssize_t>());
  if (static_cast<std::size_t>(size) != values.size()) {
    throw std::logic_error("ptnsb: array of the wrong size");
  }
  std::copy(values.begin(), values.end(), array.mutable_data());
  return array;
}

py::list contact_dicts(const Model& model, std::span<const ContactEvent> contacts) {
  // The keys in the header's order, so that a dict is a row of contacts.csv whatever its names.
  std::vector<py::str> keys;
  std::string_view header = csv::kContactsHeader;
  for (std::size_t at = 0; at <= header.size();) {
    const std::size_t comma = std::min(header.find(',', at), header.size());
    keys.emplace_back(std::string(header.substr(at, comma - at)));
    at = comma + 1;
  }
  if (keys.size() != 8) throw std::logic_error("ptnsb: contacts.csv has not the 8 columns known");
  py::list list;
  for (const ContactEvent& c : contacts) {
    py::dict row;
    row[keys[0]] = c.step;
    row[keys[1]] = c.time;
    row[keys[2]] = c.a + 1;
    // A contact with an obstacle names it as contacts.csv does, "obstacle:k", in both columns.
    const std::string obstacle = "obstacle:" + std::to_string(c.obstacle);
    if (c.with_obstacle()) {
      row[keys[3]] = obstacle;
    } else {
      row[keys[3]] = c.b + 1;
    }
    row[keys[4]] = model.followers[c.a].name;
    row[keys[5]] = c.with_obstacle() ? obstacle : model.followers[c.b].name;
    row[keys[6]] = c.point.x();
    row[keys[7]] = c.point.y();
    list.append(row);
  }
  return list;
}

std::vector<std::string> agent_names(const Model& model) {
  std::vector<std::string> names{"leader"};
  for (const Follower& f : model.followers) names.push_back(f.name);
  return names;
}

void check_threads(int threads) {
  const int limit = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  if (threads < 0 || threads > limit) {
    throw std::invalid_argument(
        "threads: expected 0 (all hardware threads) to " + std::to_string(limit) +
        " (the hardware threads of this machine), got " + std::to_string(threads));
  }
}

}  // namespace ptnsb::python
