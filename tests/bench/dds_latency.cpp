// monorail-latency: the end-to-end latency of the services, from the publication of an
// ImuBatch to the publication of the StopAdvisory that reflects one of its samples (matched by
// the advisory's input_t_ns), by the samples' source timestamps: the processes share one
// clock on one machine. Prints per crane the count, p50, p99 and max in microseconds, as JSON.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <vector>

#include "../../services/common/startup.hpp"

namespace {

struct CraneLatency {
  std::map<std::int64_t, dds_time_t> published;  ///< sample time -> its batch's publication
  std::vector<double> latencies_us;
};

double quantile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(values.size())));
  return values[std::clamp<std::size_t>(rank, 1, values.size()) - 1];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace monorail;
  service::Startup startup("monorail-latency", "ImuBatch to StopAdvisory latency");
  double seconds = 60.0;
  startup.app()
      .add_option("--seconds", seconds, "how long to listen (wall)")
      ->check(CLI::Range(0.1, 1e5));
  if (!startup.start(argc, argv)) return startup.exitCode();
  std::map<std::string, CraneLatency> cranes;
  const int code = startup.run([&](dds::Participant& participant) {
    dds::Reader<monorail_ImuBatch> batches(participant, "*");
    dds::Reader<monorail_StopAdvisory> advisories(participant, "*");
    dds::WaitSet waitset(participant);
    waitset.attach(batches.handle());
    waitset.attach(advisories.handle());
    startup.signals().notify(waitset);
    dds::StatusCounts counts;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!waitset.stopping() && std::chrono::steady_clock::now() < end) {
      waitset.wait(DDS_MSECS(100));
      batches.updateStatus(counts);
      advisories.updateStatus(counts);
      batches.takeAll([&](const monorail_ImuBatch& b, const dds_sample_info_t& info) {
        if (!info.valid_data) return;
        for (std::uint32_t i = 0; i < b.samples._length; ++i) {
          cranes[b.crane_id].published[b.samples._buffer[i].t_ns] = info.source_timestamp;
        }
      });
      advisories.takeAll([&](const monorail_StopAdvisory& a, const dds_sample_info_t& info) {
        if (!info.valid_data) return;
        CraneLatency& crane = cranes[a.crane_id];
        const auto batch = crane.published.find(a.input_t_ns);
        if (batch == crane.published.end()) return;
        crane.latencies_us.push_back(static_cast<double>(info.source_timestamp - batch->second) /
                                     1e3);
        // Batches up to this one are answered; later advisories reflect later ones.
        crane.published.erase(crane.published.begin(), std::next(batch));
      });
    }
  });
  std::ostringstream json;
  json << "{";
  const char* separator = "";
  for (const auto& [id, crane] : cranes) {
    json << separator << "\n  \"" << id << "\": {\"count\": " << crane.latencies_us.size()
         << ", \"p50_us\": " << quantile(crane.latencies_us, 0.5)
         << ", \"p99_us\": " << quantile(crane.latencies_us, 0.99)
         << ", \"max_us\": " << quantile(crane.latencies_us, 1.0) << "}";
    separator = ",";
  }
  json << "\n}\n";
  std::fputs(json.str().c_str(), stdout);
  return code;
}
