#include "bench/embree_compare.h"

#include <hfembree/hfembree.h>

#include "bench/tracer_target.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <fstream>
#include <map>
#include <tuple>

namespace hfe::bench {
namespace {

namespace fs = std::filesystem;

// One child run: its Embree, and its records by (terrain, ray set, method, threads).
using RecordKey = std::tuple<std::string, std::string, std::string, int>;
struct ChildRun {
  std::string embree;
  std::vector<RecordKey> order;
  std::map<RecordKey, nlohmann::json> records;
};

ChildRun runChildBench(const fs::path& tool, const std::vector<std::string>& childArgs, const fs::path& json,
                       double timeoutSeconds) {
  std::vector<std::string> args{tool.string()};
  args.insert(args.end(), childArgs.begin(), childArgs.end());
  args.insert(args.end(), {"--repeats", "1", "--json", json.string()});
  fs::remove(json);
  runMeasuredChild(args, timeoutSeconds);
  std::ifstream in(json);
  if (!in) throw Error(util::commandLine(args) + " wrote no " + json.string());
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("records") || !j.contains("machine"))
    throw Error(json.string() + " is not hf_bench's JSON");
  ChildRun run;
  run.embree = j["machine"].value("embree_version", "");
  for (const nlohmann::json& r : j["records"]) {
    if (r.contains("error")) continue;  // not built (memory): no figures on this side
    RecordKey key{r["terrain"], r["ray_set"], r["method"], r["threads"]};
    if (!run.records.count(key)) run.order.push_back(key);
    run.records[key] = r;
  }
  return run;
}

double mraysOf(const nlohmann::json& r) { return r["mrays_per_s"]["median"].get<double>(); }

// A side's figures of one record over the rounds.
EmbreeMethodFigures figuresOf(const std::vector<ChildRun>& runs, const RecordKey& key) {
  EmbreeMethodFigures f;
  std::vector<double> mrays, ratios;
  for (const ChildRun& run : runs) {
    const auto it = run.records.find(key);
    if (it == run.records.end()) return {};
    mrays.push_back(mraysOf(it->second));
    if (it->second["ratio_to_bvh"].is_number()) ratios.push_back(it->second["ratio_to_bvh"].get<double>());
  }
  f.mrays = median(mrays);
  f.ratioToBvh = ratios.size() == runs.size() ? median(ratios) : 0;
  const nlohmann::json& last = runs.back().records.at(key);
  f.tracesSurface = last["traces_surface"].get<bool>();
  if (f.tracesSurface && last["accuracy"].is_object()) {
    f.rays = last["accuracy"]["rays"].get<uint64_t>();
    f.hitMissDisagreements = last["accuracy"]["hit_miss_disagreements"].get<uint64_t>();
    f.relDtMax = last["accuracy"]["rel_dt_max"].get<double>();
  }
  return f;
}

// "3.13.5" before "4.3.3": by the numbers, not the text.
bool olderVersion(const std::string& a, const std::string& b) {
  auto parts = [](const std::string& v) {
    std::vector<int> p;
    size_t k = 0;
    while (k < v.size() && std::isdigit(static_cast<unsigned char>(v[k]))) {
      size_t end = k;
      p.push_back(std::stoi(v.substr(k), &end));
      k += end;
      if (k < v.size() && v[k] == '.') ++k;
    }
    return p;
  };
  return parts(a) < parts(b);
}

}  // namespace

EmbreeCompareResult compareEmbree(const EmbreeCompareConfig& config) {
  for (const fs::path& tool : {config.self, config.peer})
    if (!isExecutable(tool)) throw Error("--embree-peer: no executable hf_bench at " + tool.string());
  const fs::path selfTool = fs::absolute(config.self), peerTool = fs::absolute(config.peer);
  const fs::path workDir = config.workDir.empty()
                               ? fs::temp_directory_path() / ("hf_bench-embree-" + std::to_string(::getpid()))
                               : config.workDir;
  const RemovedAfterwards removed{config.workDir.empty() ? workDir : fs::path()};
  fs::create_directories(workDir);

  std::vector<ChildRun> selfRuns, peerRuns;
  for (int round = 0; round < config.rounds; ++round) {
    const bool selfFirst = round % 2 == 0;
    for (int k = 0; k < 2; ++k) {
      const bool self = (k == 0) == selfFirst;
      const fs::path& tool = self ? selfTool : peerTool;
      config.log(fmt::format("round {}/{}: {}", round + 1, config.rounds, tool.string()));
      const fs::path json = workDir / fmt::format("{}-{}.json", self ? "self" : "peer", round);
      (self ? selfRuns : peerRuns).push_back(runChildBench(tool, config.childArgs, json, config.timeoutSeconds));
    }
  }
  if (selfRuns.front().embree == peerRuns.front().embree)
    throw Error("--embree-peer: both hf_bench executables use Embree " + selfRuns.front().embree +
                "; the peer must be built against the other one (HFE_EMBREE_VERSION)");

  const bool selfOlder = olderVersion(selfRuns.front().embree, peerRuns.front().embree);
  const std::vector<ChildRun>& first = selfOlder ? selfRuns : peerRuns;
  const std::vector<ChildRun>& second = selfOlder ? peerRuns : selfRuns;
  EmbreeCompareResult result;
  result.firstEmbree = first.front().embree, result.secondEmbree = second.front().embree;
  result.firstTool = (selfOlder ? selfTool : peerTool).string();
  result.secondTool = (selfOlder ? peerTool : selfTool).string();
  result.childArgs = config.childArgs;
  result.rounds = config.rounds;
  for (const RecordKey& key : first.front().order) {
    EmbreeCompareRow row;
    std::tie(row.terrain, row.raySet, row.method, row.threads) = key;
    row.first = figuresOf(first, key);
    row.second = figuresOf(second, key);
    if (row.first.mrays <= 0 || row.second.mrays <= 0) continue;  // figures on one side only
    std::vector<double> ratios;
    for (int r = 0; r < config.rounds; ++r)
      ratios.push_back(mraysOf(second[size_t(r)].records.at(key)) / mraysOf(first[size_t(r)].records.at(key)));
    row.speedup = median(ratios);
    result.rows.push_back(row);
  }
  return result;
}

void writeEmbreeCompareMarkdown(std::ostream& out, const EmbreeCompareResult& r) {
  const std::string& a = r.firstEmbree;
  const std::string& b = r.secondEmbree;
  out << "## hfembree on Embree " << a << " and Embree " << b << "\n\n"
      << r.rounds << " alternating rounds of `hf_bench";
  for (const std::string& s : r.childArgs) out << ' ' << s;
  out << " --repeats 1`, one run of each a round:\n- Embree " << a << ": " << r.firstTool << "\n- Embree " << b << ": "
      << r.secondTool << "\n\n"
      << "ns/ray and dda/bvh (the speed-up of dda over that Embree's bvh) are medians over the rounds; " << b << "/"
      << a << " is the median, round by round, of a method's speed on Embree " << b << " over Embree " << a
      << " (above 1: faster on " << b
      << "). Hit/miss: rays where dda and that Embree's bvh disagree, of all rays; max |dt|/t where both hit. "
         "floor: the DDA geometry's callbacks reduced to the box clip, Embree's own user-geometry path.\n\n"
      << "| terrain | rays | method | thr | ns/ray " << a << " | ns/ray " << b << " | " << b << "/" << a
      << " | dda/bvh " << a << " | dda/bvh " << b << " | hit/miss " << a << " | hit/miss " << b << " | max |dt|/t " << a
      << " | max |dt|/t " << b << " |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto ratio = [](double v) { return v > 0 ? fmt::format("{:.2f}", v) : std::string("—"); };
  auto hitMiss = [](const EmbreeMethodFigures& f) {
    return f.tracesSurface && f.rays ? fmt::format("{}/{}", f.hitMissDisagreements, f.rays) : std::string("—");
  };
  auto dt = [](const EmbreeMethodFigures& f) {
    return f.tracesSurface && f.rays ? fmt::format("{:.1e}", f.relDtMax) : std::string("—");
  };
  for (const EmbreeCompareRow& row : r.rows) {
    const bool vsBvh = row.method != "bvh";
    out << fmt::format("| {} | {} | {} | {} | {:.1f} | {:.1f} | {:.2f} | {} | {} | {} | {} | {} | {} |\n", row.terrain,
                       row.raySet, row.method, row.threads, row.first.nsPerRay(), row.second.nsPerRay(), row.speedup,
                       vsBvh ? ratio(row.first.ratioToBvh) : "—", vsBvh ? ratio(row.second.ratioToBvh) : "—",
                       vsBvh ? hitMiss(row.first) : "—", vsBvh ? hitMiss(row.second) : "—", vsBvh ? dt(row.first) : "—",
                       vsBvh ? dt(row.second) : "—");
  }
}

}  // namespace hfe::bench
