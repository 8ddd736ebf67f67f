// hf_bench --embree-peer, issue 20's side by side: this hf_bench against another built from the same source
// against the other Embree (3 or 4), on one machine, the same terrains, rays and methods (dda, bvh and
// floor unless --methods says otherwise). Each runs as a child process that writes its records as JSON,
// one timed repeat a method a run; rounds alternate the two (this one first in even rounds, the peer
// first in odd ones), so that other load on the machine falls on both alike. Every figure is a median
// over the rounds: each side's Mrays/s, its dda/bvh ratio within a run, and each method's speed on the
// second Embree over the first, round by round. The hits of dda against bvh, on each side, travel with
// the speeds.
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace hfe::bench {

struct EmbreeCompareConfig {
  std::filesystem::path self, peer;    // the two hf_bench executables
  std::vector<std::string> childArgs;  // what both are run with: terrains, ray sets, rays, threads, methods
  int rounds = 5;
  // The children's JSON files. Empty: a temporary folder, removed afterwards, on failure too; given: kept.
  std::filesystem::path workDir;
  double timeoutSeconds = 3600;  // per child
  std::function<void(const std::string&)> log = [](const std::string&) {};
};

// One method's figures on one side, on one terrain, ray set and thread count.
struct EmbreeMethodFigures {
  double mrays = 0;       // median over the rounds
  double ratioToBvh = 0;  // median of the ratio within each run; 0 for bvh itself or without bvh
  // Against that side's bvh, from its last run (the rays are the same every round): rays where one hits
  // and the other does not, and the largest relative distance difference where both hit.
  uint64_t rays = 0, hitMissDisagreements = 0;
  double relDtMax = 0;
  bool tracesSurface = true;  // false for floor
  double nsPerRay() const { return mrays > 0 ? 1e3 / mrays : 0; }
};

struct EmbreeCompareRow {
  std::string terrain, raySet, method;
  int threads = 0;
  EmbreeMethodFigures first, second;  // the older Embree's side, the newer's
  double speedup = 0;                 // second over first: median of the Mrays/s ratio round by round
};

struct EmbreeCompareResult {
  std::string firstEmbree, secondEmbree;  // the versions, older first
  std::string firstTool, secondTool;      // the executables
  std::vector<std::string> childArgs;
  int rounds = 0;
  std::vector<EmbreeCompareRow> rows;  // terrain by terrain, in the children's order
};

// Runs the rounds; hfe::Error when a child fails, writes no JSON, or both sides have the same Embree.
EmbreeCompareResult compareEmbree(const EmbreeCompareConfig& config);
void writeEmbreeCompareMarkdown(std::ostream& out, const EmbreeCompareResult& result);

}  // namespace hfe::bench
