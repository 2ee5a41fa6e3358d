// Fuzz target: a service's checkpoint file (services/common/checkpoint_file.hpp), read as a
// restarting SINS or fusion reads it, and the state it carries read into each node. The
// envelope's CRC-32 stops nearly every mutation of a file, so an input whose first byte is odd
// is taken as a state instead, wrapped in a sound envelope: the state reader sees arbitrary
// bytes too. A state taken up is then run on: a batch for the SINS, a read and a drive reading
// for the fusion. Bad input is refused with its reason, never a crash or an allocation beyond
// it.
#include "../../services/common/checkpoint_file.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

#include "../../services/nodes/fusion_node.hpp"
#include "../../services/nodes/sins_node.hpp"
#include "input_file.hpp"
#include "monorail/adapters/dds/convert.hpp"

namespace {

using namespace monorail;

const navigation::TrackMap& map() {
  static const navigation::TrackMap track =
      navigation::TrackMap::build({{0.0, {0.6, 0.2, 100.0}}, {500.0, {0.6 + 7.8e-5, 0.2, 100.0}}},
                                  {})
          .value();
  return track;
}

/// A standing IMU's batch of ten samples at 100 Hz, from `t0_ns`.
void runSins(nodes::SinsNode& sins, const std::string& crane_id, std::int64_t t0_ns) {
  std::vector<navigation::ImuSample> samples;
  for (int i = 1; i <= 10; ++i) {
    samples.push_back({t0_ns + i * 10'000'000, {0.0, 0.0, 7.3e-7}, {0.0, 0.0, 0.0981}});
  }
  std::vector<monorail_ImuIncrement> storage;
  monorail_ImuBatch batch{};
  dds::toDds(crane_id, 1'000'000, samples, 0, storage, batch);
  sins.onBatch(batch);
}

void runFusion(nodes::FusionNode& fusion, const std::string& crane_id) {
  monorail_RfidRead read{};
  dds::toDds(crane_id, 1'000'000, {1'000'000'000, 1, "E28011606000000000000001", 1, -50.0}, read);
  fusion.onRead(read);
  navigation::DriveReading reading;
  reading.t_ns = 1'000'000'000;
  reading.encoder_count = 12345;
  monorail_DriveState drive{};
  dds::toDds(crane_id, 1'000'000, reading, drive);
  fusion.onDrive(drive);
}

void restoreInto(const nodes::Checkpoint& checkpoint) {
  nodes::Report report;
  navigation::TrackNavigatorConfig navigator;
  navigator.init_chainage_m = 10.0;
  nodes::SinsNode sins(
      {checkpoint.crane_id, navigator, 20, checkpoint.fingerprint}, map(), report,
      [](const monorail_NavState&) {}, [](std::uint64_t) {});
  if (sins.restore(checkpoint)) runSins(sins, checkpoint.crane_id, checkpoint.t_ns);
  nodes::FusionNode fusion({checkpoint.crane_id, navigator, 10.0, checkpoint.fingerprint}, map(),
                           report, {});
  if (fusion.restore(checkpoint)) runFusion(fusion, checkpoint.crane_id);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 0 && (data[0] & 1) != 0) {
    nodes::Checkpoint checkpoint;
    checkpoint.kind =
        (data[0] & 2) != 0 ? nodes::CheckpointKind::kFusion : nodes::CheckpointKind::kSins;
    checkpoint.crane_id = "crane-1";
    checkpoint.state.assign(data + 1, data + size);
    restoreInto(nodes::decodeCheckpoint(nodes::encodeCheckpoint(checkpoint)).value());
    return 0;
  }
  const service::CheckpointFile file(fuzz::inputFile("sins.checkpoint", data, size));
  auto loaded = file.load();
  if (loaded && loaded.value()) restoreInto(*loaded.value());
  return 0;
}
