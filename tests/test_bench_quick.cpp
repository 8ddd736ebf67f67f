// hf_bench --quick --json: the records have the documented shape, cover every terrain x ray set x
// method x thread count, and their accuracy figures are sane (methods that trace the same triangles
// agree with bvh). Speed is never judged here.
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "support/temp_dir.h"
#include "util/child_process.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using hfe::util::ChildResult;
using nlohmann::json;

ChildResult run(std::vector<std::string> args) {
  args.insert(args.begin(), HF_BENCH_EXE);
  return hfe::util::runChild(args);
}

// How a run ended and what it printed, for a failure's message.
std::string output(const ChildResult& r) { return r.describe() + "\n" + r.err + r.out; }

// A record of a method that traces the 16-bit heights: dda16, dda16-tiled.
bool tracesSixteenBit(const json& record) { return record.at("method").get<std::string>().rfind("dda16", 0) == 0; }

class BenchQuick : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = hfe::test::testTempDir("bench_quick", true);
    run_ = run({"--quick", "--json", (dir_ / "q.json").string(), "--csv", (dir_ / "q.csv").string()});
    if (run_.succeeded()) doc_ = json::parse(std::ifstream(dir_ / "q.json"));
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static inline fs::path dir_;
  static inline ChildResult run_;
  static inline json doc_;
};

TEST_F(BenchQuick, RunsAndWritesJsonWithTheMachine) {
  ASSERT_TRUE(run_.succeeded()) << output(run_);
  const json& m = doc_.at("machine");
  for (const char* key : {"cpu_model", "compiler", "embree_version", "date"})
    EXPECT_FALSE(m.at(key).get<std::string>().empty()) << key;
  EXPECT_GE(m.at("cores").get<int>(), 1);
  EXPECT_NE(doc_.at("command").get<std::string>().find("--quick"), std::string::npos);
}

TEST_F(BenchQuick, CoversEveryCombinationOnce) {
  ASSERT_TRUE(run_.succeeded()) << output(run_);
  std::set<std::string> terrains, sets, methods;
  std::set<int> threads;
  std::map<std::string, int> seen;
  for (const json& r : doc_.at("records")) {
    const std::string t = r.at("terrain"), s = r.at("ray_set"), m = r.at("method");
    const int th = r.at("threads");
    terrains.insert(t), sets.insert(s), methods.insert(m), threads.insert(th);
    ++seen[t + "/" + s + "/" + m + "/" + std::to_string(th)];
  }
  EXPECT_EQ(sets, (std::set<std::string>{"camera", "topdown", "grazing", "random", "shadow"}));
  for (const char* m : {"dda", "dda16", "dda-scalar-nocellbounds", "dda-scalar-flat", "bvh", "bvh-compact",
                        "bvh-robust", "bvh-high", "grid", "floor"})
    EXPECT_TRUE(methods.count(m)) << m;
  EXPECT_TRUE(threads.count(1));
  EXPECT_EQ(seen.size(), terrains.size() * sets.size() * methods.size() * threads.size());
  for (const auto& [key, count] : seen) EXPECT_EQ(count, 1) << key;
}

TEST_F(BenchQuick, FiguresHaveTheirFieldsAndAreConsistent) {
  ASSERT_TRUE(run_.succeeded()) << output(run_);
  std::map<std::string, double> buildOf;  // terrain/method: the build time its first record gave
  for (const json& r : doc_.at("records")) {
    const std::string id = r.at("terrain").get<std::string>() + "/" + r.at("ray_set").get<std::string>() + "/" +
                           r.at("method").get<std::string>() + "/" + std::to_string(r.at("threads").get<int>());
    ASSERT_FALSE(r.contains("error")) << id << ": " << r.dump();
    EXPECT_GE(r.at("repeats").get<int>(), 5) << id;
    const json& t = r.at("mrays_per_s");
    EXPECT_GT(t.at("min").get<double>(), 0) << id;
    EXPECT_LE(t.at("min").get<double>(), t.at("median").get<double>()) << id;
    EXPECT_LE(t.at("median").get<double>(), t.at("max").get<double>()) << id;
    EXPECT_NEAR(r.at("ns_per_ray").get<double>(), 1e3 / t.at("median").get<double>(),
                1e-6 * r.at("ns_per_ray").get<double>());
    const json& mem = r.at("memory");
    const double bytes = mem.at("embree_bytes").get<double>() + mem.at("library_bytes").get<double>();
    EXPECT_GT(bytes, 0) << id;
    EXPECT_NEAR(mem.at("bytes_per_sample").get<double>(), bytes / r.at("samples").get<double>(), 1e-6) << id;
    // Every method stores at least the heights: 4 bytes a sample, 2 for the 16-bit ones of dda16 and dda16-tiled.
    EXPECT_GE(mem.at("bytes_per_sample").get<double>(), tracesSixteenBit(r) ? 2.0 : 4.0) << id;
    // The 2.5 B/sample for 16-bit heights, on grids of more than 128 cells a side (smaller ones
    // get the 2x2-block hierarchy by default, 2.7 B/sample more, for speed).
    if (tracesSixteenBit(r) && std::max(r.at("nx").get<int>(), r.at("ny").get<int>()) - 1 > 128)
      EXPECT_LE(mem.at("bytes_per_sample").get<double>(), 2.5) << id;
    EXPECT_GT(r.at("terrain_s").get<double>(), 0) << id;
    EXPECT_GT(r.at("peak_process_bytes").get<double>(), bytes) << id;
    // Beside dda, the ratio to it, median within the range of the rounds.
    const json& toDda = r.at("ratio_to_dda");
    EXPECT_LE(toDda.at("min").get<double>(), toDda.at("median").get<double>()) << id;
    EXPECT_LE(toDda.at("median").get<double>(), toDda.at("max").get<double>()) << id;
    // A build was timed (zero would mean none was), and one build per terrain and method serves all its
    // ray sets and thread counts, so their records give the same time.
    const double build = r.at("build_s");
    EXPECT_GT(build, 0) << id;
    const auto [first, inserted] =
        buildOf.emplace(r.at("terrain").get<std::string>() + "/" + r.at("method").get<std::string>(), build);
    if (!inserted) EXPECT_EQ(build, first->second) << id;
    EXPECT_EQ(r.at("samples").get<uint64_t>(), r.at("nx").get<uint64_t>() * r.at("ny").get<uint64_t>()) << id;
    // floor and grid run beside every method: each has its median per-round difference and ratio to them.
    EXPECT_TRUE(r.at("ns_above_floor").is_number()) << id;
    EXPECT_GT(r.at("ratio_to_grid").get<double>(), 0) << id;
  }
}

TEST_F(BenchQuick, AccuracyAgainstBvhIsSane) {
  ASSERT_TRUE(run_.succeeded()) << output(run_);
  for (const json& r : doc_.at("records")) {
    const std::string method = r.at("method");
    const std::string id = r.at("terrain").get<std::string>() + "/" + r.at("ray_set").get<std::string>() + "/" + method;
    // floor hits nothing by design: marked so, with no accuracy figures for a summary to count.
    EXPECT_EQ(r.at("traces_surface").get<bool>(), method != "floor") << id;
    if (method == "floor") {
      EXPECT_TRUE(r.at("accuracy").is_null()) << id;
      continue;
    }
    const json& a = r.at("accuracy");
    EXPECT_EQ(a.at("reference"), "bvh") << id;
    const uint64_t rays = a.at("rays"), both = a.at("both_hit"), hm = a.at("hit_miss_disagreements");
    EXPECT_EQ(rays, r.at("rays").get<uint64_t>()) << id;
    EXPECT_LE(both + hm, rays) << id;
    EXPECT_NEAR(a.at("hit_miss_fraction").get<double>(), double(hm) / double(rays), 1e-12) << id;
    const double p999 = a.at("rel_dt_p999"), max = a.at("rel_dt_max");
    EXPECT_LE(p999, max) << id;
    if (method == "bvh") {
      // The reference against its own second trace: deterministic, so exactly equal.
      EXPECT_EQ(hm, 0u) << id;
      EXPECT_EQ(a.at("primid_unexplained").get<uint64_t>(), 0u) << id;
      EXPECT_EQ(max, 0.0) << id;
      continue;
    }
    if (tracesSixteenBit(r)) {
      // A surface moved by up to half a step (1/131070 of the relief): rays that start just above it, or
      // graze it, meet it at a visibly different t; misses and other triangles stay rare.
      EXPECT_LE(a.at("hit_miss_fraction").get<double>(), 1e-2) << id;
      EXPECT_LE(a.at("primid_unexplained_fraction").get<double>(), 1e-2) << id;
      EXPECT_LT(p999, 1e-2) << id;
    } else {
      // Every other method traces the same triangles: disagreements are rounding on edges, and rare.
      EXPECT_LE(a.at("hit_miss_fraction").get<double>(), 2e-3) << id;
      EXPECT_LE(a.at("primid_unexplained_fraction").get<double>(), 2e-3) << id;
      EXPECT_LT(p999, 1e-4) << id;
    }
    if (r.at("ray_set") != "shadow") EXPECT_GT(both, rays / 20) << id << ": too few hits to judge accuracy";
  }
}

TEST_F(BenchQuick, Dda16HeightsAreWithinHalfAStepOfTheFloatTerrain) {
  ASSERT_TRUE(run_.succeeded()) << output(run_);
  int fbm = 0;
  for (const json& r : doc_.at("records")) {
    const json& h = r.at("heights");
    if (!tracesSixteenBit(r)) {
      EXPECT_TRUE(h.at("exact").get<bool>());
      EXPECT_EQ(h.at("max_error").get<double>(), 0.0);
      continue;
    }
    // fBm and land64 are float data: quantized on purpose, to the nearest of 65536 steps over the relief
    // (plus the rounding of the decoding).
    EXPECT_FALSE(h.at("exact").get<bool>());
    const double error = h.at("max_error"), step = h.at("step");
    EXPECT_GT(error, 0);
    EXPECT_LE(error, 0.5 * step * (1 + 1e-3) + 1e-8);
    fbm += r.at("terrain") == "fbm128";
  }
  EXPECT_GT(fbm, 0);
}

TEST_F(BenchQuick, DdaStatisticsArePlausible) {
  ASSERT_TRUE(run_.succeeded()) << output(run_);
  int withStats = 0;
  for (const json& r : doc_.at("records")) {
    const std::string method = r.at("method");
    const bool dda = method.rfind("dda", 0) == 0;
    ASSERT_EQ(r.contains("dda_stats"), dda) << method;
    if (!dda) continue;
    ++withStats;
    const json& s = r.at("dda_stats");
    const double visited = s.at("cells_visited_per_ray"), passed = s.at("cells_passed_per_ray"),
                 tests = s.at("triangle_tests_per_ray"), box = s.at("box_rays_fraction");
    EXPECT_GT(box, 0);
    EXPECT_LE(box, 1);
    EXPECT_GE(visited, passed);
    EXPECT_GT(visited, 0);
    EXPECT_LE(tests, 2 * visited + 1e-9);  // two triangles a cell at most
    if (method == "dda") EXPECT_LE(tests, 2 * passed + 1e-9);
    const json& blocks = s.at("blocks_visited_per_ray");
    if (method == "dda-scalar-flat") {
      EXPECT_TRUE(blocks.empty()) << "dda-scalar-flat builds no block levels";
      continue;
    }
    ASSERT_FALSE(blocks.empty()) << method;
    if (method.rfind("dda-scalar", 0) == 0) {
      // Every ray that meets the box starts the scalar walk with the test of one block: at the top level,
      // or at the finest where it starts at or below its finest block's highest sample (finest first).
      const double first = blocks.front(), top = blocks.back();
      EXPECT_GE(blocks.size() == 1 ? first : first + top, 1 - 1e-9) << method;
    } else {
      // The wide walk tests at least its start node, at whatever level holds the segment.
      double nodes = 0;
      for (double b : blocks) nodes += double(b);
      EXPECT_GE(nodes, 1 - 1e-9) << method;
    }
  }
  EXPECT_GT(withStats, 0);
}

TEST(BenchCli, BadInputGivesAClearErrorAndNonZeroExit) {
  // Each bad command line, and the word its message must name.
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{"--terrain", "/nonexistent/terrain.hgt", "--rays", "16"}, "/nonexistent/terrain.hgt"},
      {{"--rays", "many"}, "--rays"},
      {{"--methods", "dda,kdtree"}, "kdtree"},
      {{"--targets", "--methods", "dda"}, "--methods"},
      {{"--frobnicate"}, "--frobnicate"},
  };
  for (const auto& [args, word] : cases) {
    const ChildResult r = run(args);
    EXPECT_TRUE(r.exited() && r.exitCode() != 0) << word << ": " << output(r);
    EXPECT_NE((r.err + r.out).find(word), std::string::npos) << output(r);
  }
}

}  // namespace
