// Fuzz target: a service's checkpoint file (services/common/checkpoint_file.hpp), read as a
// restarting SINS or fusion reads it, and the state it carries read into each node. The
// envelope's CRC-32 stops nearly every mutation of a file, so an input whose first byte is odd
// is taken as a state instead, wrapped in a sound envelope: the state reader sees arbitrary
// bytes too. Bad input is refused with its reason, never a crash or an allocation beyond it.
#include "../../services/common/checkpoint_file.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

#include "../../services/nodes/fusion_node.hpp"
#include "../../services/nodes/sins_node.hpp"
#include "input_file.hpp"

namespace {

using namespace monorail;

const navigation::TrackMap& map() {
  static const navigation::TrackMap track =
      navigation::TrackMap::build({{0.0, {0.6, 0.2, 100.0}}, {500.0, {0.6 + 7.8e-5, 0.2, 100.0}}},
                                  {})
          .value();
  return track;
}

void restoreInto(const nodes::Checkpoint& checkpoint) {
  nodes::Report report;
  navigation::TrackNavigatorConfig navigator;
  navigator.init_chainage_m = 10.0;
  nodes::SinsNode sins(
      {checkpoint.crane_id, navigator, 20, checkpoint.fingerprint}, map(), report,
      [](const monorail_NavState&) {}, [](std::uint64_t) {});
  static_cast<void>(sins.restore(checkpoint));
  nodes::FusionNode fusion({checkpoint.crane_id, navigator, 10.0, checkpoint.fingerprint}, map(),
                           report, {});
  static_cast<void>(fusion.restore(checkpoint));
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
