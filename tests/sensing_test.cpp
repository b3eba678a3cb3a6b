// `sensing:` (docs/imperfect-information.md): a follower's own position reaches its formation
// behaviour (7) late and noisy. Without the section, or with it all zero, not a bit changes; with
// a delay, the formation error grows only in the windows the check computes, and the gain cap
// keeps it bounded there; noise is a function of (seed, step, follower) alone.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/controller/scale.hpp"
#include "ptnsb/io/check_report.hpp"
#include "ptnsb/model/actuation.hpp"
#include "ptnsb/model/sensing.hpp"
#include "test_support.hpp"
#include "workflow/output_estimate.hpp"

namespace ptnsb {
namespace {

namespace fs = std::filesystem;

// Each step's largest formation error |p_i - p_L - delta_i| over the followers (true positions),
// and every position, measured own position and command, for the bit-exact comparisons (the
// positions are Box2D's floats; the commands keep every bit of the law's doubles).
struct SensingRecord : Monitor {
  std::vector<double> largest_error;
  std::vector<std::vector<Vec2>> positions, own_positions, inputs;
  std::string on_step(const Snapshot& s) override {
    double largest = 0;
    for (int i = 0; i < s.model.follower_count(); ++i) {
      largest = std::max(largest, formation_error(s.model, s.state, i));
    }
    largest_error.push_back(largest);
    positions.push_back(s.state.position);
    own_positions.push_back(s.state.own_position);
    inputs.emplace_back();
    for (const FollowerCommand& c : s.commands) inputs.back().push_back(c.input);
    return {};
  }
};

SensingRecord record_sensing(const Model& model, int threads = 1, RunEnd* end = nullptr) {
  SensingRecord out;
  const RunEnd e = testing::run_recorded(model, out, threads);
  if (end != nullptr) *end = e;
  return out;
}

// Bitwise equality of two runs' positions (memcmp: -0 and +0 differ, NaN equals itself).
bool same_sensing_bits(const std::vector<std::vector<Vec2>>& a,
                       const std::vector<std::vector<Vec2>>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k].size() != b[k].size()) return false;
    if (!a[k].empty() && std::memcmp(a[k].data(), b[k].data(), a[k].size() * sizeof(Vec2)) != 0)
      return false;
  }
  return true;
}

// `ptnsb run paper-corrected` with `sets` (--set values) into `out`; the sha256 of its
// trajectory.csv as sha256sum prints it.
std::string trajectory_hash(const fs::path& out, const std::vector<std::string>& sets) {
  std::string command = std::string(PTNSB_BINARY) + " run paper-corrected";
  for (const std::string& s : sets) command += " --set '" + s + "'";
  command += " --no-video --no-figures --no-viewer --force -q --out " + out.string() + " && cd " +
             out.string() + " && sha256sum trajectory.csv > sha256.txt";
  const int status = std::system(command.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command;
  return testing::read_file(out / "sha256.txt");
}

// Without `sensing:`, with an empty one, and with every key at zero (a delay of 0 s, noise of
// radius 0 or of sigma 0, another seed, an `auto` cap, which is 1.8 at no delay, above any
// kappa), the default scene's trajectory.csv is the checked-in one of before the section existed.
TEST(Sensing, AbsentEmptyOrAllZeroLeaveTheTrajectoryByteForByte) {
  const fs::path dir = testing::fresh_directory("sensing_zero");
  const std::string expected =
      testing::read_file(PTNSB_SOURCE_DIR "/tests/data/paper-corrected.trajectory.sha256");
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(trajectory_hash(dir / "absent", {}), expected);
  EXPECT_EQ(trajectory_hash(dir / "empty", {"sensing={}"}), expected);
  EXPECT_EQ(
      trajectory_hash(dir / "zero", {"sensing.localisation_delay=0", "sensing.localisation_noise=0",
                                     "sensing.seed=7", "sensing.gain_cap=auto"}),
      expected);
  EXPECT_EQ(trajectory_hash(dir / "gaussian", {"sensing.localisation_noise={gaussian: 0}"}),
            expected);
  // Half a step rounds to none.
  EXPECT_EQ(trajectory_hash(dir / "rounded", {"sensing.localisation_delay=0.0004"}), expected);
}

// (7) reads p_i of d steps ago (the start before t0 + d dt), plus noise within its bound; the
// state's true positions are untouched.
TEST(Sensing, TheOwnPositionIsTheTrueOneDStepsAgoPlusBoundedNoise) {
  const Model late = testing::scene(
      "paper-corrected", {{"time.duration", "0.5"}, {"sensing.localisation_delay", "0.025"}});
  const SensingRecord r = record_sensing(late);
  ASSERT_EQ(r.positions.size(), 501u);
  for (std::size_t k = 0; k < r.positions.size(); ++k) {
    ASSERT_EQ(r.own_positions[k].size(), 4u);
    const std::size_t from = k >= 25 ? k - 25 : 0;
    for (int i = 0; i < 4; ++i) {
      ASSERT_EQ(r.own_positions[k][i], r.positions[from][i]) << "step " << k << " follower " << i;
    }
  }
  for (const char* noise : {"0.01", "{gaussian: 0.004, bound: 0.01}"}) {
    const Model noisy = testing::scene("paper-corrected", {{"time.duration", "0.5"},
                                                           {"sensing.localisation_delay", "0.025"},
                                                           {"sensing.localisation_noise", noise}});
    const SensingRecord n = record_sensing(noisy);
    double largest = 0, sum = 0;
    for (std::size_t k = 0; k < n.positions.size(); ++k) {
      const std::size_t from = k >= 25 ? k - 25 : 0;
      for (int i = 0; i < 4; ++i) {
        const double error = (n.own_positions[k][i] - n.positions[from][i]).norm();
        largest = std::max(largest, error);
        sum += error;
      }
    }
    EXPECT_LE(largest, 0.01 * (1 + 1e-12)) << noise;
    EXPECT_GT(largest, 0.009) << noise;  // 2004 draws reach near the bound
    EXPECT_GT(sum / 2004, 0.003) << noise;
  }
}

// The largest formation error over [from, to) s of a record of `model`.
double largest_between(const Model& model, const SensingRecord& r, double from, double to) {
  double out = 0;
  for (std::size_t k = 0; k < r.largest_error.size(); ++k) {
    const double t = model.time_at(static_cast<long>(k));
    if (t >= from && t < to) out = std::max(out, r.largest_error[k]);
  }
  return out;
}

// On the default scene with each follower's own position 1, 2, 10 and 100 steps late, at two dt:
// the error grows only inside the windows before t0 + 2T and t0 + 3T that the check computes (and
// the 2 d steps after each, which still read the window's samples); at one step, where the bound
// is 1 and kappa < 1 but on the step that reaches tau, nowhere. With sensing.gain_cap: auto the
// window's peak stays near the level before it. (Every follower of this scene has had a conflict
// before t0 + 2T, so the burst is the one before t0 + 3T; its error is measured, not assumed.)
TEST(Sensing, TheErrorGrowsOnlyInTheCheckWindowAndTheCapBoundsIt) {
  for (const double dt : {1e-3, 5e-4}) {
    for (const long d : {1L, 2L, 10L, 100L}) {
      const std::string delay = std::to_string(static_cast<double>(d) * dt);
      const std::vector<Override> late = {{"time.dt", std::to_string(dt)},
                                          {"sensing.localisation_delay", delay}};
      std::vector<Override> capped = late;
      capped.push_back({"sensing.gain_cap", "auto"});
      const Model model = testing::scene("paper-corrected", late);
      const Model capped_model = testing::scene("paper-corrected", capped);
      const std::string label = "dt " + std::to_string(dt) + ", d " + std::to_string(d);
      const CheckReport report = check_scene(model);
      ASSERT_EQ(report.sensing.delay_steps, d) << label;
      const SensingRecord r = record_sensing(model);
      const SensingRecord c = record_sensing(capped_model);
      const double end = model.time_at(model.step_count()) + dt;
      if (d == 1) {
        EXPECT_TRUE(report.sensing.windows.empty()) << label;
        const double level = largest_between(model, r, 1.0, 1.9);
        EXPECT_LE(largest_between(model, r, 1.9, end), 1.1 * level) << label;
        continue;
      }
      ASSERT_EQ(report.sensing.windows.size(), 2u) << label;
      const LatencyWindow& before_2t = report.sensing.windows[0];
      const LatencyWindow& before_3t = report.sensing.windows[1];
      const CheckReport capped_report = check_scene(capped_model);
      ASSERT_EQ(capped_report.sensing.windows.size(), 2u) << label;
      EXPECT_TRUE(capped_report.sensing.windows[0].removed_by_cap &&
                  capped_report.sensing.windows[1].removed_by_cap)
          << label;
      const double tail = 2.0 * static_cast<double>(d) * dt;
      const double level = largest_between(model, r, 1.0, before_2t.start);
      // Between the windows: no growth.
      EXPECT_LE(largest_between(model, r, before_2t.tau + tail, before_3t.start), 2 * level)
          << label;
      // In the window before t0 + 3T: a burst.
      const double peak = largest_between(model, r, before_3t.start, before_3t.tau + tail);
      EXPECT_GT(peak, 2.5 * level) << label << ": level " << level << ", peak " << peak;
      // After it nothing grows further, and the error is back to its level by t0 + 5T.
      EXPECT_LE(largest_between(model, r, before_3t.tau + tail, end), peak) << label;
      EXPECT_LE(largest_between(model, r, 5.0, end), 1.5 * level) << label;
      // The cap changes nothing before its windows, and keeps the peak near the level.
      EXPECT_EQ(largest_between(capped_model, c, 1.0, before_2t.start), level) << label;
      const double capped_peak = largest_between(capped_model, c, 1.0, end);
      EXPECT_LT(capped_peak, 2.5 * level) << label << ": capped peak " << capped_peak;
      EXPECT_LT(capped_peak, 0.7 * peak) << label;
    }
  }
}

// The check's window and growth factor, against the recurrence iterated directly here.
TEST(Sensing, TheCheckReportsTheWindowsWithTheRecurrencesGrowth) {
  const Model model = testing::scene("paper-corrected", {{"sensing.localisation_delay", "0.1"}});
  const CheckReport report = check_scene(model);
  ASSERT_EQ(report.sensing.windows.size(), 2u);
  EXPECT_EQ(report.sensing.delay_steps, 100);
  EXPECT_NEAR(report.sensing.bound, 2 * std::cos(100 * M_PI / 201), 1e-15);
  // kappa_k = 1 - decay of c_if + k_if mu_2 over step k; x = 1 on the 101 samples up to the
  // window's first step, then x_{k+1} = x_k - kappa_k x_{k-100} to t0 + 2T + 200 dt.
  const Parameters& p = model.params;
  const LatencyWindow& w = report.sensing.windows[0];
  EXPECT_EQ(w.l, 2);
  EXPECT_EQ(w.tau, 2.0);
  const long first = std::lround(w.start / model.dt);
  EXPECT_EQ(first, 2000 - w.steps);
  const auto kappa = [&](long k) {
    return 1 - PrescribedGain{p.c_if, p.k_if, 2}.decay(p, model.time_at(k), model.dt);
  };
  EXPECT_GT(kappa(first), report.sensing.bound);
  EXPECT_LE(kappa(first - 1), report.sensing.bound);
  std::vector<double> x(101, 1.0);
  double largest = 1;
  for (long k = first; k < 2000 + 200; ++k) {
    x.push_back(x.back() - kappa(k) * x[x.size() - 101]);
    largest = std::max(largest, std::abs(x.back()));
  }
  EXPECT_NEAR(w.growth, largest, 1e-12 * largest);
  EXPECT_GT(w.growth, 10);
  EXPECT_EQ(w.growth_with_cap, w.growth);  // no cap
  bool unstable = false;
  for (const Finding& f : report.findings) {
    unstable = unstable || f.code == "localisation_delay_unstable_window";
  }
  EXPECT_TRUE(unstable);
  EXPECT_EQ(check_report_json(model, report)["sensing"]["windows"].size(), 2u);
  // Without the section the report's sensing block is null.
  const Model plain = testing::scene("paper-corrected");
  EXPECT_TRUE(check_report_json(plain, check_scene(plain))["sensing"].is_null());
  // One step: no window (the bound is 1, and kappa < 1 but on the step that reaches tau).
  EXPECT_TRUE(
      check_scene(testing::scene("paper-corrected", {{"sensing.localisation_delay", "0.001"}}))
          .sensing.windows.empty());
  // Gaussian noise: a warning without a bound, none with one.
  const auto codes = [](const Model& m) {
    std::vector<std::string> out;
    for (const Finding& f : check_scene(m).findings) out.push_back(f.code);
    return out;
  };
  const auto unbounded = codes(
      testing::scene("paper-corrected", {{"sensing.localisation_noise", "{gaussian: 0.01}"}}));
  EXPECT_NE(std::find(unbounded.begin(), unbounded.end(), "localisation_noise_unbounded"),
            unbounded.end());
  // The cap's l1 gain: 1 / kappa without delay; about 13.8 / kappa at 0.9 times the bound.
  EXPECT_NEAR(delayed_loop_l1_gain(0.25, 0), 4, 1e-12);
  EXPECT_EQ(delayed_loop_l1_gain(levin_may_bound(10), 10), kInfinity);
  const CheckReport capped = check_scene(testing::scene(
      "paper-corrected", {{"sensing.localisation_delay", "0.1"}, {"sensing.gain_cap", "auto"}}));
  EXPECT_NEAR(capped.sensing.kappa_cap, 0.9 * report.sensing.bound, 1e-15);
  EXPECT_NEAR(capped.sensing.cap_l1_gain * capped.sensing.kappa_cap, 13.8, 0.05);
  const auto bounded = codes(testing::scene(
      "paper-corrected", {{"sensing.localisation_noise", "{gaussian: 0.01, bound: 0.03}"}}));
  EXPECT_EQ(std::find(bounded.begin(), bounded.end(), "localisation_noise_unbounded"),
            bounded.end());
}

// The noise is a function of (seed; step, follower): the same seed gives the same bits, another
// seed others, and the thread count none (1100 followers, so that two threads share the loop).
TEST(Sensing, TheSeedAloneChoosesTheNoiseAndThreadsChangeNoBit) {
  const std::vector<Override> noisy = {{"time.duration", "1"},
                                       {"sensing.localisation_delay", "0.01"},
                                       {"sensing.localisation_noise", "0.01"}};
  std::vector<Override> other = noisy;
  other.push_back({"sensing.seed", "2"});
  const Model one = testing::scene("paper-corrected", noisy);
  const SensingRecord a = record_sensing(one), b = record_sensing(one);
  const SensingRecord c = record_sensing(testing::scene("paper-corrected", other));
  EXPECT_TRUE(same_sensing_bits(a.positions, b.positions));
  EXPECT_TRUE(same_sensing_bits(a.own_positions, b.own_positions));
  EXPECT_TRUE(same_sensing_bits(a.inputs, b.inputs));
  EXPECT_FALSE(same_sensing_bits(a.positions, c.positions));

  const Model swarm = testing::scene("swarm-1k", {{"time.duration", "0.5"},
                                                  {"generate.followers.count", "1100"},
                                                  {"sensing.localisation_delay", "0.05"},
                                                  {"sensing.localisation_noise", "0.005"}});
  RunEnd serial, parallel;
  const SensingRecord s1 = record_sensing(swarm, 1, &serial);
  const SensingRecord s2 = record_sensing(swarm, 2, &parallel);
  EXPECT_EQ(serial.threads, 1);
  EXPECT_EQ(parallel.threads, 2);
  EXPECT_TRUE(same_sensing_bits(s1.positions, s2.positions));
  EXPECT_TRUE(same_sensing_bits(s1.own_positions, s2.own_positions));
  EXPECT_TRUE(same_sensing_bits(s1.inputs, s2.inputs));
}

// The laws of the disc noises, from 200 steps of 200 followers (40000 draws, the seeds fixed):
// the radius's distribution function against the law's at 19 points within the Kolmogorov-
// Smirnov bound of the 1 % level, 1.63 / sqrt(n); the direction uniform (eight sectors, each
// within five standard deviations of n / 8) and independent of the radius (the sectors of the
// draws inside the median radius, likewise); no draw beyond the bound.
struct DiscLaw {
  std::string what;
  std::function<Vec2(long, int)> draw;
  double bound;                              // m (or m/s); infinite for an untruncated Gaussian
  std::function<double(double)> radius_cdf;  // P(|n| <= r)
  double median;                             // radius_cdf(median) = 1/2
};

void expect_disc_law(const DiscLaw& law) {
  std::vector<Vec2> draws;
  for (long k = 0; k < 200; ++k) {
    for (int i = 0; i < 200; ++i) draws.push_back(law.draw(k, i));
  }
  const double n = static_cast<double>(draws.size());
  double largest = 0;
  for (const Vec2& d : draws) largest = std::max(largest, d.norm());
  EXPECT_LE(largest, law.bound * (1 + 1e-12)) << law.what;
  const double scale = std::isfinite(law.bound) ? law.bound : 4 * law.median;
  double worst = 0;
  for (int q = 1; q < 20; ++q) {
    const double r = scale * q / 20.0;
    const double inside = static_cast<double>(
        std::count_if(draws.begin(), draws.end(), [&](const Vec2& d) { return d.norm() <= r; }));
    worst = std::max(worst, std::abs(inside / n - law.radius_cdf(r)));
  }
  EXPECT_LT(worst, 1.63 / std::sqrt(n)) << law.what << ": the radius's law";
  const auto sector = [](const Vec2& d) {
    return std::min(7, static_cast<int>((std::atan2(d.y(), d.x()) + M_PI) / (M_PI / 4)));
  };
  std::array<double, 8> all{}, near{};
  double near_count = 0;
  for (const Vec2& d : draws) {
    all[static_cast<std::size_t>(sector(d))] += 1;
    if (d.norm() <= law.median) {
      near[static_cast<std::size_t>(sector(d))] += 1;
      near_count += 1;
    }
  }
  EXPECT_NEAR(near_count / n, 0.5, 5 * 0.5 / std::sqrt(n)) << law.what << ": the median";
  for (std::size_t s = 0; s < 8; ++s) {
    EXPECT_NEAR(all[s], n / 8, 5 * std::sqrt(n / 8 * 7 / 8)) << law.what << ": sector " << s;
    EXPECT_NEAR(near[s], near_count / 8, 5 * std::sqrt(near_count / 8 * 7 / 8))
        << law.what << ": sector " << s << " inside the median";
  }
}

TEST(Sensing, TheDiscNoisesHaveTheirLaws) {
  const auto uniform = [](double b) {
    return [b](double r) { return std::min(1.0, r * r / (b * b)); };
  };
  // The Rayleigh law of |N(0, sigma^2 I_2)|, conditioned on |n| <= b.
  const auto rayleigh = [](double sigma, double b) {
    return [sigma, b](double r) {
      const double mass = std::isfinite(b) ? -std::expm1(-b * b / (2 * sigma * sigma)) : 1.0;
      return std::min(1.0, -std::expm1(-r * r / (2 * sigma * sigma)) / mass);
    };
  };
  const auto rayleigh_median = [](double sigma, double b) {
    const double mass = std::isfinite(b) ? -std::expm1(-b * b / (2 * sigma * sigma)) : 1.0;
    return sigma * std::sqrt(-2 * std::log1p(-0.5 * mass));
  };
  Sensing own;
  own.seed = 3;
  own.localisation_noise = {LocalisationNoise::Kind::uniform, 0.01, 0};
  Sensing seen;
  seen.seed = 5;
  seen.position_noise = {PositionNoise::Kind::uniform, 0.02, 0};
  Sensing truncated = seen;
  truncated.position_noise = {PositionNoise::Kind::gaussian, 0.005, 0.004};
  Sensing unbounded = seen;
  unbounded.position_noise = {PositionNoise::Kind::gaussian, kInfinity, 0.004};
  Sensing own_gaussian = own;
  own_gaussian.localisation_noise = {LocalisationNoise::Kind::gaussian, 0.01, 0.01};
  Actuation actuation;
  actuation.noise = 0.05;
  actuation.seed = 9;
  const std::vector<DiscLaw> laws = {
      {"localisation_noise: 0.01", [&](long k, int i) { return localisation_noise(own, k, i); },
       0.01, uniform(0.01), 0.01 / std::sqrt(2.0)},
      {"localisation_noise: {gaussian: 0.01, bound: 0.01}",
       [&](long k, int i) { return localisation_noise(own_gaussian, k, i); }, 0.01,
       rayleigh(0.01, 0.01), rayleigh_median(0.01, 0.01)},
      {"position_noise: 0.02", [&](long k, int i) { return position_noise(seen, k, i); }, 0.02,
       uniform(0.02), 0.02 / std::sqrt(2.0)},
      {"position_noise: {gaussian: 0.004, bound: 0.005}",
       [&](long k, int i) { return position_noise(truncated, k, i); }, 0.005,
       rayleigh(0.004, 0.005), rayleigh_median(0.004, 0.005)},
      {"position_noise: {gaussian: 0.004}",
       [&](long k, int i) { return position_noise(unbounded, k, i); }, kInfinity,
       rayleigh(0.004, kInfinity), rayleigh_median(0.004, kInfinity)},
      {"actuation.noise: 0.05", [&](long k, int i) { return actuation_noise(actuation, k, i); },
       0.05, uniform(0.05), 0.05 / std::sqrt(2.0)},
  };
  for (const DiscLaw& law : laws) expect_disc_law(law);
}

// A loop over every follower draws four at a time (AVX2 where the processor has it): the same
// points, bit for bit, as one draw at a time, the one in 22 that needs a second block of words
// included, at counts that are not a multiple of four.
TEST(Sensing, DrawingEveryFollowerAtOnceGivesEachOnesDraw) {
  Sensing seen;
  seen.seed = 11;
  seen.position_noise = {PositionNoise::Kind::gaussian, 0.005, 0.004};
  Actuation actuation;
  actuation.noise = 0.05;
  actuation.seed = 12;
  const DiscNoise noise(seen.position_noise);
  for (const std::size_t n : {0u, 1u, 3u, 4u, 7u, 1001u}) {
    std::vector<Vec2> all(n), velocity(n);
    for (long k = 0; k < 20; ++k) {
      noise.draw_all(seen.seed, k, RandomStream::position_noise, all);
      actuation_noises(actuation, k, velocity);
      for (std::size_t i = 0; i < n; ++i) {
        const int follower = static_cast<int>(i);
        const Vec2 one = position_noise(seen, k, follower);
        ASSERT_EQ(std::memcmp(all[i].data(), one.data(), sizeof(Vec2)), 0)
            << "step " << k << " follower " << i;
        const Vec2 body = actuation_noise(actuation, k, follower);
        ASSERT_EQ(std::memcmp(velocity[i].data(), body.data(), sizeof(Vec2)), 0)
            << "step " << k << " follower " << i;
      }
    }
  }
}

// The run's memory estimate (docs/bounds.md) counts the d + 1 past positions the sensor keeps per
// follower, so that `ptnsb run` refuses a delay whose ring does not fit before it starts.
TEST(Sensing, TheMemoryEstimateCountsTheSensorsRing) {
  const Model plain = testing::scene("paper-corrected");
  const Model late = testing::scene("paper-corrected", {{"sensing.localisation_delay", "2"}});
  const double without = workflow::estimate_outputs(workflow::run_size_of(plain)).memory_bytes;
  const double with = workflow::estimate_outputs(workflow::run_size_of(late)).memory_bytes;
  EXPECT_EQ(with - without, 4.0 * 2001 * 16);
}

// Bad values name the key path (and the line of the file, or the --set), as every other key.
TEST(Sensing, BadValuesNameTheirKeyPath) {
  const auto error_of = [](std::vector<Override> overrides) -> std::string {
    try {
      testing::scene("paper-corrected", std::move(overrides));
    } catch (const SceneError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_EQ(error_of({{"sensing.localisation_delay", "-0.1"}}),
            "--set sensing.localisation_delay=-0.1: sensing.localisation_delay: expected a number "
            "of seconds >= 0, got '-0.1'");
  EXPECT_TRUE(testing::contains(error_of({{"sensing.localisation_delay", ".inf"}}),
                                "sensing.localisation_delay: expected a finite number"));
  EXPECT_TRUE(
      testing::contains(error_of({{"sensing.localisation_delay", "7"}}),
                        "sensing.localisation_delay: expected at most time.duration = 6 s"));
  EXPECT_TRUE(testing::contains(error_of({{"sensing.localisation_dealy", "0.1"}}),
                                "sensing.localisation_dealy: unknown key; did you mean "
                                "'localisation_delay'?"));
  EXPECT_TRUE(testing::contains(error_of({{"sensing.velocity_noise", "0.1"}}),
                                "sensing.velocity_noise: unknown key"));
  EXPECT_TRUE(testing::contains(error_of({{"sensing.localisation_noise", "-1"}}),
                                "sensing.localisation_noise: expected a number of metres >= 0"));
  EXPECT_TRUE(testing::contains(error_of({{"sensing.localisation_noise", "{bound: 1}"}}),
                                "sensing.localisation_noise.gaussian: missing required key"));
  EXPECT_TRUE(
      testing::contains(error_of({{"sensing.localisation_noise", "{gaussian: 0.1, bound: 0}"}}),
                        "sensing.localisation_noise.bound: expected a number of metres > 0"));
  EXPECT_TRUE(testing::contains(error_of({{"sensing.localisation_noise", "[1, 2]"}}),
                                "sensing.localisation_noise: expected a number of metres"));
  EXPECT_TRUE(testing::contains(error_of({{"sensing.gain_cap", "1"}}),
                                "sensing.gain_cap: expected a number in (0, 1) or auto, got '1'"));
  EXPECT_TRUE(testing::contains(error_of({{"sensing.gain_cap", "fast"}}),
                                "sensing.gain_cap: expected a number in (0, 1) or auto"));
  EXPECT_TRUE(testing::contains(error_of({{"sensing.seed", "-1"}}),
                                "sensing.seed: expected an integer in [0, "));
  // In a file: its line and column.
  const std::string text = testing::read_file(testing::scenes_dir() + "/paper-latency.yaml");
  const std::string bad =
      text.substr(0, text.rfind("localisation_delay:")) + "localisation_delay: -1\n";
  EXPECT_TRUE(testing::contains(testing::scene_error_of(bad),
                                "bad.yaml:40:23: sensing.localisation_delay: expected a number of "
                                "seconds >= 0, got '-1'"))
      << testing::scene_error_of(bad);
}

}  // namespace
}  // namespace ptnsb
