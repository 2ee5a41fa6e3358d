#pragma once
// The simulator's outputs as CSV files in one folder:
//   imu.csv   t,dtheta_x,dtheta_y,dtheta_z,dv_x,dv_y,dv_z
//   rfid.csv  t,reader_id,epc,antenna,rssi_dbm
//   drive.csv t,encoder_count,wheel_speed_mps,brake,mode,commanded_speed_mps,fault_flags
//             (adapters/drive_csv.hpp; only when the scenario has a drive)
//   truth.csv t,chainage_m,speed_mps,qw,qx,qy,qz,lat_deg,lon_deg,h_m,v_e,v_n,v_u
//   track.csv chainage_m,lat_deg,lon_deg,h_m
//   tags.csv  epc,chainage_m   (the surveyed chainage)
#include <memory>
#include <string>

#include "monorail/adapters/csv.hpp"
#include "monorail/adapters/imu_csv.hpp"
#include "monorail/simulation/simulation.hpp"

namespace monorail::adapters {

class SimulationCsvSink final : public simulation::SimulationSink {
 public:
  /// `drive`: write drive.csv too.
  static navigation::Result<std::unique_ptr<SimulationCsvSink>> create(const std::string& folder,
                                                                       bool drive);

  void trackVertex(double chainage_m, const navigation::Geodetic& position) override;
  void tag(const simulation::Tag& tag) override;
  void imu(const navigation::ImuSample& sample) override;
  void truth(const simulation::TruthRow& row) override;
  void rfid(const navigation::RfidRead& read) override;
  void drive(const navigation::DriveReading& reading) override;
  /// Closes every file; the first failure is reported.
  navigation::Result<navigation::Success> close();

 private:
  SimulationCsvSink() = default;
  std::unique_ptr<ImuCsvWriter> imu_;
  std::unique_ptr<CsvFileWriter> rfid_;
  std::unique_ptr<CsvFileWriter> truth_;
  std::unique_ptr<CsvFileWriter> track_;
  std::unique_ptr<CsvFileWriter> tags_;
  std::unique_ptr<CsvFileWriter> drive_;
};

}  // namespace monorail::adapters
