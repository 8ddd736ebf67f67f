// hf_bench's records as a table for people, and as JSON and CSV for programs.
#pragma once
#include "bench/machine.h"
#include "bench/record.h"

// nlohmann/json (Debian nlohmann-json3-dev): a well-kept JSON library instead of hand-written escaping.
#include <nlohmann/json.hpp>

#include <ostream>
#include <string>
#include <vector>

namespace hfe::bench {

void writeTable(std::ostream& out, const std::vector<Record>& records);
// Per terrain: its size, generation or load time, peak process memory and reference; per method its build
// time and bytes a sample (dda16: its height error), or why it has no figures.
void writeTerrainSummary(std::ostream& out, const std::vector<Record>& records);
// Blocks tested per ray by hierarchy level, finest first: "3.1/1.2/0.4" (empty without levels).
std::string blockVisits(const std::vector<double>& perLevel);
// {"machine": {...}, "command": ..., each member of extra (such as "targets"), "records": [one object per
// record]}
void writeJson(const std::string& path, const Machine& machine, const std::string& command,
               const std::vector<Record>& records,
               const nlohmann::ordered_json& extra = nlohmann::ordered_json::object());
void writeCsv(const std::string& path, const std::vector<Record>& records);

}  // namespace hfe::bench
