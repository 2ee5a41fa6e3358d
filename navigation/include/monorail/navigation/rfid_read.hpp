#pragma once
// One read of a rail tag by the crane's UHF reader: what a reader reports and what the fusion
// takes, whether it came from a device, a file or the simulator.
#include <cstdint>
#include <string>

namespace monorail::navigation {

struct RfidRead {
  std::int64_t t_ns = 0;  ///< sensor time of the read, ns
  int reader_id = 0;      ///< which reader on the crane
  std::string epc;        ///< the tag's 96-bit EPC as 24 hexadecimal digits
  int antenna = 0;        ///< the reader's antenna port, from 1
  double rssi_dbm = 0.0;  ///< peak received signal strength, dBm
};

/// Its state, for a checkpoint (state_archive.hpp).
template <typename Archive>
void archive(Archive& a, RfidRead& r) {
  a(r.t_ns, r.reader_id, r.epc, r.antenna, r.rssi_dbm);
}

}  // namespace monorail::navigation
