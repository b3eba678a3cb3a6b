// The network (`network:`, docs/imperfect-information.md): what travels over the graph's edges,
// delayed, lost, rate-limited and cut by range. Each test checks what a model of the network
// promises against a run of the real loop: an ideal network changes no bit, a delay of d steps
// on every link costs a follower at depth k exactly k d steps, losses match their probability and
// their bursts, the thread count changes no bit, the observer stays in the hull of what it hears
// whatever the delays, and the reachability verdict matches a recomputation from trajectory.csv.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "ptnsb/base/counter_random.hpp"
#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/model/compile.hpp"
#include "ptnsb/sim/integrator_plant.hpp"
#include "ptnsb/sim/stepper.hpp"
#include "test_support.hpp"
#include "workflow/output_estimate.hpp"

namespace ptnsb {
namespace {

// Steps `model` on the exact integrator and returns every state's positions and estimates, step
// by step, as one flat list of numbers (bit comparisons).
std::vector<double> network_trace(const Model& model, long steps, int threads = 1) {
  IntegratorPlant plant(model);
  Stepper stepper(model, plant, threads);
  EXPECT_EQ(stepper.threads(), threads) << "the thread count asked for is not the one used";
  std::vector<double> trace;
  for (long k = 0; k < steps; ++k) {
    if (stepper.step({}).stop) break;
    for (const std::vector<Vec2>* v : {&stepper.state().position, &stepper.state().estimate}) {
      for (const Vec2& p : *v) trace.insert(trace.end(), {p.x(), p.y()});
    }
  }
  return trace;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(CounterRandom, IsAPureFunctionOfItsCounterAndUniform) {
  EXPECT_EQ(counter_uniform(7, 3, 2, RandomStream::message_loss),
            counter_uniform(7, 3, 2, RandomStream::message_loss));
  EXPECT_NE(counter_uniform(7, 3, 2, RandomStream::message_loss),
            counter_uniform(8, 3, 2, RandomStream::message_loss));
  EXPECT_NE(counter_uniform(7, 3, 2, RandomStream::message_loss),
            counter_uniform(7, 3, 2, RandomStream::message_delay));
  // Ten bins of 1e5 values: each within 4.5 sigma of 1e4.
  std::vector<int> bins(10, 0);
  for (std::uint64_t k = 0; k < 50000; ++k) {
    for (double u : counter_uniform(1, k, 0, RandomStream::message_loss)) {
      ASSERT_GE(u, 0.0);
      ASSERT_LT(u, 1.0);
      ++bins[static_cast<std::size_t>(u * 10)];
    }
  }
  for (int count : bins) EXPECT_NEAR(count, 10000, 4.5 * std::sqrt(1e5 * 0.1 * 0.9));
}

// Every shipped scene, with a `network:` that delays and loses nothing, is the run without one,
// bit for bit (the stage runs, sending and delivering every message at once).
TEST(Network, AnIdealNetworkChangesNoBitOnAnyShippedScene) {
  for (const EmbeddedScene& shipped : embedded_scenes()) {
    const std::string name(shipped.name);
    const Model plain = load_scene(name);
    // A network scene's run without its network is another shipped scene's (paper-delay's is
    // paper-corrected's).
    if (plain.network.present) continue;
    const Model ideal = load_scene(name, std::vector<Override>{{"network", "{delay: 0, loss: 0}"}});
    ASSERT_TRUE(ideal.network.present) << name;
    // Every link carries every step: a few hundred steps cover the transients of each scene.
    const long steps = plain.follower_count() > 2000 ? 3 : 300;
    EXPECT_TRUE(same_bits(network_trace(plain, steps), network_trace(ideal, steps))) << name;
  }
}

// A tree L -> 1 -> {2, 3}, 2 -> 4 -> 5 (depths 1, 2, 2, 3, 4): the leader jumps by 1 m over one
// step; with d steps of delay on every link, follower k levels deep hears it k d steps later
// than without.
std::string tree_scene(const std::string& network) {
  return R"(
time: {t0: 0, dt: 1.0e-3, duration: 0.6}
parameters: {T: 1, h: 2, alpha: 13, c: 1.3, gamma: 0, c_io: 1.8, k_io: 2.5, R: 0.5, k_w: 0,
             c_if: 4.2, k_if: 3, safety: false}
leader:
  start: [0, 0]
  input: ["(t > 0.0995) * (t < 0.1005) * 1000", "0"]
followers:
  - {start: [0, 3], offset: [0, 3]}
  - {start: [0, 6], offset: [0, 6]}
  - {start: [3, 3], offset: [3, 3]}
  - {start: [0, 9], offset: [0, 9]}
  - {start: [0, 12], offset: [0, 12]}
graph:
  edges: [[L, "1"], ["1", "2"], ["1", "3"], ["2", "4"], ["4", "5"]]
)" + network;
}

// The first step at which each follower's estimate leaves 0 (it starts at 0 with the leader).
std::vector<long> first_moves(const Model& model) {
  IntegratorPlant plant(model);
  Stepper stepper(model, plant, 1);
  std::vector<long> first(static_cast<std::size_t>(model.follower_count()), -1);
  while (!stepper.step({}).stop) {
    for (int i = 0; i < model.follower_count(); ++i) {
      if (first[i] < 0 && stepper.state().estimate[i] != Vec2::Zero()) {
        first[i] = stepper.state().step;
      }
    }
  }
  return first;
}

TEST(Network, ALeaderStepReachesDepthKExactlyKDelaysLater) {
  const std::vector<long> ideal = first_moves(load_scene_text(tree_scene(""), "tree.yaml"));
  const int depth[] = {1, 2, 2, 3, 4};
  for (long d : {1L, 7L, 40L}) {
    const std::string network =
        "network: {delay: " + std::to_string(static_cast<double>(d) * 1e-3) + "}\n";
    const std::vector<long> delayed =
        first_moves(load_scene_text(tree_scene(network), "tree.yaml"));
    for (int i = 0; i < 5; ++i) {
      ASSERT_GE(ideal[i], 0) << "follower " << i + 1 << " never heard the step";
      EXPECT_EQ(delayed[i] - ideal[i], depth[i] * d) << "follower " << i + 1 << ", d = " << d;
    }
  }
}

// A star of 25 followers all receiving the leader: 25 messages per step.
std::string star_scene(const std::string& network, double duration) {
  std::ostringstream s;
  s << "time: {t0: 0, dt: 1.0e-3, duration: " << duration << "}\n"
    << "parameters: {gamma: 0, k_w: 0, safety: false}\n"
    << "leader: {start: [0, 0], input: [\"1\", \"0\"]}\nfollowers:\n";
  for (int i = 0; i < 25; ++i) {
    s << "  - {start: [" << i << ", 2], offset: [" << i << ", 2]}\n";
  }
  s << "graph:\n  edges: [";
  for (int i = 0; i < 25; ++i) s << (i ? ", " : "") << "[L, \"" << i + 1 << "\"]";
  s << "]\n" << network;
  return s.str();
}

TEST(Network, LostMessagesMatchTheirProbability) {
  const Model model = load_scene_text(star_scene("network: {loss: 0.3}\n", 4.999), "star.yaml");
  RunEnd end;
  testing::run_metrics(model, &end);
  const double n = static_cast<double>(end.network.sent);
  ASSERT_GE(n, 1e5);
  EXPECT_EQ(end.network.delivered + end.network.dropped, end.network.sent);  // no delay
  // The 99.9 % interval of a binomial of n draws: 3.29 standard deviations.
  const double p = 0.3;
  const double fraction = static_cast<double>(end.network.dropped) / n;
  EXPECT_NEAR(fraction, p, 3.29 * std::sqrt(p * (1 - p) / n)) << end.network.dropped << " of " << n;
}

// Gilbert-Elliott with every message lost in the bad state and none in the good: a burst of
// losses lasts as long as the bad state, geometric with mean 1 / p_bad_to_good messages.
TEST(Network, BurstyLossHasTheChainsMeanBurstLength) {
  const double to_bad = 0.02, to_good = 0.25;
  const Model model = load_scene_text(
      star_scene("network: {loss: {gilbert_elliott: {p_good_to_bad: 0.02, p_bad_to_good: 0.25, "
                 "loss_good: 0, loss_bad: 1}}}\n",
                 4.999),
      "star.yaml");
  IntegratorPlant plant(model);
  Stepper stepper(model, plant, 1);
  // With no delay a link's held value is of this step exactly when this step's message arrived.
  std::vector<long> run(model.network.links.size(), 0);
  std::vector<long> bursts;
  long messages = 0, lost = 0;
  while (!stepper.step({}).stop) {
    const State& s = stepper.state();
    for (std::size_t l = 0; l < run.size(); ++l) {
      ++messages;
      if (s.heard_sent_step[l] == s.step - 1) {
        if (run[l] > 0) bursts.push_back(run[l]);
        run[l] = 0;
      } else {
        ++run[l];
        ++lost;
      }
    }
  }
  ASSERT_GE(messages, 100000);
  ASSERT_GE(bursts.size(), 1000u);
  double mean = 0;
  for (long b : bursts) mean += static_cast<double>(b);
  mean /= static_cast<double>(bursts.size());
  const double expected = 1 / to_good;
  const double sigma =
      std::sqrt((1 - to_good) / (to_good * to_good) / static_cast<double>(bursts.size()));
  EXPECT_NEAR(mean, expected, 3.29 * sigma);
  const double loss = to_bad / (to_bad + to_good);
  EXPECT_NEAR(static_cast<double>(lost) / static_cast<double>(messages), loss, 0.01);
  EXPECT_NEAR(model.network.def.loss.mean_loss(), loss, 1e-15);
}

// The counters of every link and the totals, for comparing two runs.
std::vector<std::int64_t> counters_of(const Model& model, long steps, int threads) {
  IntegratorPlant plant(model);
  Stepper stepper(model, plant, threads);
  for (long k = 0; k < steps && !stepper.step({}).stop; ++k) {
  }
  std::vector<std::int64_t> out;
  for (const LinkCounters& c : stepper.network_stage().links()) {
    out.insert(out.end(), {c.sent, c.delivered, c.dropped, c.max_age_steps, c.age_sum_steps,
                           c.steps_in_range});
  }
  const NetworkTotals t = stepper.network_stage().totals();
  out.insert(out.end(), {t.sent, t.delivered, t.dropped, t.leader_unreachable_steps});
  return out;
}

// Every imperfection of the network on, on 1100 followers of swarm-1k-range (the pool splits
// them from 1024; links cut by range as the swarm forms): two threads give the bits and the
// counters of one; the same seed the same bits, another seed others.
TEST(Network, ThreadsChangeNoBitAndTheSeedReproducesTheRun) {
  const std::vector<Override> network = {
      {"network",
       "{delay: {uniform: [0.0025, 0.02]}, loss: {gilbert_elliott: {p_good_to_bad: 0.05, "
       "p_bad_to_good: 0.3}}, rate: 200, trigger: 0.00001, range: 1.25, seed: 11}"},
      {"duration", "0.25"},
      {"generate.followers.count", "1100"}};
  const Model model = load_scene("swarm-1k-range", network);
  const long steps = 100;
  const std::vector<double> one = network_trace(model, steps, 1);
  EXPECT_TRUE(same_bits(one, network_trace(model, steps, 2)));
  EXPECT_TRUE(same_bits(one, network_trace(model, steps, 1)));
  const std::vector<std::int64_t> counted = counters_of(model, steps, 1);
  EXPECT_EQ(counted, counters_of(model, steps, 2));
  // The range cut some messages, and the losses others (totals: sent, delivered, dropped).
  const std::size_t totals = counted.size() - 4;
  EXPECT_GT(counted[totals + 2], 0) << "nothing dropped: the test would not see a cut or a loss";
  std::vector<Override> other = network;
  other[0].value.replace(other[0].value.find("seed: 11"), 8, "seed: 12");
  EXPECT_FALSE(same_bits(one, network_trace(load_scene("swarm-1k-range", other), steps, 1)));
}

// Whatever the delays, on any graph (cycles included), a follower's next estimate lies in the
// box of its own estimate and what it holds of its senders, widened by gamma dt: the observer
// step is a convex combination of them plus the switching term.
RC_GTEST_PROP(NetworkObserver, StaysInTheHullOfWhatItHearsWhateverTheDelays, ()) {
  const int n = *rc::gen::inRange(2, 9);
  const auto seed = *rc::gen::arbitrary<std::uint32_t>();
  const int max_delay = *rc::gen::inRange(0, 60);
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> coordinate(-5, 5);
  std::ostringstream s;
  s << "time: {t0: 0, dt: 1.0e-3, duration: 0.4}\n"
    << "parameters: {T: 0.2, gamma: 3, safety: false}\n"
    << "leader: {start: [0, 0], input: [\"2*sin(3*t)\", \"2*cos(2*t)\"]}\nfollowers:\n";
  for (int i = 0; i < n; ++i) {
    s << "  - {start: [" << 3 * i << ", 0], offset: [" << 3 * i << ", 0], initial_estimate: ["
      << coordinate(random) << ", " << coordinate(random) << "]}\n";
  }
  // A ring (every follower in a cycle), the leader into follower 1, and random chords.
  s << "graph:\n  edges: [[L, \"1\"]";
  std::set<std::pair<int, int>> edges;
  for (int i = 0; i < n; ++i) edges.insert({i, (i + 1) % n});
  for (int extra = 0; extra < n; ++extra) {
    const int a = static_cast<int>(random() % n), b = static_cast<int>(random() % n);
    if (a != b) edges.insert({a, b});
  }
  for (auto [a, b] : edges) s << ", [\"" << a + 1 << "\", \"" << b + 1 << "\"]";
  s << "]\nnetwork:\n  delay: {uniform: [0, " << max_delay * 1e-3 << "]}\n  seed: " << seed
    << "\n  edges:\n";
  for (auto [a, b] : edges) {
    const int d = static_cast<int>(random() % (max_delay + 1));
    s << "    - {from: \"" << a + 1 << "\", to: \"" << b + 1 << "\", delay: " << d * 1e-3 << "}\n";
  }
  const Model model = load_scene_text(s.str(), "ring.yaml");
  IntegratorPlant plant(model);
  Stepper stepper(model, plant, 1);
  const double slack = model.dt * model.params.gamma + 1e-12;
  const Graph& g = model.graph;
  for (;;) {
    const std::vector<Vec2> before = stepper.state().estimate;
    if (stepper.step({}).stop) break;
    const State& now = stepper.state();  // heard: what step k delivered; estimate: step k's result
    for (int i = 0; i < n; ++i) {
      Vec2 low = before[i], high = before[i];
      const auto widen = [&](const Vec2& v) {
        low = low.cwiseMin(v);
        high = high.cwiseMax(v);
      };
      for (std::int64_t slot = g.first_slot(i); slot < g.first_slot(i + 1); ++slot) {
        widen(now.heard[static_cast<std::size_t>(slot)]);
      }
      if (const int l = model.network.leader_link[i]; l >= 0) widen(now.heard[l]);
      const Vec2& next = now.estimate[i];
      RC_ASSERT(next.allFinite());
      for (int c = 0; c < 2; ++c) {
        RC_ASSERT(next[c] >= low[c] - slack);
        RC_ASSERT(next[c] <= high[c] + slack);
      }
    }
  }
}

// leader_unreachable_time against a recomputation from trajectory.csv: at every recorded step,
// the links within range, and whether every follower has a path from the leader over them.
TEST(Network, LeaderUnreachableTimeIsTheRecomputedOne) {
  const std::string out = testing::fresh_directory("unreachable").string();
  const double range = 1.2;
  const std::string command = std::string(PTNSB_BINARY) +
                              " run paper-corrected --no-video --no-figures --no-viewer --quiet "
                              "--force --every 1 --out " +
                              out + " --set 'network={range: 1.2}' 2>/dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream csv(out + "/trajectory.csv");
  std::string line;
  std::getline(csv, line);  // header: t,agent,x,y,...
  std::map<double, std::map<int, Vec2>> at;
  while (std::getline(csv, line)) {
    std::stringstream row(line);
    std::string t, agent, x, y;
    std::getline(row, t, ',');
    std::getline(row, agent, ',');
    std::getline(row, x, ',');
    std::getline(row, y, ',');
    at[std::stod(t)][std::stoi(agent)] = Vec2(std::stod(x), std::stod(y));
  }
  const Model model = load_scene("paper-corrected");
  long unreachable = 0;
  for (const auto& [t, positions] : at) {
    // The chain L -> 1 -> 2 -> 3 -> 4: a follower is reached while every link before it is in
    // range (agent 0 is the leader).
    bool reached = true;
    for (int i = 1; i <= model.follower_count() && reached; ++i) {
      reached = (positions.at(i) - positions.at(i - 1)).norm() <= range;
    }
    if (!reached) ++unreachable;
  }
  ASSERT_EQ(static_cast<long>(at.size()), model.step_count() + 1);
  std::ifstream summary_file(out + "/summary.json");
  std::stringstream text;
  text << summary_file.rdbuf();
  const std::string summary = text.str();
  const std::string key = "\"leader_unreachable_time\": ";
  const std::size_t where = summary.find(key);
  ASSERT_NE(where, std::string::npos);
  const double reported = std::stod(summary.substr(where + key.size()));
  EXPECT_GT(unreachable, 0) << "the range should cut some link in this run";
  EXPECT_NEAR(reported, static_cast<double>(unreachable) * model.dt, 1e-9);
}

// received.csv's rows of one run folder: per recorded step, one (t, sender, receiver, age) per
// link.
struct ReceivedRow {
  double t = 0;
  std::string sender, receiver;
  double age = 0;
};
std::vector<ReceivedRow> read_received(const std::string& dir) {
  std::ifstream csv(dir + "/received.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "t,sender,receiver,age");
  std::vector<ReceivedRow> rows;
  while (std::getline(csv, line)) {
    std::stringstream row(line);
    ReceivedRow r;
    std::string t, age;
    std::getline(row, t, ',');
    std::getline(row, r.sender, ',');
    std::getline(row, r.receiver, ',');
    std::getline(row, age, ',');
    r.t = std::stod(t);
    r.age = std::stod(age);
    rows.push_back(r);
  }
  return rows;
}

// `ptnsb run ARGUMENTS`; "" when it succeeds, else its exit status and stderr (for the failure).
std::string run_ptnsb(const std::string& arguments) {
  const std::string err = testing::fresh_directory("received-stderr").string() + "/stderr";
  const std::string command = std::string(PTNSB_BINARY) +
                              " run --no-video --no-figures --no-viewer --quiet --force " +
                              arguments + " 2>" + err;
  const int status = std::system(command.c_str());
  return status == 0
             ? std::string()
             : command + ": status " + std::to_string(status) + ": " + testing::read_file(err);
}

// A fixed delay of d: every receiver holds a value exactly d old once the first message arrives,
// and until then its senders' values of t0 (age t - t0).
TEST(Network, ReceivedAgesAreTheDelayOnceTheFirstMessageArrives) {
  const std::string out = testing::fresh_directory("received-delay").string();
  ASSERT_EQ("", run_ptnsb("paper-delay --every 1 --set duration=0.2 --out " + out));
  const Model model = load_scene("paper-delay");
  const std::vector<ReceivedRow> rows = read_received(out);
  const std::size_t links = model.network.links.size();
  ASSERT_EQ(links, 4u);  // L -> 1 -> 2 -> 3 -> 4
  ASSERT_EQ(rows.size(), links * static_cast<std::size_t>(std::lround(0.2 / model.dt) + 1));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double t = rows[r].t - model.params.t0;
    EXPECT_NEAR(rows[r].age, std::min(t, 0.05), 1e-12)
        << "t = " << rows[r].t << ", " << rows[r].sender << " -> " << rows[r].receiver;
  }
  // links.csv's order: the follower links, then the leader's.
  EXPECT_EQ(rows[0].sender + ">" + rows[0].receiver, "1>2");
  EXPECT_EQ(rows[3].sender + ">" + rows[3].receiver, "L>1");
}

// Bursty loss: a link's oldest value over received.csv's steps is links.csv's max_age, and
// received.csv is only there for a run with a network (a folder run again without one loses it).
TEST(Network, ReceivedAgesAgreeWithTheLinkCounters) {
  const std::string out = testing::fresh_directory("received-lossy").string();
  ASSERT_EQ("", run_ptnsb("paper-lossy --every 1 --out " + out));
  const std::vector<ReceivedRow> rows = read_received(out);
  std::map<std::pair<std::string, std::string>, double> oldest;
  for (const ReceivedRow& r : rows) {
    double& o = oldest[{r.sender, r.receiver}];
    o = std::max(o, r.age);
  }
  std::ifstream links(out + "/links.csv");
  std::string line;
  std::getline(links, line);
  int compared = 0;
  while (std::getline(links, line)) {
    std::vector<std::string> f;
    std::stringstream row(line);
    for (std::string field; std::getline(row, field, ',');) f.push_back(field);
    ASSERT_EQ(f.size(), 8u) << line;
    const double max_age = std::stod(f[6]);
    EXPECT_GT(max_age, 0.002) << "the loss should leave some value old: " << line;
    EXPECT_NEAR(oldest.at({f[0], f[1]}), max_age, 1e-12) << line;
    ++compared;
  }
  EXPECT_EQ(compared, 4);
  // The run's disk estimate counts received.csv at no less than its size.
  workflow::RunSize size = workflow::run_size_of(load_scene("paper-lossy"));
  size.every = 1;
  EXPECT_GE(workflow::estimate_outputs(size).received_bytes,
            static_cast<double>(std::filesystem::file_size(out + "/received.csv")));
  ASSERT_EQ("", run_ptnsb("paper-corrected --every 10 --out " + out));
  EXPECT_FALSE(std::filesystem::exists(out + "/received.csv"));
  EXPECT_FALSE(std::filesystem::exists(out + "/links.csv"));
}

// The check's worst-case lag (every link holding its oldest value at once, one step more per
// hop from a follower, times sup |u_L|) bounds the largest formation error the run settles at: a
// chain of four, the leader at 5 m/s. Without delays the hops alone give 3 dt.
TEST(Network, TheCheckPredictsTheLagTheRunShows) {
  // First order in the lag: at 0.1 s per link (0.4 s in all) the run's 2.36 m is 18 % above it.
  for (const char* network : {"{delay: 0}", "{delay: 0.02}", "{delay: 0.05, rate: 250}",
                              "{rate: 100}", "{rate: 50, delay: 0.01}"}) {
    const Model model = load_scene("paper-corrected", std::vector<Override>{{"network", network}});
    const CheckReport report = check_scene(model);
    const RunMetrics run = testing::run_metrics(model);
    ASSERT_GT(report.network_worst_lag_error, 0) << network;
    // A bound (first order), which the hold of one link's oldest value by the next need not
    // meet exactly: within 5 % (and the switching term's few mm) above it and 15 % below.
    const double measured = run.max_formation_error_after_prescribed_time;
    EXPECT_LE(measured, 1.05 * report.network_worst_lag_error + 0.005) << network;
    EXPECT_GE(measured, 0.85 * report.network_worst_lag_error) << network;
  }
  const CheckReport fixed = check_scene(
      load_scene("paper-corrected", std::vector<Override>{{"network", "{delay: 0.05}"}}));
  EXPECT_DOUBLE_EQ(fixed.network_max_lag, fixed.network_worst_lag);
  EXPECT_NEAR(fixed.network_max_lag, 4 * 0.05 + 3e-3, 1e-12);
  const CheckReport lossy =
      check_scene(load_scene("paper-corrected", std::vector<Override>{{"network", "{loss: 0.2}"}}));
  EXPECT_TRUE(std::isinf(lossy.network_worst_lag_error));
  EXPECT_NEAR(lossy.network_max_lag, 4 * 0.25e-3 + 3e-3, 1e-12);  // a quarter step per link
}

// The check's mean age of what a link holds against the run's, under losses: independent ones
// (p / (1 - p) messages lost in a row before now) and the Gilbert-Elliott bursts of paper-lossy
// (the chain's own runs, 4.5 times more than independent losses of the same rate would give).
TEST(Network, TheCheckKnowsTheMeanAgeOfWhatALossyLinkHolds) {
  for (const char* loss : {"{loss: 0.3}",
                           "{loss: {gilbert_elliott: {p_good_to_bad: 0.02, "
                           "p_bad_to_good: 0.2}}}"}) {
    // 60 s: bursts are long against the messages of a short run; the links' mean pooled.
    const Model model =
        load_scene("paper-corrected", std::vector<Override>{{"network", loss}, {"duration", "60"}});
    const CheckReport report = check_scene(model);
    RunEnd end;
    testing::run_metrics(model, &end);
    ASSERT_EQ(end.links.size(), report.network_link_mean_age.size());
    double measured = 0, predicted = 0;
    for (std::size_t l = 0; l < end.links.size(); ++l) {
      measured += static_cast<double>(end.links[l].age_sum_steps) /
                  static_cast<double>(end.network.steps) * model.dt;
      // The check's age has the hop's step from a follower: the run's does not.
      predicted += report.network_link_mean_age[l] -
                   (model.network.links[l].sender == kLeader ? 0.0 : model.dt);
    }
    EXPECT_NEAR(measured, predicted, 0.1 * predicted) << loss;
  }
  // Losses, a trigger or a range leave the lag without a bound; a link that never delivers
  // leaves its followers stale.
  for (const char* unbounded : {"{loss: 0.1}", "{trigger: 0.01}", "{range: 100}"}) {
    EXPECT_TRUE(std::isinf(
        check_scene(load_scene("paper-corrected", std::vector<Override>{{"network", unbounded}}))
            .network_worst_lag_error))
        << unbounded;
  }
  const CheckReport never =
      check_scene(load_scene("paper-corrected", std::vector<Override>{{"network",
                                                                       "{edges: [{from: "
                                                                       "\"2\", to: \"3\", "
                                                                       "loss: 1}]}"}}));
  EXPECT_TRUE(std::isinf(never.network_max_lag));
  EXPECT_TRUE(std::isinf(never.network_lag[3]));  // 4 hears 3, which hears the dead link
  EXPECT_TRUE(std::isfinite(never.network_lag[1]));
}

TEST(Network, TheCheckWarnsOfFollowersOutOfReachAtTheStart) {
  const Model model =
      load_scene("paper-corrected", std::vector<Override>{{"network", "{range: 0.55}"}});
  const CheckReport report = check_scene(model);
  // L (0, 0) -> 1 (0.5, 0.3) is 0.58 m: the whole chain is cut from the leader.
  EXPECT_EQ(report.network_unreachable_at_start, (std::vector<int>{0, 1, 2, 3}));
  bool warned = false;
  for (const Finding& f : report.findings) warned |= f.code == "network_unreachable_at_start";
  EXPECT_TRUE(warned);
  EXPECT_TRUE(
      check_scene(load_scene("paper-corrected", std::vector<Override>{{"network", "{range: 0.8}"}}))
          .network_unreachable_at_start.empty());
}

// A network that loses every message: every follower's estimate keeps its start, which the check
// says (it once divided by zero on the empty system of followers that hear anything), and the run
// goes to its end.
TEST(Network, ANetworkThatDeliversNothingIsWarnedOfAndRuns) {
  const Model model =
      load_scene("paper-corrected", std::vector<Override>{{"network", "{loss: 1}"}});
  const CheckReport report = check_scene(model);
  bool warned = false;
  for (const Finding& f : report.findings) warned |= f.code == "network_never_delivers";
  EXPECT_TRUE(warned);
  EXPECT_TRUE(std::isinf(report.network_max_lag));
  RunEnd end;
  testing::run_metrics(model, &end);
  EXPECT_EQ(end.status, RunStatus::completed) << end.reason;
  EXPECT_EQ(end.network.delivered, 0);
}

// The run's memory estimate counts the network's buffers as the stage allocates them: every
// sender's past values over the largest delay, every link's arrival slots and counters, and what
// each link holds in the state.
TEST(Network, TheMemoryEstimateIsWhatTheStageAllocates) {
  const Model model = load_scene(
      "paper-corrected", std::vector<Override>{{"network", "{delay: {uniform: [0, 0.05]}}"}});
  const NetworkStage stage(model);
  const State state = State::initial(model);
  EXPECT_EQ(NetworkStage::memory_estimate(model), stage.memory_bytes() +
                                                      state.heard.size() * sizeof(Vec2) +
                                                      state.heard_sent_step.size() * sizeof(long));
  // 5 senders and 4 links over 51 steps of delay: the history dominates.
  EXPECT_EQ(stage.memory_bytes(),
            5 * 51 * 16 + 5 + 4 * 16 + 4 * 51 * 12 + 2 * 4 + 4 * sizeof(LinkCounters));
  EXPECT_EQ(NetworkStage::memory_estimate(load_scene("paper-corrected")), 0u);
  // A delay longer than the run keeps no more than the run: its messages never arrive.
  const Model endless = load_scene(
      "paper-corrected", std::vector<Override>{{"network", "{delay: 1000}"}, {"duration", "0.1"}});
  const NetworkStage never(endless);
  EXPECT_EQ(NetworkStage::memory_estimate(endless),
            never.memory_bytes() + 4 * (sizeof(Vec2) + sizeof(long)));
  EXPECT_LT(never.memory_bytes(), 5 * 101 * 16 + 4 * 101 * 12 + 1000u);
  RunEnd end;
  testing::run_metrics(endless, &end);
  EXPECT_EQ(end.network.delivered, 0);
  EXPECT_EQ(end.network.sent, 4 * 101);
}

}  // namespace
}  // namespace ptnsb
