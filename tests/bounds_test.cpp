// docs/bounds.md: every input that sizes threads, memory, disk or time, each tested at its bound
// and one past it. Nothing here runs a big scene: a test at a bound that would be slow to run is
// stopped just after the bound was passed (by the loader's next check, or by the disk estimate with
// PTNSB_TEST_FREE_DISK_BYTES=0), so that only the bound itself is measured.
#include <sys/stat.h>

#include <box2d/box2d.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "base/thread_pool.hpp"
#include "ptnsb/base/text_file.hpp"
#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/model/compile.hpp"
#include "ptnsb/plant/formation_plugin.hpp"
#include "ptnsb/scene/procedural.hpp"
#include "test_support.hpp"
#include "workflow/output_estimate.hpp"

namespace ptnsb {
namespace {

namespace fs = std::filesystem;
using testing::read_file;
using testing::scene_error_of;

// ---------------------------------------------------------------------------------------------
// The real program.

struct Outcome {
  int status = -1;  ///< exit status, -1 if it did not exit normally
  std::string err;  ///< stderr
  fs::path out;     ///< its --out
};

/// `ptnsb run ARGS --out DIR/out` in a fresh DIR, with `environment` ("NAME=value ...") set.
Outcome run_ptnsb(const std::string& args, const std::string& environment = "") {
  static int count = 0;
  const fs::path dir = fs::temp_directory_path() / ("ptnsb_bounds_" + std::to_string(::getpid()) +
                                                    "_" + std::to_string(count++));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string command = "cd '" + dir.string() + "' && env " + environment +
                              " '" PTNSB_BINARY "' run " + args +
                              " --out out > /dev/null 2> err.txt";
  const int status = std::system(command.c_str());
  Outcome o;
  o.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.err = read_file(dir / "err.txt");
  o.out = dir / "out";
  return o;
}

// A quick run of the default scene: 11 steps, nothing drawn.
const std::string kQuick = "paper-corrected --duration 0.01 --no-video --no-figures";
// Refuses every run after its checks: the estimate reports no free space.
const std::string kNoDisk = "PTNSB_TEST_FREE_DISK_BYTES=0";
const std::string kDiskRefusal = "ptnsb: the outputs would take about ";

// ---------------------------------------------------------------------------------------------
// --threads, and the pool.

TEST(BoundsThreads, AboveTheHardwareThreadsIsRefusedAtOnceNamingTheLimit) {
  // Refused by the parser, before any scene is loaded: a scene that does not exist goes unread.
  const Outcome o = run_ptnsb("no-such-scene.yaml --threads 100000");
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_FALSE(testing::contains(o.err, "no-such-scene")) << o.err;
  const int limit = ThreadPool::hardware_threads();
  EXPECT_TRUE(testing::contains(o.err, "--threads: expected 0 (all hardware threads) to " +
                                           std::to_string(limit) +
                                           " (the hardware threads of this machine), got '100000'"))
      << o.err;
  EXPECT_FALSE(fs::exists(o.out));
}

TEST(BoundsThreads, TheHardwareThreadsRunAndOneMoreIsRefused) {
  const int limit = ThreadPool::hardware_threads();
  const Outcome at = run_ptnsb(kQuick + " --threads " + std::to_string(limit));
  ASSERT_EQ(at.status, 0) << at.err;
  // 4 followers: one thread can do all the work, and the summary says so.
  EXPECT_EQ(nlohmann::json::parse(read_file(at.out / "summary.json"))["threads"], 1);
  const Outcome zero = run_ptnsb(kQuick + " --threads 0");
  EXPECT_EQ(zero.status, 0) << zero.err;
  const Outcome past = run_ptnsb(kQuick + " --threads " + std::to_string(limit + 1));
  EXPECT_EQ(past.status, 2) << past.err;
  EXPECT_TRUE(testing::contains(past.err, "--threads: expected 0")) << past.err;
}

TEST(BoundsThreads, UsefulThreadsAreCappedByItemsPer512AndByTheHardware) {
  const int hardware = ThreadPool::hardware_threads();
  EXPECT_EQ(ThreadPool::useful_threads(100000, 4), 1);
  EXPECT_EQ(ThreadPool::useful_threads(100000, std::int64_t{1} << 40), hardware);
  EXPECT_EQ(ThreadPool::useful_threads(0, std::int64_t{1} << 40), hardware);
  EXPECT_EQ(ThreadPool::useful_threads(1, std::int64_t{1} << 40), 1);
  // At the bound: 512 k items give k threads; one item fewer gives k - 1.
  for (int k = 2; k <= std::min(hardware, 8); ++k) {
    EXPECT_EQ(ThreadPool::useful_threads(k, 512 * k), k);
    EXPECT_EQ(ThreadPool::useful_threads(k, 512 * k - 1), k - 1);
  }
  EXPECT_EQ(ThreadPool::useful_threads(2, 1023), 1);
}

/// Threads of this process, from /proc/self/status.
int process_threads() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("Threads:", 0) == 0) return std::stoi(line.substr(8));
  }
  return -1;
}

/// A plug-in over `n` circle bodies on a grid 1 m apart, asking for `threads` threads.
int plugin_threads_started(int n, int threads, int* reported) {
  b2World world(b2Vec2(0, 0));
  FormationDef def;
  for (int i = 0; i < n; ++i) {
    b2BodyDef body;
    body.type = b2_dynamicBody;
    body.position.Set(static_cast<float>(i % 64), static_cast<float>(i / 64));
    b2Body* b = world.CreateBody(&body);
    b2CircleShape circle;
    circle.m_radius = 0.1f;
    b->CreateFixture(&circle, 1.0f);
    def.bodies.push_back(b);
    def.offsets.emplace_back(i % 64, i / 64);
    def.edges.push_back({i - 1, i, 1.0});
  }
  def.threads = threads;
  const int before = process_threads();
  FormationPlugin plugin(def);
  const int after = process_threads();
  *reported = plugin.threads();
  return after - before;
}

TEST(BoundsThreads, APluginAskedForHugeThreadCountsStartsOnlyUsefulOnes) {
  ASSERT_GT(process_threads(), 0);
  // A sanitizer's runtime (ThreadSanitizer's) starts a thread of its own at the first thread a
  // program creates: create and join one first, so that only the pool's workers are counted.
  std::thread([] {}).join();
  int reported = 0;
  EXPECT_EQ(plugin_threads_started(4, 100000, &reported), 0);
  EXPECT_EQ(reported, 1);
  const int hardware = ThreadPool::hardware_threads();
  const int started = plugin_threads_started(2048, 100000, &reported);
  EXPECT_EQ(reported, std::min(hardware, 4));  // 2048 / 512
  EXPECT_EQ(started, reported - 1);            // the calling thread is block 0
}

// ---------------------------------------------------------------------------------------------
// Scene size, steps, follower counts and the other generated counts: the loader.

const char* const kSmall = R"(time: {dt: 0.01, duration: 1}
parameters: {gamma: 1, R: 0.5}
leader: {input: ["0", "0"]}
followers:
  - {start: [0, 0], offset: [1, 0]}
graph: {type: chain}
)";

TEST(BoundsScene, SixteenMebibytesOfTextLoadAndOneByteMoreIsRefused) {
  std::string text = kSmall;
  text += '#';
  text.resize(kMaxSceneBytes - 1, 'x');  // a comment up to the bound
  text += '\n';
  ASSERT_EQ(text.size(), std::size_t{16} << 20);
  EXPECT_EQ(load_scene_text(text, "big.yaml").follower_count(), 1);
  text += '\n';
  EXPECT_EQ(scene_error_of(text),
            "bad.yaml: the scene is 16777217 bytes, more than the 16777216 (16 MiB) the loader "
            "reads; generate large swarms with `generate:` (docs/scenes.md, \"Procedural "
            "scenes\")");
  // A file is measured before it is read: a sparse file takes no disk.
  const fs::path path = fs::temp_directory_path() / ("ptnsb_big_" + std::to_string(::getpid()));
  std::ofstream(path) << kSmall;
  fs::resize_file(path, 40ull << 30);  // 40 GiB, reading it would exhaust the memory
  try {
    load_scene_file(path);
    ADD_FAILURE() << "a 40 GiB scene file was accepted";
  } catch (const SceneError& e) {
    EXPECT_TRUE(testing::contains(e.what(), "the scene is 42949672960 bytes, more than"))
        << e.what();
  }
  fs::remove(path);
}

// read_text_file (base/text_file.hpp): what the scene layer, and any reader of files from someone
// else, reads through. Regular files only, the size checked before a byte is read.
TEST(BoundsFiles, ReadTextFileReadsUpToTheLimitAndRefusesWhatIsNotARegularFile) {
  const fs::path dir = testing::fresh_directory("text_file");
  const fs::path file = dir / "f.txt";
  std::ofstream(file, std::ios::binary) << std::string(100, 'x');
  EXPECT_EQ(read_text_file(file, 100, "scene file"), std::string(100, 'x'));
  EXPECT_EQ(read_text_file(file, 1000, "scene file").size(), 100u);
  auto error = [](const fs::path& path, std::uintmax_t limit) {
    try {
      read_text_file(path, limit, "scene file");
    } catch (const TextFileError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error(file, 99),
            file.string() + ": the scene file is 100 bytes, more than the limit of 99 bytes");
  EXPECT_EQ(error(dir, 99), dir.string() + ": is a directory; expected a scene file");
  EXPECT_EQ(error("/dev/zero", 99),
            "/dev/zero: is a character device, not a regular file; expected a scene file");
  EXPECT_EQ(error(dir / "missing", 99),
            (dir / "missing").string() + ": cannot open the scene file: No such file or directory");
  const fs::path fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(error(fifo, 99),
            fifo.string() + ": is a FIFO, not a regular file; expected a scene file");
  // A link is followed: to a regular file it reads, to a device it is refused.
  fs::create_symlink(file, dir / "link");
  EXPECT_EQ(read_text_file(dir / "link", 100, "scene file").size(), 100u);
  fs::create_symlink("/dev/zero", dir / "zero");
  EXPECT_EQ(error(dir / "zero", 99), (dir / "zero").string() +
                                         ": is a character device, not a regular file; expected "
                                         "a scene file");
  // Measured before it is read: a 40 GiB sparse file is refused at once.
  fs::resize_file(file, 40ull << 30);
  try {
    read_text_file(file, kMaxSceneBytes, "scene file");
    ADD_FAILURE() << "a 40 GiB file was read";
  } catch (const TextFileError& e) {
    EXPECT_EQ(e.kind(), TextFileError::Kind::too_large);
    EXPECT_EQ(e.size(), 40ull << 30);
    EXPECT_EQ(e.limit(), kMaxSceneBytes);
  }
  fs::remove_all(dir);
}

// Obstacles, explicit and generated together: 1e5 compile, one more is refused (1e6 took 571 MB
// and 173 s to run two steps).
TEST(BoundsScene, AHundredThousandObstaclesCompileAndOneMoreIsRefused) {
  ModelDef def;
  def.duration = 0.01;
  def.followers.push_back(Follower{});
  def.followers[0].start = Vec2(-10, 0);
  def.edges = {{kLeader, 0, 1.0}};
  def.leader_start = Vec2(-12, 0);
  for (std::size_t k = 0; k < kMaxObstacles; ++k) {
    def.obstacles.push_back(
        Obstacle::circle(Vec2(static_cast<double>(k % 1000), static_cast<double>(k / 1000)), 0.1));
  }
  EXPECT_EQ(compile(def).obstacles.size(), kMaxObstacles);
  def.obstacles.push_back(Obstacle::circle(Vec2(-5, -5), 0.1));
  try {
    compile(def);
    ADD_FAILURE() << "100001 obstacles compiled";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.path(), "obstacles");
    EXPECT_EQ(std::string(e.what()),
              "obstacles: expected at most 100000 obstacles (explicit and generated together; "
              "1e5 take about 130 MB and 3 s to set up, docs/bounds.md), got 100001");
  }
  // generate.obstacles.count is refused at the bound + 1 before a pillar is placed.
  const std::string generated = std::string(kSmall) +
                                "generate:\n  obstacles: {shape: pillars, count: 100001, radius: "
                                "0.1, box: [10, 10], center: [50, 50]}\n";
  EXPECT_TRUE(testing::contains(scene_error_of(generated), "generate.obstacles.count"))
      << scene_error_of(generated);
}

std::string with(const std::string& from, const std::string& to) {
  std::string text = kSmall;
  text.replace(text.find(from), from.size(), to);
  return text;
}

TEST(BoundsScene, ABillionStepsLoadAndOneMoreIsRefused) {
  // dt = 0.5 is exact: 5e8 / 0.5 is exactly 1e9.
  const Model at = load_scene_text(with("dt: 0.01, duration: 1", "dt: 0.5, duration: 5e8"), "a");
  EXPECT_EQ(at.step_count(), 1000000000L);
  EXPECT_EQ(scene_error_of(with("dt: 0.01, duration: 1", "dt: 0.5, duration: 500000000.5")),
            "bad.yaml:1:27: time.duration: duration / dt is 1000000001 steps, more than 1e9: "
            "expected a duration <= 5e+08 s for time.dt = 0.5 s, got '500000000.5'");
}

const char* const kGenerated = R"(time: {dt: 0.01, duration: 1}
leader: {input: ["0", "0"]}
generate:
  seed: 1
  followers:
    count: 10
    offsets: {shape: grid, spacing: 0.6}
    starts: {shape: jittered_offsets, jitter: 0.1}
  graph: {type: chain}
)";

std::string generated_swarm(const std::string& from, const std::string& to) {
  std::string text = kGenerated;
  text.replace(text.find(from), from.size(), to);
  return text;
}

TEST(BoundsScene, TenMillionGeneratedFollowersPassTheCountAndOneMoreIsRefused) {
  // At the bound the count is accepted and the offsets are laid out (160 MB); the start pattern
  // then refuses a jitter that lets bodies overlap, before anything bigger is built.
  std::string at = generated_swarm("count: 10", "count: 10000000");
  at.replace(at.find("jitter: 0.1"), 11, "jitter: 0.2");
  EXPECT_TRUE(
      testing::contains(scene_error_of(at),
                        "bad.yaml:8:13: generate.followers.starts: offset spacing - 2 sqrt(2) "
                        "jitter = "))
      << scene_error_of(at);
  EXPECT_EQ(scene_error_of(generated_swarm("count: 10", "count: 10000001")),
            "bad.yaml:6:12: generate.followers.count: expected an integer in [1, 10000000], got "
            "'10000001'");
}

TEST(BoundsScene, GeneratedColumnsTreeDegreeAndSeedAtTheirBoundsLoadAndPastThemAreRefused) {
  EXPECT_EQ(scene_error_of(generated_swarm("spacing: 0.6}", "spacing: 0.6, columns: 100000000}")),
            "no error");
  EXPECT_EQ(scene_error_of(generated_swarm("spacing: 0.6}", "spacing: 0.6, columns: 100000001}")),
            "bad.yaml:7:51: generate.followers.offsets.columns: expected an integer in [1, "
            "100000000], got '100000001'");
  EXPECT_EQ(scene_error_of(generated_swarm("{type: chain}", "{type: k_ary_tree, k: 1000000}")),
            "no error");
  EXPECT_EQ(scene_error_of(generated_swarm("{type: chain}", "{type: k_ary_tree, k: 1000001}")),
            "bad.yaml:9:32: generate.graph.k: expected an integer in [1, 1000000], got '1000001'");
  EXPECT_EQ(scene_error_of(generated_swarm("seed: 1", "seed: 9007199254740992")), "no error");
  // 2^53 + 1 reads as the double 2^53; 2^53 + 2 is the next one.
  EXPECT_EQ(scene_error_of(generated_swarm("seed: 1", "seed: 9007199254740994")),
            "bad.yaml:4:9: generate.seed: expected an integer in [0, 9007199254740992], got "
            "'9007199254740994'");
}

TEST(BoundsScene, ARandomBoxOfAHundredMillionCellsLoadsAndALargerOneIsRefused) {
  // min_spacing = sqrt(2) (printed to 17 digits, so exactly std::sqrt(2.0)): cells of side 1.
  const std::string box =
      "{shape: random_box, size: [10000, 10000], min_spacing: 1.4142135623730951}";
  EXPECT_EQ(scene_error_of(generated_swarm("{shape: jittered_offsets, jitter: 0.1}", box)),
            "no error");
  std::string larger = box;
  larger.replace(larger.find("10000,"), 6, "10000.5,");
  EXPECT_EQ(scene_error_of(generated_swarm("{shape: jittered_offsets, jitter: 0.1}", larger)),
            "bad.yaml:8:13: generate.followers.starts: the box is too large for its "
            "min_spacing: 10001 x 10000 cells of min_spacing / sqrt(2), more than 1e+08; shrink "
            "the box or raise min_spacing");
}

TEST(BoundsScene, SixtyFourLevelsOfBracketsParseAndSixtyFiveAreRefused) {
  const std::string at =
      std::string(kSmall) + "name: " + std::string(64, '[') + std::string(64, ']') + "\n";
  EXPECT_EQ(scene_error_of(at), "bad.yaml:7:7: name: expected a string, got a sequence");
  const std::string past =
      std::string(kSmall) + "name: " + std::string(65, '[') + std::string(65, ']') + "\n";
  EXPECT_EQ(scene_error_of(past),
            "bad.yaml:7:71: nesting deeper than 64 levels of [ ] and { }; a scene nests at most 4");
}

// ---------------------------------------------------------------------------------------------
// The check: formula sampling and Lemma 1.

TEST(BoundsCheck, FormulasAreSampledAtMostTwoHundredThousandTimes) {
  // dt = 0.5: 99999.5 s is 199999 steps, 200000 sample times; 100000 s is one more.
  const Model at =
      load_scene_text(with("dt: 0.01, duration: 1", "dt: 0.5, duration: 99999.5"), "a");
  const SampledBounds all = sample_bounds(at);
  EXPECT_EQ(all.stride, 1);
  EXPECT_EQ(all.samples, 200000);
  const Model past =
      load_scene_text(with("dt: 0.01, duration: 1", "dt: 0.5, duration: 100000"), "a");
  const SampledBounds half = sample_bounds(past);
  EXPECT_EQ(half.stride, 2);
  EXPECT_EQ(half.samples, 100001);
  // The budget holds for any length, the longest run included.
  const Model longest =
      load_scene_text(with("dt: 0.01, duration: 1", "dt: 0.5, duration: 5e8"), "a");
  EXPECT_LE(sample_bounds(longest).samples, kMaxFormulaSamples);
}

TEST(BoundsCheck, LemmaOneIsComputedUpToTwoThousandFollowersAndSkippedAbove) {
  const Model past = load_scene_text(generated_swarm("count: 10", "count: 2001"), "a");
  const Lemma1 skipped = compute_lemma1(past);
  EXPECT_FALSE(skipped.computed);
  EXPECT_EQ(skipped.why_not, "N = 2001 > 2000: the dense eigenvalue computation is skipped");
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  // One thread of dense Eigen: the sanitizers add nothing the release suite does not check, for
  // minutes of CI (162 s of CPU under TSan).
  GTEST_SKIP() << "the dense computation at N = 2000 takes about 7 s in release, minutes here";
#else
  const Model at = load_scene_text(generated_swarm("count: 10", "count: 2000"), "a");
  EXPECT_TRUE(compute_lemma1(at).computed);
#endif
}

// ---------------------------------------------------------------------------------------------
// `ptnsb run`: the trajectory, the frames and the video.

TEST(BoundsRun, EveryOneIsAcceptedAndZeroIsRefused) {
  const Outcome at = run_ptnsb(kQuick + " --every 1", kNoDisk);
  EXPECT_EQ(at.status, 2);
  EXPECT_TRUE(testing::contains(at.err,
                                "(139924 bytes: trajectory.csv 9.43 kB, viewer.html 65.6 kB, "
                                "followers.csv 904 bytes, "))
      << at.err;
  EXPECT_TRUE(testing::contains(at.err, "shrink them with --every K (now 1: 55 rows)")) << at.err;
  const Outcome past = run_ptnsb(kQuick + " --every 0", kNoDisk);
  EXPECT_EQ(past.status, 2);
  EXPECT_TRUE(testing::contains(past.err, "--every: expected a number > 0, got '0'")) << past.err;
}

TEST(BoundsRun, AMillionTrajectoryRowsAreRecordedWholeAndMoreAreDecimated) {
  // paper-corrected: 5 agents; 199.999 s at dt = 1e-3 is 200000 sample times, 1e6 rows.
  const Outcome at =
      run_ptnsb("paper-corrected --no-video --no-figures --duration 199.999", kNoDisk);
  EXPECT_FALSE(testing::contains(at.err, "trajectory.csv records one step in")) << at.err;
  EXPECT_TRUE(testing::contains(at.err, "--every K (now 1: 1000000 rows)")) << at.err;
  const Outcome past = run_ptnsb("paper-corrected --no-video --no-figures --duration 200", kNoDisk);
  EXPECT_TRUE(
      testing::contains(past.err,
                        "ptnsb: 4 followers x 200001 samples: trajectory.csv records one step in 2 "
                        "(choose with --every K, or --no-trajectory)"))
      << past.err;
  EXPECT_TRUE(testing::contains(past.err, "--every K (now 2: 500005 rows)")) << past.err;
}

#if PTNSB_HAVE_RENDER
TEST(BoundsRun, FramesOf8192PixelsAreAcceptedAndLargerOnesRefused) {
  const std::string frames = kQuick + " --frames";
  const Outcome at = run_ptnsb(frames + " --width 8192 --height 8192", kNoDisk);
  EXPECT_TRUE(testing::contains(at.err, kDiskRefusal)) << at.err;  // every size check passed
  const Outcome wide = run_ptnsb(frames + " --width 8193", kNoDisk);
  EXPECT_EQ(wide.status, 2);
  EXPECT_TRUE(
      testing::contains(wide.err, "ptnsb: render: width must be between 16 and 8192, got 8193"))
      << wide.err;
  const Outcome small = run_ptnsb(frames + " --width 16 --height 16", kNoDisk);
  EXPECT_TRUE(testing::contains(small.err, kDiskRefusal)) << small.err;
  const Outcome low = run_ptnsb(frames + " --height 15", kNoDisk);
  EXPECT_TRUE(
      testing::contains(low.err, "ptnsb: render: height must be between 16 and 8192, got 15"))
      << low.err;
}

TEST(BoundsRun, AThousandFramesPerSecondAreAcceptedAndMoreRefused) {
  const std::string frames = kQuick + " --frames";
  const Outcome at = run_ptnsb(frames + " --fps 1000", kNoDisk);
  EXPECT_TRUE(testing::contains(at.err, kDiskRefusal)) << at.err;
  const Outcome past = run_ptnsb(frames + " --fps 1000.5", kNoDisk);
  EXPECT_EQ(past.status, 2);
  EXPECT_TRUE(testing::contains(past.err, "ptnsb: render: fps must be in (0, 1000], got 1000.5"))
      << past.err;
}

TEST(BoundsRun, AMillionFramesAreDrawnAndMoreAreRefused) {
  const std::string frames = "paper-corrected --no-video --no-figures --frames --fps 1000";
  const Outcome at = run_ptnsb(frames + " --duration 999.999", kNoDisk);
  EXPECT_TRUE(testing::contains(at.err, kDiskRefusal)) << at.err;
  const Outcome past = run_ptnsb(frames + " --duration 1000", kNoDisk);
  EXPECT_EQ(past.status, 2);
  EXPECT_TRUE(testing::contains(
      past.err,
      "ptnsb: 1000001 frames (duration 1000 s x --fps 1000, plus the first), more "
      "than the 1000000 a run may draw (docs/bounds.md): lower --fps or "
      "--duration, or drop --frames; nothing was run"))
      << past.err;
  // Not asked for: the automatic video (30 frames per simulated second, whatever --fps) is left
  // out instead.
  const Outcome automatic =
      run_ptnsb("paper-corrected --no-figures --fps 1000 --duration 40000", kNoDisk);
  if (testing::contains(automatic.err, "'ffmpeg' is not installed")) GTEST_SKIP() << "no ffmpeg";
  EXPECT_TRUE(
      testing::contains(automatic.err,
                        "ptnsb: note: no video by default for more than 1000000 frames (30 per "
                        "simulated second); ask for it with --video"))
      << automatic.err;
  EXPECT_TRUE(testing::contains(automatic.err, kDiskRefusal)) << automatic.err;
}

TEST(BoundsRun, TwoHundredFollowersAreDrawnByDefaultAndMoreAreNot) {
  const std::string swarm = "'" PTNSB_SCENES_DIR "/swarm-1k.yaml' --duration 0.01 --no-figures";
  const Outcome at = run_ptnsb(swarm + " --set generate.followers.count=200", kNoDisk);
  if (testing::contains(at.err, "'ffmpeg' is not installed")) GTEST_SKIP() << "no ffmpeg";
  EXPECT_TRUE(testing::contains(at.err, ", video.mp4 ")) << at.err;
  const Outcome past = run_ptnsb(swarm + " --set generate.followers.count=201", kNoDisk);
  EXPECT_TRUE(
      testing::contains(past.err,
                        "ptnsb: note: no video by default for 201 followers (more than 200); ask "
                        "for it with --video"))
      << past.err;
  EXPECT_FALSE(testing::contains(past.err, ", video.mp4 ")) << past.err;
}
#endif

// ---------------------------------------------------------------------------------------------
// The estimates: disk and memory.

/// The exact figure a refusal printed after `before` ("... (123 bytes").
double figure_after(const std::string& text, const std::string& before) {
  const std::size_t at = text.find(before);
  if (at == std::string::npos) return -1;
  const std::size_t open = text.find('(', at + before.size());
  return open == std::string::npos ? -1 : std::stod(text.substr(open + 1));
}

TEST(BoundsDisk, OutputsThatJustFitRunAndOneByteLessIsRefused) {
  const Outcome probe = run_ptnsb(kQuick, kNoDisk);
  const double estimate = figure_after(probe.err, kDiskRefusal);
  ASSERT_GT(estimate, 0) << probe.err;
  const Outcome at = run_ptnsb(
      kQuick, "PTNSB_TEST_FREE_DISK_BYTES=" + std::to_string(static_cast<long>(estimate)));
  ASSERT_EQ(at.status, 0) << at.err;
  // The estimate errs high: the files written are smaller.
  std::uintmax_t written = 0;
  for (const auto& file : fs::recursive_directory_iterator(at.out)) {
    if (file.is_regular_file()) written += file.file_size();
  }
  EXPECT_LE(static_cast<double>(written), estimate);
  EXPECT_GT(static_cast<double>(written), estimate / 10);
  const Outcome past = run_ptnsb(
      kQuick, "PTNSB_TEST_FREE_DISK_BYTES=" + std::to_string(static_cast<long>(estimate) - 1));
  EXPECT_EQ(past.status, 2);
  EXPECT_TRUE(testing::contains(past.err,
                                "free on the file system of out; shrink them with --every K (now "
                                "1: 55 rows), --no-trajectory, --no-viewer; nothing was run"))
      << past.err;
  EXPECT_FALSE(fs::exists(past.out));
}

TEST(BoundsDisk, APetabyteTrajectoryIsRefusedOnARealDisk) {
  // 10001 agents x 1e9 + 1 steps x 170 bytes: no file system holds it, and no override is set.
  const Outcome o = run_ptnsb("'" PTNSB_SCENES_DIR
                              "/swarm-1k.yaml' --set generate.followers.count=10000 --dt 1e-3 "
                              "--duration 1e6 --every 1 --no-video --no-figures");
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_TRUE(testing::contains(o.err, kDiskRefusal + "1.7 PB (")) << o.err;
  EXPECT_TRUE(testing::contains(o.err,
                                "shrink them with --every K (now 1: 10001000010001 rows), "
                                "--no-trajectory, --no-viewer; nothing was run"))
      << o.err;
  EXPECT_FALSE(fs::exists(o.out));
}

TEST(BoundsMemory, ARunThatJustFitsRunsAndOneByteLessIsRefused) {
  const std::string refusal = "ptnsb: the run would need about ";
  const Outcome probe = run_ptnsb(kQuick, "PTNSB_TEST_AVAILABLE_MEMORY_BYTES=0");
  const double estimate = figure_after(probe.err, refusal);
  ASSERT_GT(estimate, 0) << probe.err;
  const Outcome at = run_ptnsb(
      kQuick, "PTNSB_TEST_AVAILABLE_MEMORY_BYTES=" + std::to_string(static_cast<long>(estimate)));
  EXPECT_EQ(at.status, 0) << at.err;
  const Outcome past = run_ptnsb(kQuick, "PTNSB_TEST_AVAILABLE_MEMORY_BYTES=" +
                                             std::to_string(static_cast<long>(estimate) - 1));
  EXPECT_EQ(past.status, 2);
  EXPECT_TRUE(testing::contains(
      past.err,
      "available (MemAvailable in /proc/meminfo); shrink it with fewer "
      "followers, --every K (now 1: 55 rows), --no-trajectory, --no-viewer; nothing "
      "was run"))
      << past.err;
  EXPECT_FALSE(fs::exists(past.out));
}

TEST(BoundsEstimate, CountsTheRecordedStepsAndEveryOutput) {
  workflow::RunSize size;
  size.followers = 4;
  size.steps = 10;
  size.every = 3;  // steps 0, 3, 6, 9 and the last, 10
  workflow::OutputEstimate e = workflow::estimate_outputs(size);
  EXPECT_EQ(e.trajectory_rows, 5 * 5);
  EXPECT_EQ(e.figures_bytes, 0);
  EXPECT_EQ(e.video_bytes + e.frames_bytes, 0);
  size.every = 0;
  EXPECT_EQ(workflow::estimate_outputs(size).trajectory_bytes, 0);
  size.every = 1;
  size.figures = true;
  size.frames = 181;
  size.video = size.png = true;
  size.width = 1280;
  size.height = 720;
  e = workflow::estimate_outputs(size);
  EXPECT_EQ(e.trajectory_rows, 11 * 5);
  EXPECT_GT(e.figures_bytes, 0);
  // paper-corrected's measured video and frames (821 kB and 9.4 MB) lie below the estimates.
  EXPECT_GT(e.video_bytes, 821419);
  EXPECT_GT(e.frames_bytes, 9442463);
  EXPECT_GT(e.memory_bytes, 100e6);  // the renderer and ffmpeg
  EXPECT_EQ(workflow::describe_bytes(999), "999 bytes");
  EXPECT_EQ(workflow::describe_bytes(1.63e9), "1.63 GB");
}

TEST(BoundsEstimate, CountsTheObstaclesAtLeastAtTheirMeasuredCost) {
  workflow::RunSize size;
  size.followers = 2;
  size.steps = 2;
  const double without = workflow::estimate_outputs(size).memory_bytes;
  size.obstacles = 100000;
  // Measured 520 to 730 bytes per obstacle (docs/bounds.md): the estimate must not be below.
  EXPECT_GE(workflow::estimate_outputs(size).memory_bytes - without, 100000 * 730.0);
}

}  // namespace
}  // namespace ptnsb
