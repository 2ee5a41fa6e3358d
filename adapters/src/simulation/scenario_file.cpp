#include "monorail/adapters/simulation/scenario_file.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <set>

namespace monorail::adapters {

namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

std::string lineOf(const std::string& path, const toml::node& node) {
  return path + ":" + std::to_string(node.source().begin.line);
}

/// Reads the keys of one table into struct fields, keeping the first problem and the keys it
/// knew, so that unknown (misspelt) keys are reported too.
class SectionReader {
 public:
  SectionReader(const std::string& path, const toml::table& table, std::string section)
      : path_(path), table_(table), section_(std::move(section)) {}

  void number(const char* key, double& target) {
    if (const toml::node* node = find(key)) {
      if (const auto value = node->value<double>(); value && std::isfinite(*value)) {
        target = *value;
      } else {
        fail(*node, key, "expected a finite number");
      }
    }
  }
  void integer(const char* key, int& target) {
    if (const toml::node* node = find(key)) {
      if (const auto value = node->value<std::int64_t>();
          value && node->is_integer() && *value >= -(1LL << 31) && *value < (1LL << 31)) {
        target = static_cast<int>(*value);
      } else {
        fail(*node, key, "expected an integer");
      }
    }
  }
  void integer64(const char* key, std::int64_t& target) {
    if (const toml::node* node = find(key)) {
      if (node->is_integer()) {
        target = *node->value<std::int64_t>();
      } else {
        fail(*node, key, "expected an integer");
      }
    }
  }
  void boolean(const char* key, bool& target) {
    if (const toml::node* node = find(key)) {
      if (node->is_boolean()) {
        target = *node->value<bool>();
      } else {
        fail(*node, key, "expected true or false");
      }
    }
  }
  void text(const char* key, std::string& target) {
    if (const toml::node* node = find(key)) {
      if (node->is_string()) {
        target = *node->value<std::string>();
      } else {
        fail(*node, key, "expected a string");
      }
    }
  }
  const toml::node* node(const char* key) { return find(key); }

  navigation::Result<navigation::Success> finish() {
    if (error_) return *error_;
    for (const auto& [key, value] : table_) {
      if (!used_.contains(std::string(key.str()))) {
        return navigation::Error{lineOf(path_, value) + ": " + section_ + std::string(key.str()) +
                                 ": unknown key"};
      }
    }
    return navigation::Success{};
  }
  void fail(const toml::node& node, const std::string& key, const std::string& what) {
    if (!error_)
      error_ = navigation::Error{lineOf(path_, node) + ": " + section_ + key + ": " + what};
  }

 private:
  const toml::node* find(const char* key) {
    used_.insert(key);
    return table_.get(key);
  }
  const std::string& path_;
  const toml::table& table_;
  std::string section_;
  std::set<std::string> used_;
  std::optional<navigation::Error> error_;
};

void readIrregularity(SectionReader& r, simulation::TrackIrregularityConfig& c) {
  r.integer("roughness_level", c.roughness_level);
  r.number("reference_frequency_per_m", c.reference_frequency_per_m);
  r.number("cutoff_frequency_per_m", c.cutoff_frequency_per_m);
  r.number("grid_step_m", c.grid_step_m);
  r.number("beam_length_m", c.beam_length_m);
  r.number("joint_depth_m", c.joint_depth_m);
  r.number("joint_width_m", c.joint_width_m);
  r.number("suspension_spacing_m", c.suspension_spacing_m);
  r.number("suspension_sag_m", c.suspension_sag_m);
}

void readCrane(SectionReader& r, simulation::SimulationScenario& s) {
  simulation::CraneParameters& c = s.crane;
  r.boolean("vibration", s.vibration);
  r.number("hang_m", s.hang_m);
  double sway_deg = s.sway.amplitude_rad / kRadPerDeg;
  r.number("sway_amplitude_deg", sway_deg);
  s.sway.amplitude_rad = sway_deg * kRadPerDeg;
  r.number("sway_period_s", s.sway.period_s);
  r.number("cab_mass_kg", c.cab_mass_kg);
  r.number("driving_unit_mass_kg", c.driving_unit_mass_kg);
  r.number("cab_pitch_inertia_kgm2", c.cab_pitch_inertia_kgm2);
  r.number("cab_roll_inertia_kgm2", c.cab_roll_inertia_kgm2);
  r.number("cab_yaw_inertia_kgm2", c.cab_yaw_inertia_kgm2);
  r.number("unit_yaw_inertia_kgm2", c.unit_yaw_inertia_kgm2);
  r.number("wheelbase_m", c.wheelbase_m);
  r.integer("bearing_wheel_pairs", c.bearing_wheel_pairs);
  r.number("guide_half_base_m", c.guide_half_base_m);
  r.number("fore_mount_arm_m", c.fore_mount_arm_m);
  r.number("aft_mount_arm_m", c.aft_mount_arm_m);
  r.number("mount_height_m", c.mount_height_m);
  r.number("wheel_stiffness_npm", c.wheel_stiffness_npm);
  r.number("wheel_damping_nspm", c.wheel_damping_nspm);
  r.number("guide_stiffness_npm", c.guide_stiffness_npm);
  r.number("guide_damping_nspm", c.guide_damping_nspm);
  r.number("mount_stiffness_npm", c.mount_stiffness_npm);
  r.number("mount_damping_nspm", c.mount_damping_nspm);
  r.number("mount_lateral_stiffness_npm", c.mount_lateral_stiffness_npm);
  r.number("mount_lateral_damping_nspm", c.mount_lateral_damping_nspm);
  r.number("mount_roll_damping_nmsprad", c.mount_roll_damping_nmsprad);
}

void readMotion(SectionReader& r, simulation::SpeedProfileConfig& c) {
  r.number("start_chainage_m", c.start_chainage_m);
  r.number("start_dwell_s", c.start_dwell_s);
  r.number("cruise_speed_mps", c.cruise_speed_mps);
  r.number("peak_acceleration_mps2", c.peak_acceleration_mps2);
  r.number("peak_deceleration_mps2", c.peak_deceleration_mps2);
  r.number("cruise_distance_m", c.cruise_distance_m);
  r.number("end_dwell_s", c.end_dwell_s);
}

void readImu(SectionReader& r, simulation::SimulationScenario& s) {
  r.number("rate_hz", s.imu_rate_hz);
  std::string grade = "paper-fog";
  r.text("grade", grade);
  // A perfect IMU is the simulator's own grade; the others are the crane's datasheets.
  const bool perfect = grade == "perfect";
  auto named = navigation::imuSpecificationNamed(perfect ? "paper-fog" : grade);
  if (!named) {
    r.fail(*r.node("grade"), "grade",
           "expected paper-fog, tactical-mems or perfect, got '" + grade + "'");
  }
  navigation::ImuSpecification specification =
      named ? named.value() : navigation::ImuSpecification::paperFibreOptic();
  // The datasheet's fields over the grade's: what this crane's IMU type specifies.
  for (const navigation::ImuSpecificationField& field : navigation::imuSpecificationFields()) {
    r.number(field.key, specification.*field.value);
    if (const toml::node* node = r.node(field.key); node && perfect) {
      r.fail(*node, field.key, "a perfect IMU has no errors to specify");
    }
  }
  s.imu = perfect ? std::nullopt : std::optional(specification);
}

void readTags(SectionReader& r, simulation::TagLayoutConfig& c) {
  r.number("first_tag_m", c.first_tag_m);
  r.number("spacing_m", c.spacing_m);
  r.number("survey_sigma_m", c.survey_sigma_m);
  r.integer("misplaced_tag", c.misplaced_tag);
  r.number("misplaced_by_m", c.misplaced_by_m);
}

void readReader(SectionReader& r, simulation::ReaderConfig& c) {
  r.integer("reader_id", c.reader_id);
  r.integer("antenna", c.antenna);
  r.number("antenna_offset_m", c.antenna_offset_m);
  r.number("read_zone_m", c.read_zone_m);
  r.number("antenna_height_m", c.antenna_height_m);
  r.number("read_rate_hz", c.read_rate_hz);
  r.number("round_jitter", c.round_jitter);
  r.number("read_miss_probability", c.read_miss_probability);
  r.number("tag_miss_probability", c.tag_miss_probability);
  r.number("rssi_at_1m_dbm", c.rssi_at_1m_dbm);
  r.number("path_loss_exponent", c.path_loss_exponent);
  r.number("rssi_noise_dbm", c.rssi_noise_dbm);
  r.integer64("timestamp_resolution_ns", c.timestamp_resolution_ns);
}

void readDrive(SectionReader& r, simulation::DriveUnitConfig& c) {
  r.boolean("enabled", c.enabled);
  r.number("rate_hz", c.rate_hz);
  r.number("metres_per_count", c.metres_per_count);
  r.boolean("reports_speed", c.reports_speed);
  r.number("speed_noise_mps", c.speed_noise_mps);
  r.number("scale_error_min", c.scale_error_min);
  r.number("scale_error_max", c.scale_error_max);
  r.number("latency_s", c.latency_s);
  r.number("creep_per_mps2", c.creep_per_mps2);
  r.number("slip_events_per_m", c.slip_events_per_m);
  r.number("slip_event_m", c.slip_event_m);
  r.number("slip_event_s", c.slip_event_s);
  r.number("brake_delay_s", c.brake_delay_s);
  std::string fault = "none";
  r.text("fault", fault);
  if (auto named = simulation::driveFaultNamed(fault)) {
    c.fault = named.value();
  } else if (const toml::node* node = r.node("fault")) {
    r.fail(*node, "fault", "expected none, stuck, runaway or dropped");
  }
  r.number("fault_at_s", c.fault_at_s);
  r.number("runaway_mps", c.runaway_mps);
}

navigation::Result<navigation::Success> readTrack(const std::string& path, const toml::table& table,
                                                  simulation::TrackGeometryConfig& c) {
  SectionReader r(path, table, "track.");
  double lat_deg = c.anchor.lat_rad / kRadPerDeg;
  double lon_deg = c.anchor.lon_rad / kRadPerDeg;
  double heading_deg = c.initial_heading_rad / kRadPerDeg;
  r.number("anchor_lat_deg", lat_deg);
  r.number("anchor_lon_deg", lon_deg);
  r.number("anchor_h_m", c.anchor.h_m);
  r.number("initial_heading_deg", heading_deg);
  c.anchor.lat_rad = lat_deg * kRadPerDeg;
  c.anchor.lon_rad = lon_deg * kRadPerDeg;
  c.initial_heading_rad = heading_deg * kRadPerDeg;
  if (const toml::node* segments = r.node("segments")) {
    const toml::array* array = segments->as_array();
    if (array == nullptr) {
      r.fail(*segments, "segments", "expected an array of tables ([[track.segments]])");
      return r.finish();
    }
    c.segments.clear();
    for (std::size_t i = 0; i < array->size(); ++i) {
      const toml::table* segment_table = (*array)[i].as_table();
      const std::string name = "track.segments[" + std::to_string(i) + "].";
      if (segment_table == nullptr) {
        return navigation::Error{lineOf(path, (*array)[i]) + ": " + name + ": expected a table"};
      }
      SectionReader segment_reader(path, *segment_table, name);
      simulation::TrackSegment segment;
      segment_reader.number("length_m", segment.length_m);
      segment_reader.number("curvature_start_per_m", segment.curvature_start_per_m);
      segment_reader.number("curvature_end_per_m", segment.curvature_end_per_m);
      segment_reader.number("grade_start", segment.grade_start);
      segment_reader.number("grade_end", segment.grade_end);
      if (auto done = segment_reader.finish(); !done) return done;
      c.segments.push_back(segment);
    }
  }
  return r.finish();
}

/// Puts "FILE:LINE: " before a validation message of the simulation "section.key: ...", with the
/// line of the key if the file has it, else of the nearest enclosing table.
navigation::Error locate(const std::string& path, const toml::table& root,
                         const std::string& message) {
  std::string key = message.substr(0, message.find(':'));
  while (!key.empty()) {
    if (const toml::node_view<const toml::node> node = root.at_path(key); node) {
      return navigation::Error{lineOf(path, *node.node()) + ": " + message};
    }
    const std::size_t cut = key.find_last_of(".[");
    key = cut == std::string::npos ? std::string() : key.substr(0, cut);
  }
  return navigation::Error{path + ": " + message};
}

}  // namespace

navigation::Result<simulation::SimulationScenario> loadScenario(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& error) {
    // Line 0 means the file itself could not be read.
    const auto line = error.source().begin.line;
    return navigation::Error{path + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                             std::string(error.description())};
  }
  simulation::SimulationScenario scenario;
  SectionReader top(path, root, "");
  const auto section = [&](const char* name) -> const toml::table* {
    const toml::node* node = top.node(name);
    if (node == nullptr) return nullptr;
    if (!node->is_table()) top.fail(*node, name, "expected a table");
    return node->as_table();
  };
  if (const toml::table* t = section("track")) {
    if (auto done = readTrack(path, *t, scenario.track); !done) return done.error();
  }
  const auto readSection = [&](const char* name,
                               auto read) -> navigation::Result<navigation::Success> {
    if (const toml::table* t = section(name)) {
      SectionReader r(path, *t, std::string(name) + ".");
      read(r);
      return r.finish();
    }
    return navigation::Success{};
  };
  for (auto done : {
           readSection("vertical",
                       [&](SectionReader& r) { readIrregularity(r, scenario.vertical); }),
           readSection("lateral", [&](SectionReader& r) { readIrregularity(r, scenario.lateral); }),
           readSection("crane", [&](SectionReader& r) { readCrane(r, scenario); }),
           readSection("motion", [&](SectionReader& r) { readMotion(r, scenario.motion); }),
           readSection("imu", [&](SectionReader& r) { readImu(r, scenario); }),
           readSection("tags", [&](SectionReader& r) { readTags(r, scenario.tags); }),
           readSection("reader", [&](SectionReader& r) { readReader(r, scenario.reader); }),
           readSection("drive", [&](SectionReader& r) { readDrive(r, scenario.drive); }),
           top.finish(),
       }) {
    if (!done) return done.error();
  }
  if (auto valid = simulation::validate(scenario); !valid) {
    return locate(path, root, valid.error().message);
  }
  return scenario;
}

}  // namespace monorail::adapters
