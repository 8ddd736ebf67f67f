// hf_bench --targets' judgement, on hand-made records: the issue's ratios per terrain and ray set, met
// and missed on either side of them, the dda-floor figure, and rows for methods that have no figures.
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

// dda at the given ratios to bvh and grid, with bvh, grid and floor beside it.
void addCase(std::vector<Record>* rs, const std::string& terrain, const std::string& set, int threads,
             double ratioToBvh, double ratioToGrid) {
  const double bvh = 10, dda = bvh * ratioToBvh, grid = dda / ratioToGrid;
  rs->push_back(record(terrain, set, "dda", threads, dda, ratioToBvh, ratioToGrid));
  rs->push_back(record(terrain, set, "bvh", threads, bvh, 1, bvh / grid));
  rs->push_back(record(terrain, set, "grid", threads, grid, grid / bvh, 1));
  rs->push_back(record(terrain, set, "floor", threads, 40, 4, 40 / grid));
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

  std::ostringstream text, md;
  writeTargetsTable(text, rows);
  EXPECT_NE(text.str().find("dda/bvh targets met: 2 of 3; dda >= grid: 2 of 3"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("MISSED"), std::string::npos);
  writeTargetsMarkdown(md, rows);
  EXPECT_EQ(md.str().rfind("## Traversal targets", 0), 0u);
  EXPECT_NE(md.str().find("Met: dda/bvh 2 of 3, dda ≥ grid 2 of 3."), std::string::npos) << md.str();

  const nlohmann::ordered_json j = targetsJson(rows);
  ASSERT_EQ(j.size(), 3u);
  EXPECT_EQ(j[1].at("met"), false);
  EXPECT_EQ(j[1].at("target_ratio_to_bvh"), 1.5);
  EXPECT_DOUBLE_EQ(j[0].at("ns_above_floor").get<double>(), 25);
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
  EXPECT_TRUE(targetsJson(rows)[0].contains("error"));
}

}  // namespace
}  // namespace hfe::bench
