#include "sensing_reader.hpp"

#include <string>
#include <type_traits>

#include "ptnsb/geometry/vec2.hpp"

namespace ptnsb::scene_reading {
namespace {

// A disc noise: b (uniform in the disc of radius b) or {gaussian: sigma, bound: b}, and for
// `sensing.position_noise` ({worst_case: b} allowed) the adversary too. `localisation_noise`
// (LocalisationNoise) and `position_noise` (PositionNoise) share the shape.
template <class Noise>
void read_disc_noise(const Reader& r, const YAML::Node& noise, const std::string& p, Noise& n,
                     std::unordered_map<std::string, YAML::Node>& nodes) {
  constexpr bool worst_case = std::is_same_v<Noise, PositionNoise>;
  nodes[p] = noise;
  if constexpr (worst_case) {
    if (noise.IsMap() && noise["worst_case"].IsDefined()) {
      r.check_keys(noise, p, {"worst_case"});
      n.kind = PositionNoise::Kind::worst_case;
      n.bound = r.number(noise["worst_case"], child(p, "worst_case"));
      nodes[child(p, "worst_case")] = noise["worst_case"];
      return;
    }
  }
  if (noise.IsMap()) {
    // {gaussian: sigma, bound: b}: N(0, sigma^2 I_2) truncated to the disc of radius b.
    if constexpr (worst_case) {
      r.check_keys(noise, p, {"gaussian", "bound", "worst_case"});
    } else {
      r.check_keys(noise, p, {"gaussian", "bound"});
    }
    const YAML::Node sigma = r.required(noise, p, "gaussian");
    n.kind = Noise::Kind::gaussian;
    n.sigma = r.number(sigma, child(p, "gaussian"));
    nodes[child(p, "gaussian")] = sigma;
    n.bound = kInfinity;
    if (const YAML::Node bound = noise["bound"]; bound.IsDefined()) {
      n.bound = r.number(bound, child(p, "bound"));
      nodes[child(p, "bound")] = bound;
    }
  } else if (noise.IsScalar()) {
    n.kind = Noise::Kind::uniform;  // a number: the radius of a uniform disc
    n.bound = r.number(noise, p);
  } else {
    r.fail(noise, p,
           std::string("expected a number of metres (the radius of a uniform disc)") +
               (worst_case ? ", {gaussian: sigma, bound: b} or {worst_case: b}"
                           : " or {gaussian: sigma, bound: b}") +
               ", got " + describe(noise));
  }
}

}  // namespace

void read_sensing(const Reader& r, const YAML::Node& node, Sensing& s,
                  std::unordered_map<std::string, YAML::Node>& nodes) {
  const std::string path = "sensing";
  r.check_keys(node, path, kSensingKeys);
  nodes[path] = node;
  s.given = true;
  if (const YAML::Node delay = node["localisation_delay"]; delay.IsDefined()) {
    s.localisation_delay = r.number(delay, child(path, "localisation_delay"));
    nodes[child(path, "localisation_delay")] = delay;
  }
  if (const YAML::Node noise = node["localisation_noise"]; noise.IsDefined()) {
    read_disc_noise(r, noise, child(path, "localisation_noise"), s.localisation_noise, nodes);
  }
  if (const YAML::Node delay = node["delay"]; delay.IsDefined()) {
    s.delay = r.number(delay, child(path, "delay"));
    nodes[child(path, "delay")] = delay;
  }
  if (const YAML::Node noise = node["position_noise"]; noise.IsDefined()) {
    read_disc_noise(r, noise, child(path, "position_noise"), s.position_noise, nodes);
  }
  if (const YAML::Node inflate = node["inflate"]; inflate.IsDefined()) {
    s.inflate = r.boolean(inflate, child(path, "inflate"));
  }
  if (const YAML::Node seed = node["seed"]; seed.IsDefined()) {
    s.seed = static_cast<std::uint64_t>(
        r.integer(seed, child(path, "seed"), 0, 9007199254740992L));  // 2^53: exact as a double
  }
  if (const YAML::Node cap = node["gain_cap"]; cap.IsDefined()) {
    const std::string p = child(path, "gain_cap");
    nodes[p] = cap;
    if (cap.IsScalar() && cap.Scalar() == "auto") {
      s.gain_cap.kind = GainCap::Kind::automatic;
    } else {
      double value = 0;
      if (!cap.IsScalar() || !YAML::convert<double>::decode(cap, value)) {
        r.fail(cap, p, "expected a number in (0, 1) or auto, got " + describe(cap));
      }
      s.gain_cap.kind = GainCap::Kind::value;
      s.gain_cap.value = r.number(cap, p);
    }
  }
}

void read_actuation(const Reader& r, const YAML::Node& node, Actuation& a,
                    std::unordered_map<std::string, YAML::Node>& nodes) {
  const std::string path = "actuation";
  r.check_keys(node, path, kActuationKeys);
  nodes[path] = node;
  a.given = true;
  if (const YAML::Node noise = node["noise"]; noise.IsDefined()) {
    a.noise = r.number(noise, child(path, "noise"));
    nodes[child(path, "noise")] = noise;
  }
  if (const YAML::Node lag = node["lag"]; lag.IsDefined()) {
    a.lag = r.number(lag, child(path, "lag"));
    nodes[child(path, "lag")] = lag;
  }
  if (const YAML::Node seed = node["seed"]; seed.IsDefined()) {
    a.seed = static_cast<std::uint64_t>(
        r.integer(seed, child(path, "seed"), 0, 9007199254740992L));  // 2^53: exact as a double
  }
}

}  // namespace ptnsb::scene_reading
