// hf_bench --targets' judgement, on hand-made records: issue 18's ratios per terrain and ray set, met
// and missed on either side of them, the dda-floor and dda-scalar figures, the size sweep, the bytes a
// sample and fBm 16385^2 against 1000^2, and rows for methods that have no figures.
#include <gtest/gtest.h>

#include <sstream>

#include "bench/targets.h"

namespace hfe::bench {
namespace {

Record record(const std::string& terrain, const std::string& set, const std::string& method, int threads, double mrays,
              double ratioToBvh, double ratioToGrid) {
  Record r;
  r.terrain = terrain, r.raySet = set, r.method = method, r.threads = threads;
  r.nx = r.ny = 64;
  r.rays = 1000;
  r.mraysMedian = mrays;
  r.ratioToBvh = ratioToBvh, r.ratioToGrid = ratioToGrid;
  r.hasFloor = true;
  r.nsAboveFloor = 1e3 / mrays - 1e3 / 40.0;
  r.tracesSurface = method != "floor";
  return r;
}

// dda at the given ratios to bvh and grid, with bvh, grid, floor and dda-scalar (at half dda's speed)
// beside it.
void addCase(std::vector<Record>* rs, const std::string& terrain, const std::string& set, int threads,
             double ratioToBvh, double ratioToGrid) {
  const double bvh = 10, dda = bvh * ratioToBvh, grid = dda / ratioToGrid;
  rs->push_back(record(terrain, set, "dda", threads, dda, ratioToBvh, ratioToGrid));
  rs->push_back(record(terrain, set, "bvh", threads, bvh, 1, bvh / grid));
  rs->push_back(record(terrain, set, "grid", threads, grid, grid / bvh, 1));
  rs->push_back(record(terrain, set, "floor", threads, 40, 4, 40 / grid));
  rs->push_back(record(terrain, set, "dda-scalar", threads, dda / 2, ratioToBvh / 2, ratioToGrid / 2));
}

// A size-sweep terrain's dda and bvh on one set, dda at the given per-round ratio to bvh.
void addSweepCase(std::vector<Record>* rs, uint32_t side, const std::string& set, int threads, double ratioToBvh) {
  const std::string terrain = "fbm" + std::to_string(side);
  for (const char* method : {"dda", "bvh"}) {
    const bool dda = std::string(method) == "dda";
    Record r = record(terrain, set, method, threads, dda ? 10 * ratioToBvh : 10, dda ? ratioToBvh : 1, 0);
    r.nx = r.ny = side;
    rs->push_back(r);
  }
}

// A geometry of nx x ny samples holding bytesPerSample a sample (all of it the library's), on a set no
// ratio target looks at unless given.
Record sized(const std::string& terrain, const std::string& method, uint32_t nx, uint32_t ny, double bytesPerSample,
             const std::string& set = "scene") {
  Record r = record(terrain, set, method, 1, 10, 1, 0);
  r.nx = nx, r.ny = ny;
  r.libraryBytes = int64_t(bytesPerSample * double(nx) * double(ny));
  return r;
}

// Every target's records on either side of it: met (the targets' side) or missed, by a little where the
// target allows. Targets 1-3 on fbm1000 camera, the sweep at 64^2 and 1000^2 (fbm1000's camera again),
// the memory of fbm1000 and fbm16385 (and land64's and fbm64's, exempt either way) and fBm 16385^2 against
// 1000^2, each at 1 thread.
std::vector<Record> everyTarget(bool met) {
  std::vector<Record> rs;
  addCase(&rs, "fbm1000", "camera", 1, met ? 2.0 : 0.99, met ? 1.0 : 0.99);
  for (Record& r : rs) r.nx = r.ny = 1000;
  rs[0].libraryBytes = int64_t((met ? 4.5 : 4.51) * 1e6);  // the dda record
  rs[0].mraysMedian = 20;                                  // against fbm16385's
  rs.push_back(sized("fbm1000", "dda16", 1000, 1000, met ? 2.5 : 2.51));
  rs.push_back(sized("land64", "dda", 64, 64, 9));
  addSweepCase(&rs, 64, "camera", 1, met ? 1.0 : 0.99);
  Record large = sized("fbm16385", "dda", 16385, 16385, 4.25, "camera");
  large.mraysMedian = met ? 20 / 1.5 : 20 / 1.51;
  rs.push_back(large);
  return rs;
}

TEST(BenchTargets, TheIssuesRatios) {
  for (const char* t : {"fbm1000", "fbm4096", "puget1k"}) {
    for (const char* s : {"camera", "topdown", "random", "shadow"}) EXPECT_EQ(targetRatio(t, s), 2) << t << s;
    EXPECT_EQ(targetRatio(t, "grazing"), 1.5) << t;
  }
  for (const char* t : {"land64", "kauai-srtm"})
    for (const char* s : {"camera", "topdown", "grazing", "random", "shadow"}) EXPECT_EQ(targetRatio(t, s), 1);
}

TEST(BenchTargets, MetAndMissedOnEitherSideOfTheTarget) {
  std::vector<Record> rs;
  addCase(&rs, "fbm1000", "camera", 1, 2.0, 1.2);    // exactly at the target: met
  addCase(&rs, "fbm1000", "grazing", 1, 1.49, 0.9);  // just under 1.5, and under grid
  addCase(&rs, "land64", "random", 2, 1.01, 1.0);
  addCase(&rs, "fbm2048", "camera", 1, 3, 3);  // not a target terrain: no row
  const std::vector<TargetRow> rows = targetRows(rs);
  ASSERT_EQ(rows.size(), 3u);
  // The targets' order: fbm1000's sets in order, then land64.
  EXPECT_EQ(rows[0].raySet, "camera");
  EXPECT_TRUE(rows[0].met());
  EXPECT_TRUE(rows[0].gridMet());
  EXPECT_EQ(rows[1].raySet, "grazing");
  EXPECT_EQ(rows[1].target, 1.5);
  EXPECT_FALSE(rows[1].met());
  EXPECT_FALSE(rows[1].gridMet());
  EXPECT_EQ(rows[2].terrain, "land64");
  EXPECT_EQ(rows[2].threads, 2);
  EXPECT_TRUE(rows[2].met());
  EXPECT_TRUE(rows[2].gridMet());
  EXPECT_DOUBLE_EQ(rows[0].dda, 20);
  EXPECT_DOUBLE_EQ(rows[0].floor, 40);
  EXPECT_TRUE(rows[0].hasFloor);
  EXPECT_DOUBLE_EQ(rows[0].nsAboveFloor, 1e3 / 20 - 1e3 / 40);

  EXPECT_DOUBLE_EQ(rows[0].ddaScalar, 10);
  EXPECT_DOUBLE_EQ(rows[0].scalarToBvh, 1);

  std::ostringstream text, md;
  const Targets targets = evaluateTargets(rs);
  writeTargetsTable(text, targets);
  EXPECT_NE(text.str().find("dda/bvh targets met: 2 of 3; dda >= grid: 2 of 3"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("MISSED"), std::string::npos);
  writeTargetsMarkdown(md, targets);
  EXPECT_EQ(md.str().rfind("## Traversal targets", 0), 0u);
  EXPECT_NE(md.str().find("Met: dda/bvh 2 of 3, dda ≥ grid 2 of 3."), std::string::npos) << md.str();

  const nlohmann::ordered_json j = targetsJson(targets).at("rays");
  ASSERT_EQ(j.size(), 3u);
  EXPECT_EQ(j[1].at("met"), false);
  EXPECT_EQ(j[1].at("target_ratio_to_bvh"), 1.5);
  EXPECT_DOUBLE_EQ(j[0].at("ns_above_floor").get<double>(), 25);
  EXPECT_DOUBLE_EQ(j[0].at("mrays_per_s").at("dda_scalar").get<double>(), 10);
  EXPECT_DOUBLE_EQ(j[0].at("dda_scalar_ratio_to_bvh").get<double>(), 1);
}

TEST(BenchTargets, EveryTargetMetAtItsLimit) {
  const Targets t = evaluateTargets(everyTarget(true));
  ASSERT_EQ(t.rays.size(), 1u);
  EXPECT_TRUE(t.rays[0].met());
  EXPECT_TRUE(t.rays[0].gridMet());
  ASSERT_EQ(t.sweep.size(), 2u);  // by size
  EXPECT_EQ(t.sweep[0].side, 64u);
  EXPECT_DOUBLE_EQ(t.sweep[0].ddaNs, 100);
  EXPECT_DOUBLE_EQ(t.sweep[0].bvhNs, 100);
  EXPECT_EQ(t.sweep[1].terrain, "fbm1000");
  for (const SweepTargetRow& r : t.sweep) EXPECT_TRUE(r.met()) << r.terrain;
  // fbm1000's dda and dda16, land64's dda (exempt at 9 B/sample), then fbm64's and fbm16385's dda.
  ASSERT_EQ(t.memory.size(), 5u);
  for (const MemoryTargetRow& m : t.memory) EXPECT_TRUE(m.met()) << m.terrain << " " << m.method;
  EXPECT_EQ(t.memory[1].method, "dda16");
  EXPECT_DOUBLE_EQ(t.memory[1].limit, 2.5);
  EXPECT_TRUE(t.memory[2].exempt());
  ASSERT_EQ(t.large.size(), 1u);
  EXPECT_NEAR(t.large[0].ratio, 1.5, 1e-12);
  EXPECT_TRUE(t.large[0].met());

  std::ostringstream text, md;
  writeTargetsTable(text, t);
  EXPECT_EQ(text.str().find("MISSED"), std::string::npos) << text.str();
  for (const char* tally : {"dda/bvh targets met: 1 of 1; dda >= grid: 1 of 1", "dda ns/ray <= bvh's: 2 of 2",
                            "within the limit: 5 of 5 (2 exempt)", "fbm16385 within 1.5x: 1 of 1"})
    EXPECT_NE(text.str().find(tally), std::string::npos) << tally << "\n" << text.str();
  writeTargetsMarkdown(md, t);
  EXPECT_EQ(md.str().find("missed"), std::string::npos) << md.str();
  for (const char* heading : {"### Size sweep (target 4)", "### Memory (target 8)", "(target 9)"})
    EXPECT_NE(md.str().find(heading), std::string::npos) << heading;
  const nlohmann::ordered_json j = targetsJson(t);
  for (const char* table : {"rays", "sweep", "memory", "large"})
    for (const auto& row : j.at(table)) EXPECT_EQ(row.at("met"), true) << table << row.dump();
}

TEST(BenchTargets, EveryTargetMissedJustPastItsLimit) {
  const Targets t = evaluateTargets(everyTarget(false));
  EXPECT_FALSE(t.rays[0].met());
  EXPECT_FALSE(t.rays[0].gridMet());
  for (const SweepTargetRow& r : t.sweep) EXPECT_FALSE(r.met()) << r.terrain;
  EXPECT_FALSE(t.memory[0].met());
  EXPECT_FALSE(t.memory[1].met());
  EXPECT_TRUE(t.memory[2].met());  // land64: exempt
  EXPECT_TRUE(t.memory[4].met());  // fbm16385
  EXPECT_FALSE(t.large[0].met());

  std::ostringstream text, md;
  writeTargetsTable(text, t);
  for (const char* tally : {"dda/bvh targets met: 0 of 1; dda >= grid: 0 of 1", "dda ns/ray <= bvh's: 0 of 2",
                            "within the limit: 3 of 5 (2 exempt)", "fbm16385 within 1.5x: 0 of 1"})
    EXPECT_NE(text.str().find(tally), std::string::npos) << tally << "\n" << text.str();
  writeTargetsMarkdown(md, t);
  for (const char* tally : {"Met: dda/bvh 0 of 1, dda ≥ grid 0 of 1.", "Met: 0 of 2.", "Met: 3 of 5 (2 exempt)."})
    EXPECT_NE(md.str().find(tally), std::string::npos) << tally << "\n" << md.str();
  const nlohmann::ordered_json j = targetsJson(t);
  for (const char* table : {"sweep", "large"}) EXPECT_EQ(j.at(table)[0].at("met"), false) << table;
}

TEST(BenchTargets, TheLargeTerrainNotMeasuredSaysSo) {
  std::vector<Record> rs;
  addCase(&rs, "fbm1000", "camera", 1, 2, 1);
  const Targets t = evaluateTargets(rs);
  ASSERT_EQ(t.large.size(), 1u);
  EXPECT_FALSE(t.large[0].met());
  EXPECT_NE(t.large[0].missing.find("--big"), std::string::npos) << t.large[0].missing;
  ASSERT_EQ(t.sweep.size(), 1u);  // fbm1000 is a size of the sweep too
  EXPECT_EQ(t.sweep[0].terrain, "fbm1000");
  std::ostringstream text;
  writeTargetsTable(text, t);
  EXPECT_NE(text.str().find("fbm16385 not measured"), std::string::npos) << text.str();
  EXPECT_TRUE(targetsJson(t).at("large")[0].at("threads").is_null());
}

TEST(BenchTargets, ASweepOrMemoryRecordWithoutFiguresSaysWhy) {
  std::vector<Record> rs;
  addSweepCase(&rs, 2048, "random", 2, 1.5);
  rs[1].error = "skipped, not attempted: needs about 1 GiB";  // bvh
  Record failed = sized("fbm2048", "dda16", 2048, 2048, 0);
  failed.error = "16-bit heights: out of memory";
  rs.push_back(failed);
  const Targets t = evaluateTargets(rs);
  ASSERT_EQ(t.sweep.size(), 1u);
  EXPECT_FALSE(t.sweep[0].met());
  EXPECT_NE(t.sweep[0].missing.find("bvh: skipped"), std::string::npos) << t.sweep[0].missing;
  ASSERT_EQ(t.memory.size(), 2u);  // dda (from its sweep record) and dda16
  EXPECT_TRUE(t.memory[0].missing.empty());
  EXPECT_FALSE(t.memory[1].met());
  EXPECT_EQ(t.memory[1].missing, failed.error);
}

TEST(BenchTargets, AMethodWithoutFiguresGivesARowThatIsNotMet) {
  std::vector<Record> rs;
  addCase(&rs, "kauai-srtm", "shadow", 1, 5, 5);
  rs[0].error = "building dda failed";  // the dda record
  const std::vector<TargetRow> rows = targetRows(rs);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_FALSE(rows[0].missing.empty());
  EXPECT_FALSE(rows[0].met());
  EXPECT_FALSE(rows[0].gridMet());
  EXPECT_TRUE(targetsJson(evaluateTargets(rs)).at("rays")[0].contains("error"));
}

}  // namespace
}  // namespace hfe::bench
