#include "monorail/adapters/simulation/simulation_csv.hpp"

#include <numbers>

#include "monorail/adapters/drive_csv.hpp"
#include "monorail/adapters/rfid_csv.hpp"

namespace monorail::adapters {

namespace {
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

}  // namespace

navigation::Result<std::unique_ptr<SimulationCsvSink>> SimulationCsvSink::create(
    const std::string& folder, bool drive) {
  std::unique_ptr<SimulationCsvSink> sink(new SimulationCsvSink());
  auto imu = ImuCsvWriter::create(folder + "/imu.csv");
  if (!imu) return imu.error();
  sink->imu_ = std::make_unique<ImuCsvWriter>(std::move(imu).value());
  const struct {
    std::unique_ptr<CsvFileWriter>* file;
    const char* name;
    const char* header;
  } files[] = {
      {&sink->rfid_, "/rfid.csv", kRfidCsvHeader},
      {&sink->truth_, "/truth.csv",
       "t,chainage_m,speed_mps,qw,qx,qy,qz,lat_deg,lon_deg,h_m,v_e,v_n,v_u"},
      {&sink->track_, "/track.csv", "chainage_m,lat_deg,lon_deg,h_m"},
      {&sink->tags_, "/tags.csv", "epc,chainage_m"},
  };
  for (const auto& file : files) {
    auto created = CsvFileWriter::create(folder + file.name, file.header);
    if (!created) return created.error();
    *file.file = std::move(created).value();
  }
  if (drive) {
    auto created = CsvFileWriter::create(folder + "/drive.csv", kDriveCsvHeader);
    if (!created) return created.error();
    sink->drive_ = std::move(created).value();
  }
  return sink;
}

void SimulationCsvSink::trackVertex(double chainage_m, const navigation::Geodetic& position) {
  std::string& row = track_->row();
  appendDouble(row, chainage_m);
  appendFields(row, {position.lat_rad * kDegPerRad, position.lon_rad * kDegPerRad, position.h_m});
  track_->endRow();
}

void SimulationCsvSink::tag(const simulation::Tag& tag) {
  std::string& row = tags_->row();
  row += tag.epc;
  appendFields(row, {tag.surveyed_chainage_m});
  tags_->endRow();
}

void SimulationCsvSink::imu(const navigation::ImuSample& sample) {
  imu_->write(sample);
}

void SimulationCsvSink::truth(const simulation::TruthRow& truth) {
  std::string& row = truth_->row();
  const navigation::EarthNavState& s = truth.state;
  appendSecondsFromNanoseconds(row, s.t_ns);
  appendFields(row, {truth.chainage_m, truth.speed_mps, s.q_nb.w(), s.q_nb.x(), s.q_nb.y(),
                     s.q_nb.z(), s.position.lat_rad * kDegPerRad, s.position.lon_rad * kDegPerRad,
                     s.position.h_m, s.v_n.x(), s.v_n.y(), s.v_n.z()});
  truth_->endRow();
}

void SimulationCsvSink::rfid(const navigation::RfidRead& read) {
  std::string& row = rfid_->row();
  appendSecondsFromNanoseconds(row, read.t_ns);
  row += ',' + std::to_string(read.reader_id) + ',' + read.epc + ',' + std::to_string(read.antenna);
  appendFields(row, {read.rssi_dbm});
  rfid_->endRow();
}

void SimulationCsvSink::drive(const navigation::DriveReading& reading) {
  if (!drive_) return;  // created without drive.csv
  appendDriveRow(drive_->row(), reading);
  drive_->endRow();
}

navigation::Result<navigation::Success> SimulationCsvSink::close() {
  navigation::Result<navigation::Success> first = imu_->close();
  for (CsvFileWriter* file : {rfid_.get(), truth_.get(), track_.get(), tags_.get(), drive_.get()}) {
    if (file == nullptr) continue;
    auto closed = file->close();
    if (first && !closed) first = closed;
  }
  return first;
}

}  // namespace monorail::adapters
