#pragma once
// Sensor time for a device that numbers its samples but has no clock the host can read: the
// sample counter, unwrapped, and the host's arrival times fitted to a line, index -> time.
//
// What it assumes: the device samples at a constant rate (its crystal's, within
// rate_tolerance_ppm of nominal) over the model's memory; a frame's delay from its sample
// instant to its arrival is a fixed part (latency_s) plus a jitter that averages out over the
// memory (serial buffering, USB polling, scheduling; the arrival of frames read in a burst is
// back-dated by ImuDevice); the host clock is CLOCK_MONOTONIC, which never steps.
//
// Between two frames less than half a counter's cycle apart in arrival (64 ms at 1 kHz with a
// counter of 128) the counter's step tells the samples lost. After a longer silence the counter
// may have wrapped any number of times, or the device restarted: a new stream starts, and the
// samples lost are told by the time.
//
// Stamps are never stepped within a stream, only slewed towards the model by at most slew_ppm
// of the time elapsed, as ntpd slews a clock: the navigation's uniform sample period holds,
// and the first frame's delay fades in seconds. A new stream starts at its first frame's
// arrival and keeps only the rate learnt.
#include <cstdint>

#include "monorail/navigation/result.hpp"

namespace monorail::adapters {

struct DeviceClockSettings {
  double nominal_rate_hz = 1000.0;    ///< the device's configured output rate, Hz
  double rate_tolerance_ppm = 200.0;  ///< its rate's tolerance: the fitted rate stays within
  double latency_s = 0.0;             ///< fixed delay from sample instant to arrival, s
  double memory_s = 60.0;             ///< the fit forgets with this time constant, s
  double slew_ppm = 500.0;            ///< stamps approach the model at most this fast
  double settle_s = 2.0;              ///< the nominal rate is used until this much is fitted, s
};

struct DeviceStamp {
  std::int64_t t_ns = 0;     ///< the sample's instant in host time, ns
  std::uint64_t missed = 0;  ///< samples lost before this one (the counter's, or the time's)
  bool new_stream = false;   ///< the first of a stream: its time is stepped, not slewed
};

class DeviceClock {
 public:
  DeviceClock(const DeviceClockSettings& settings, std::uint32_t counter_modulus);

  /// The time of the frame with `counter` that arrived at `arrival_ns`; an error for a counter
  /// out of range or one that repeats the last (a duplicate frame).
  navigation::Result<DeviceStamp> stamp(std::uint32_t counter, std::int64_t arrival_ns);
  /// The next frame starts a new stream (the device was reopened).
  void restartStream() { stream_started_ = false; }

  /// The fitted sample period, s (the nominal one until settled).
  double period_s() const { return period_ns_ / 1e9; }

 private:
  /// The exponentially forgetting least-squares line through (index, arrival).
  struct Fit {
    void add(double index, double arrival_ns, double forgetting);
    double weight = 0.0;
    double mean_index = 0.0;
    double mean_arrival_ns = 0.0;
    double sxx = 0.0;
    double sxy = 0.0;
  };

  void startStream(std::int64_t arrival_ns);
  void slewTowardsTheFit(std::uint64_t step);
  void refitPeriod();

  DeviceClockSettings settings_;
  std::uint32_t modulus_;
  double nominal_period_ns_;
  double period_ns_;
  double forgetting_;  ///< per sample
  bool stream_started_ = false;
  std::int64_t stream_origin_ns_ = 0;  ///< first arrival of the stream, ns
  std::uint64_t stream_index_ = 0;     ///< samples since the stream's first
  std::uint32_t last_counter_ = 0;
  std::int64_t last_arrival_ns_ = 0;
  double last_stamp_ns_ = 0.0;  ///< relative to stream_origin_ns_
  Fit fit_;
};

}  // namespace monorail::adapters
