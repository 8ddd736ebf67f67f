// hf_bench end to end on small cases: dda16 on a terrain of integer samples (exact, its hits the float
// terrain's), the memory check (a method past --memory-limit is skipped with its estimate, the others
// measured, exit 0), --fbm sizes, non-square ones and bad ones, --horizon and --embree-peer. Speed is never
// judged here.
#include <hfembree/io.h>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "support/temp_dir.h"
#include "util/child_process.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class BenchCommandLine : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = hfe::test::testTempDir("bench_cli", true); }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs hf_bench with args; what it printed is in output().
  hfe::util::ChildResult run(std::vector<std::string> args) {
    args.insert(args.begin(), HF_BENCH_EXE);
    last_ = hfe::util::runChild(args);
    return last_;
  }
  // A small run of the given terrain options writing JSON; the parsed records.
  json records(std::vector<std::string> args) {
    const fs::path out = dir_ / "r.json";
    args.insert(args.end(), {"--rays", "1024", "--repeats", "1", "--threads", "1", "--ray-sets", "camera,random",
                             "--json", out.string()});
    const bool ok = run(args).succeeded();
    EXPECT_TRUE(ok) << last_.describe() << "\n" << output();
    if (!ok) return json::array();
    return json::parse(std::ifstream(out)).at("records");
  }
  // What the last run printed: stderr, then stdout.
  std::string output() const { return last_.err + last_.out; }
  fs::path dir_;
  hfe::util::ChildResult last_;
};

TEST_F(BenchCommandLine, Dda16IsExactOnIntegerSamples) {
  // A 16-bit grid of integer steps (as a DEM tile holds them), written as .hfe: hf_bench scales it to the
  // unit square and keeps the quantization, so dda16's heights are the float terrain's exactly. More than
  // 128 cells a side, where the default hierarchy is the 0.17 B/sample one (up to 128, 2x2 finest blocks
  // take 2.7 B/sample more, for speed).
  hfe::io::HeightGrid g;
  g.nx = 161, g.ny = 131;
  g.placement = {0, 0, 30, 30};
  g.quantization = {-120, 1};
  for (uint32_t j = 0; j < g.ny; ++j)
    for (uint32_t i = 0; i < g.nx; ++i) g.samples16.push_back(uint16_t((i * 37 + j * j * 11 + (i * j) % 23) % 900));
  for (uint16_t q : g.samples16) g.heights.push_back(-120.0f + float(q));
  const fs::path file = dir_ / "steps.hfe";
  hfe::io::writeHfe(file.string(), g);
  const json rs = records({"--terrain", file.string(), "--methods", "dda,dda16,bvh"});
  int dda16 = 0;
  json dda;
  for (const json& r : rs)
    if (r.at("method") == "dda") dda[r.at("ray_set").get<std::string>()] = r;
  for (const json& r : rs) {
    if (r.at("method") != "dda16") continue;
    ++dda16;
    ASSERT_FALSE(r.contains("error")) << r.dump();
    const json& h = r.at("heights");
    EXPECT_TRUE(h.at("exact").get<bool>());
    EXPECT_EQ(h.at("max_error").get<double>(), 0.0);
    EXPECT_GT(h.at("step").get<double>(), 0.0);
    EXPECT_LE(r.at("memory").at("bytes_per_sample").get<double>(), 2.5 + 1e-9) << "16-bit: at most 2.5 B/sample";
    // The same surface, so the same hits against bvh as dda's.
    const json &a = r.at("accuracy"), &b = dda.at(r.at("ray_set").get<std::string>()).at("accuracy");
    EXPECT_EQ(a.at("reference"), "bvh");
    EXPECT_EQ(a.at("hit_miss_disagreements"), b.at("hit_miss_disagreements"));
    EXPECT_EQ(a.at("primid_unexplained"), b.at("primid_unexplained"));
    EXPECT_EQ(a.at("rel_dt_max"), b.at("rel_dt_max"));
    EXPECT_GT(r.at("ratio_to_dda").at("median").get<double>(), 0);
  }
  EXPECT_EQ(dda16, 2);
}

TEST_F(BenchCommandLine, AMethodPastTheMemoryLimitIsSkippedWithItsEstimate) {
  // bvh over 1537^2 samples needs about 540 MiB at its build peak, over a 0.4 GiB limit by itself; grid
  // (75 MiB) and dda fit beside the process, also under AddressSanitizer, whose shadow memory makes the
  // process itself hold about 0.2 GiB. bvh is not attempted, grid becomes the reference.
  const json rs = records({"--fbm", "1537", "--methods", "dda,dda16,bvh,grid", "--memory-limit", "0.4"});
  int skipped = 0, measured = 0;
  for (const json& r : rs) {
    const std::string m = r.at("method");
    EXPECT_GT(r.at("peak_process_bytes").get<double>(), 0) << m;
    EXPECT_GT(r.at("terrain_s").get<double>(), 0) << m;
    if (m == "bvh") {
      ++skipped;
      EXPECT_TRUE(r.at("skipped").get<bool>()) << r.dump();
      EXPECT_NE(r.at("error").get<std::string>().find("not attempted"), std::string::npos) << r.dump();
      const double need = r.at("needed_bytes").at("build_peak"), held = r.at("needed_bytes").at("held");
      EXPECT_NEAR(need / (1537.0 * 1537.0), 227, 30) << "bvh's estimate: its measured bytes a sample";
      EXPECT_LT(held, need);
      continue;
    }
    ++measured;
    ASSERT_FALSE(r.contains("error")) << r.dump();
    EXPECT_GT(r.at("mrays_per_s").at("median").get<double>(), 0) << m;
    EXPECT_EQ(r.at("accuracy").at("reference"), "grid") << m;
    if (m == "grid") {
      // The reference against its own second trace, primIDs mapped to pbrt's on both sides.
      EXPECT_EQ(r.at("accuracy").at("hit_miss_disagreements"), 0) << r.dump();
      EXPECT_EQ(r.at("accuracy").at("primid_unexplained"), 0) << r.dump();
    }
  }
  EXPECT_EQ(skipped, 2);
  EXPECT_EQ(measured, 6);
  EXPECT_NE(output().find("bvh"), std::string::npos);
}

TEST_F(BenchCommandLine, NonSquareFbm) {
  const json rs = records({"--fbm", "65x129", "--methods", "dda,dda16"});
  ASSERT_EQ(rs.size(), 4u);
  for (const json& r : rs) {
    EXPECT_EQ(r.at("terrain"), "fbm65x129");
    EXPECT_EQ(r.at("nx"), 65);
    EXPECT_EQ(r.at("ny"), 129);
    ASSERT_FALSE(r.contains("error")) << r.dump();
    if (r.at("method") != "dda16") continue;
    // Lossy: some error, at most half a step (and the decoding's rounding).
    const json& h = r.at("heights");
    EXPECT_FALSE(h.at("exact").get<bool>());
    EXPECT_GT(h.at("max_error").get<double>(), 0);
    EXPECT_LE(h.at("max_error").get<double>(), 0.5 * h.at("step").get<double>() * (1 + 1e-3) + 1e-8);
  }
}

TEST_F(BenchCommandLine, BadFbmSizesGiveAClearErrorAndNonZeroExit) {
  for (const char* bad : {"65x", "x65", "1", "abc", "65x65x65", "40000x40000", "16777216"}) {
    const hfe::util::ChildResult r = run({"--fbm", bad, "--rays", "16"});
    EXPECT_TRUE(r.exited() && r.exitCode() != 0) << bad << ": " << r.describe();
    const std::string out = output();
    EXPECT_NE(out.find("--fbm"), std::string::npos) << bad << ": " << out;
    EXPECT_NE(out.find(bad), std::string::npos) << bad << ": " << out;
  }
}

// --horizon: a row for each method, the walk without either look-first lever, without its row lanes and in
// each instruction set equal to the walk to float rounding, and walk-accurate and the bisections within their 0.25 degrees of the exact walk (whose own
// exactness test_analysis checks against the oracle); with other modes it is an error.
TEST_F(BenchCommandLine, HorizonComparesTheWalkWithBothBisections) {
  ASSERT_TRUE(run({"--horizon", "--fbm", "40", "--azimuths", "8", "--repeats", "1", "--threads", "1"}).succeeded())
      << last_.describe() << "\n"
      << output();
  const std::string out = last_.out;
  EXPECT_NE(out.find("### fbm40 (40 x 40, fBm, 30 m a sample, float): 11552 queries"), std::string::npos) << out;
  for (const std::string method : {"walk", "walk-accurate", "walk-nolookfirst", "walk-nolookbeside", "walk-norowlanes",
                                   "walk-sse2", "walk-avx2", "bisect-dda", "bisect-mesh"}) {
    if (method == "walk-avx2" && !__builtin_cpu_supports("avx2")) continue;  // hf_bench leaves it out
    const size_t row = out.find(std::string("| ") + method + " | 1 | ");
    ASSERT_NE(row, std::string::npos) << method << "\n" << out;
    std::vector<std::string> cells;
    std::stringstream line(out.substr(row, out.find('\n', row) - row));
    for (std::string cell; std::getline(line, cell, '|');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 12u) << out;
    const double maxError = std::stod(cells[10]);
    EXPECT_LE(maxError, method == "walk"                                         ? 0.0
                        : method != "walk-accurate" && method.find("walk-") == 0 ? 1e-5
                                                                                 : 0.25)
        << method << "\n"
        << out;
  }
  const hfe::util::ChildResult r = run({"--horizon", "--targets"});
  EXPECT_TRUE(r.exited() && r.exitCode() != 0) << r.describe();
  EXPECT_NE(output().find("--horizon runs alone"), std::string::npos) << output();
}

// --embree-peer runs two hf_bench builds against each other: a peer that is not there, or that uses this
// one's Embree, is a clear error and a non-zero exit.
TEST_F(BenchCommandLine, AnEmbreePeerThatIsAbsentOrOnTheSameEmbreeIsAnError) {
  const std::vector<std::string> small{"--fbm", "64",        "--rays", "64",         "--repeats",
                                       "1",     "--threads", "1",      "--ray-sets", "camera"};
  std::vector<std::string> absent{"--embree-peer", (dir_ / "no-hf_bench").string()};
  absent.insert(absent.end(), small.begin(), small.end());
  hfe::util::ChildResult r = run(absent);
  EXPECT_TRUE(r.exited() && r.exitCode() != 0) << r.describe();
  EXPECT_NE(output().find("no executable hf_bench at " + (dir_ / "no-hf_bench").string()), std::string::npos)
      << output();
  std::vector<std::string> same{"--embree-peer", HF_BENCH_EXE};
  same.insert(same.end(), small.begin(), small.end());
  r = run(same);
  EXPECT_TRUE(r.exited() && r.exitCode() != 0) << r.describe();
  EXPECT_NE(output().find("both hf_bench executables use Embree"), std::string::npos) << output();
}

// With the other build's hf_bench (HFE_BENCH_PEER, which scripts/run-tests.sh gives the Embree 4 build):
// the table has both Embrees, a row for each method, and dda's hits agree with each Embree's bvh.
TEST_F(BenchCommandLine, AnEmbreePeerGivesBothEmbreesSideBySide) {
  const std::string peer = HF_BENCH_PEER;
  if (peer.empty()) GTEST_SKIP() << "no peer hf_bench on the other Embree (configure with -DHFE_BENCH_PEER=PATH)";
  const hfe::util::ChildResult r = run({"--embree-peer", peer, "--fbm", "64", "--rays", "512", "--repeats", "2",
                                        "--threads", "1", "--ray-sets", "camera,shadow"});
  ASSERT_TRUE(r.succeeded()) << r.describe() << "\n" << output();
  EXPECT_NE(r.out.find("## hfembree on Embree 3."), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" and Embree 4."), std::string::npos) << r.out;
  int rows = 0;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("| fbm64 |", 0) != 0) continue;
    std::vector<std::string> cells;
    std::istringstream row(line.substr(1));
    for (std::string cell; std::getline(row, cell, '|');) cells.push_back(cell.substr(1, cell.size() - 2));
    ASSERT_EQ(cells.size(), 13u) << line;
    ++rows;
    EXPECT_GT(std::stod(cells[4]), 0) << line;  // ns/ray on each
    EXPECT_GT(std::stod(cells[5]), 0) << line;
    if (cells[2] != "dda") continue;
    EXPECT_EQ(cells[9].rfind("0/", 0), 0u) << "dda against Embree 3's bvh: " << line;
    EXPECT_EQ(cells[10].rfind("0/", 0), 0u) << "dda against Embree 4's bvh: " << line;
  }
  EXPECT_EQ(rows, 6) << r.out;  // dda, bvh and floor on two ray sets
}

}  // namespace
