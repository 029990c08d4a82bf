#pragma once
// Google Benchmark reporter for the simulator benchmarks: console output as usual, and each
// benchmark's items per second (env steps per second) kept for the summary lines.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace ocean::bench {

class RateReporter : public benchmark::ConsoleReporter {
 public:
  RateReporter() : ConsoleReporter(isatty(fileno(stdout)) ? OO_ColorTabular : OO_Tabular) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      const auto rate = run.counters.find("items_per_second");
      if (run.run_type == Run::RT_Iteration && rate != run.counters.end())
        rates[run.benchmark_name()] = rate->second;
    }
  }
  std::map<std::string, double> rates;  // benchmark name -> items (env steps) per second
};

}  // namespace ocean::bench
