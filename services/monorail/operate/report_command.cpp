// monorail report: what the navigation believed, from a capture, for the engineer who asks why
// a crane parked where it did. Per crane: PNG plots drawn by gnuplot from tab-separated series
// (kept beside them, for other tools), and a Markdown summary of the stops, errors, gaps and
// rejected samples of every crane.
#include <Eigen/Geometry>  // the cross products of the compensation
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "commands.hpp"
#include "monorail/adapters/dds/capture_channels.hpp"
#include "monorail/adapters/dds/cdr.hpp"
#include "monorail/navigation/coning_sculling.hpp"
#include "monorail/navigation/odometer.hpp"

namespace monorail::tool {

namespace {

constexpr double kNs = 1e-9;

/// One stop: a target as dispatch set it, and the advice given for it until a target of the
/// same id was set again.
struct Stop {
  monorail_StopTarget target;
  std::vector<std::size_t> advisories;  ///< into CraneSeries::advisories, in the order received
};

/// One crane's series, in the order received.
struct CraneSeries {
  std::int64_t t0_ns = 0;  ///< the first sample's time: plots start at 0 s
  bool has_t0 = false;
  std::vector<monorail_FusedPose> poses;
  std::vector<monorail_CraneTruth> truth;
  std::vector<monorail_RailFix> fixes;
  std::vector<monorail_StopAdvisory> advisories;
  std::vector<Stop> stops;
  std::map<std::string, monorail_ServiceStatus> last_status;  ///< by service
  /// Per pair of IMU samples, the paper's two-sample corrections: t, |coning|, |sculling|.
  std::vector<std::array<double, 3>> compensation;
  std::vector<std::int64_t> imu_times_ns;
  std::optional<monorail_ImuIncrement> unpaired;  ///< the first sample of the next pair
  std::uint64_t imu_batches = 0, imu_batch_gaps = 0;
  std::uint64_t last_batch_sequence = 0;
  std::map<std::string, std::uint64_t> messages;  ///< by topic
};

void noteTime(CraneSeries& s, std::int64_t t_ns) {
  if (!s.has_t0 || t_ns < s.t0_ns) s.t0_ns = t_ns;
  s.has_t0 = true;
}

void addImu(CraneSeries& s, const monorail_ImuBatch& batch) {
  ++s.imu_batches;
  if (s.last_batch_sequence != 0 && batch.sequence_number > s.last_batch_sequence + 1) {
    s.imu_batch_gaps += batch.sequence_number - s.last_batch_sequence - 1;
  }
  s.last_batch_sequence = batch.sequence_number;
  for (std::uint32_t i = 0; i < batch.samples._length; ++i) {
    const monorail_ImuIncrement& x = batch.samples._buffer[i];
    s.imu_times_ns.push_back(x.t_ns);
    noteTime(s, x.t_ns);
    // Consecutive pairs of samples, across batches: the paper's N = 2 update, its coning and
    // sculling terms.
    if (!s.unpaired) {
      s.unpaired = x;
      continue;
    }
    const monorail_ImuIncrement& a = *s.unpaired;
    const navigation::Vector3<double> dtheta[2] = {
        {a.dtheta_rad[0], a.dtheta_rad[1], a.dtheta_rad[2]},
        {x.dtheta_rad[0], x.dtheta_rad[1], x.dtheta_rad[2]}};
    const navigation::Vector3<double> dv[2] = {{a.dv_mps[0], a.dv_mps[1], a.dv_mps[2]},
                                               {x.dv_mps[0], x.dv_mps[1], x.dv_mps[2]}};
    const auto c = navigation::compensate<double>(dtheta, dv);
    s.compensation.push_back({static_cast<double>(x.t_ns), c.coning_b.norm(), c.sculling_b.norm()});
    s.unpaired.reset();
  }
}

template <typename T>
bool take(std::vector<T>& into, const mcap::Message& m) {
  auto decoded = dds::decode<T>(m.data);
  if (!decoded) return false;
  into.push_back(*decoded.value());
  return true;
}

/// A target starts a stop of its own, even where its id is that of an earlier one; the same
/// target written again goes on with the stop, as the advisor takes it (StopAdvisor::setTarget).
bool takeTarget(CraneSeries& s, const mcap::Message& m) {
  auto target = dds::decode<monorail_StopTarget>(m.data);
  if (!target) return false;
  const monorail_StopTarget& taken = *target.value();
  const bool again = !s.stops.empty() &&
                     std::string(s.stops.back().target.target_id) == taken.target_id &&
                     s.stops.back().target.chainage_m == taken.chainage_m &&
                     s.stops.back().target.tolerance_m == taken.tolerance_m;
  if (!again) s.stops.push_back({taken, {}});
  return true;
}

/// An advisory belongs to the latest stop of its target id.
bool takeAdvisory(CraneSeries& s, const mcap::Message& m) {
  if (!take(s.advisories, m)) return false;
  const monorail_StopAdvisory& advisory = s.advisories.back();
  const auto stop = std::find_if(s.stops.rbegin(), s.stops.rend(), [&](const Stop& x) {
    return std::string(x.target.target_id) == advisory.target_id;
  });
  if (stop != s.stops.rend()) stop->advisories.push_back(s.advisories.size() - 1);
  return true;
}

/// Decodes what the report needs, by crane (the writer's partition).
std::map<std::string, CraneSeries> collect(const mcap::Contents& capture, const std::string& only,
                                           std::uint64_t& undecodable) {
  std::map<std::string, CraneSeries> cranes;
  for (const mcap::Message& m : capture.messages) {
    const auto channel_it = capture.channels.find(m.channel_id);
    if (channel_it == capture.channels.end()) continue;
    const mcap::Channel& channel = channel_it->second;
    const auto kind = dds::sampleKindOf(channel);
    if (!kind || kind.value() != dds::SampleKind::kData) continue;
    const std::string topic = dds::ddsTopicOf(channel);
    bool ok = true;
    if (topic == "ServiceStatus") {
      auto status = dds::decode<monorail_ServiceStatus>(m.data);
      if (!status) {
        ++undecodable;
        continue;
      }
      const std::string crane = status.value()->crane_id;
      if (crane.empty() || (!only.empty() && crane != only)) continue;
      cranes[crane].last_status[status.value()->service] = *status.value();
      continue;
    }
    const std::string crane = dds::partitionOf(channel);
    if (crane.empty() || (!only.empty() && crane != only)) continue;
    CraneSeries& s = cranes[crane];
    ++s.messages[topic];
    if (topic == "FusedPose") ok = take(s.poses, m);
    if (topic == "CraneTruth") ok = take(s.truth, m);
    if (topic == "RailFix") ok = take(s.fixes, m);
    if (topic == "StopAdvisory") ok = takeAdvisory(s, m);
    if (topic == "StopTarget") ok = takeTarget(s, m);
    if (topic == "ImuBatch") {
      auto batch = dds::decode<monorail_ImuBatch>(m.data);
      ok = static_cast<bool>(batch);
      if (batch) addImu(s, *batch.value());
    }
    if (!ok) ++undecodable;
  }
  return cranes;
}

/// The truth's chainage at `t_ns`, linearly between its samples; NaN without truth there.
double truthAt(const CraneSeries& s, std::int64_t t_ns) {
  const auto later =
      std::lower_bound(s.truth.begin(), s.truth.end(), t_ns,
                       [](const monorail_CraneTruth& x, std::int64_t t) { return x.t_ns < t; });
  if (later == s.truth.end() || later == s.truth.begin()) return std::nan("");
  const auto before = later - 1;
  const double f =
      static_cast<double>(t_ns - before->t_ns) / static_cast<double>(later->t_ns - before->t_ns);
  return before->chainage_m + f * (later->chainage_m - before->chainage_m);
}

/// Where the crane truly was at `t_ns`: between truth samples as truthAt, and after the last
/// one where it stood there (below 1 mm/s), as it does at the end of a simulated run (its last
/// poses come just after its last truth sample). NaN otherwise.
double truthWhereStood(const CraneSeries& s, std::int64_t t_ns) {
  constexpr double kStandingMps = 1e-3;
  const double between = truthAt(s, t_ns);
  if (std::isfinite(between) || s.truth.empty()) return between;
  const monorail_CraneTruth& last = s.truth.back();
  return t_ns >= last.t_ns && std::abs(last.speed_mps) < kStandingMps ? last.chainage_m
                                                                      : std::nan("");
}

/// How a stop went, from the advice given for it with poses. Advice for want of poses
/// (STOP_NO_POSE) comes from the advisor's wall clock once the navigation has gone quiet (at
/// the end of every run): it says nothing of where the crane stopped.
struct StopOutcome {
  std::optional<std::int64_t> stopped_ns;       ///< the last entry into stop, held or overshoot
  std::optional<std::int64_t> held_ns;          ///< the first advice of held
  const monorail_StopAdvisory* last = nullptr;  ///< the last advice given with a pose
  bool without_poses = false;                   ///< advice for want of poses came after it
  double truth_less_target_m = std::nan("");    ///< at the last advice with a pose
};

StopOutcome outcomeOf(const CraneSeries& s, const Stop& stop) {
  const auto stopped = [](const monorail_StopAdvisory& a) {
    return a.phase >= monorail_STOP_STOP && a.phase <= monorail_STOP_OVERSHOOT;
  };
  StopOutcome outcome;
  for (const std::size_t i : stop.advisories) {
    const monorail_StopAdvisory& a = s.advisories[i];
    if (a.phase == monorail_STOP_NO_POSE) {
      outcome.without_poses = true;
      continue;
    }
    if (stopped(a) && !(outcome.last && stopped(*outcome.last))) outcome.stopped_ns = a.t_ns;
    if (!outcome.held_ns && a.phase == monorail_STOP_HELD) outcome.held_ns = a.t_ns;
    outcome.last = &a;
    outcome.without_poses = false;
  }
  if (outcome.last) {
    outcome.truth_less_target_m = truthWhereStood(s, outcome.last->t_ns) - stop.target.chainage_m;
  }
  return outcome;
}

/// The rows written of each series, by its file's name ("pose").
using SeriesRows = std::map<std::string, std::size_t>;

SeriesRows writeSeries(const std::filesystem::path& dir, const CraneSeries& s) {
  SeriesRows rows;
  const auto seconds = [&](std::int64_t t_ns) { return static_cast<double>(t_ns - s.t0_ns) * kNs; };
  std::ofstream pose(dir / "pose.tsv");
  pose << "# t_s\tchainage_m\tsigma_m\tspeed_mps\tsigma_speed_mps\tstatus\ttruth_error_m\t"
          "protection_level_m\n";
  for (const auto& p : s.poses) {
    if (p.status == monorail_POSE_ALIGNING) continue;
    ++rows["pose"];
    pose << seconds(p.t_ns) << '\t' << p.chainage_m << '\t' << p.sigma_chainage_m << '\t'
         << p.speed_mps << '\t' << p.sigma_speed_mps << '\t' << static_cast<int>(p.status) << '\t'
         << p.chainage_m - truthAt(s, p.t_ns) << '\t' << p.protection_level_m << '\n';
  }
  std::ofstream truth(dir / "truth.tsv");
  truth << "# t_s\tchainage_m\tspeed_mps\n";
  for (const auto& t : s.truth) {
    ++rows["truth"];
    truth << seconds(t.t_ns) << '\t' << t.chainage_m << '\t' << t.speed_mps << '\n';
  }
  std::ofstream fixes(dir / "fixes.tsv");
  fixes << "# t_s\tinnovation_m\tsigma_innovation_m\tkind\tnis\n";
  for (const auto& f : s.fixes) {
    if (f.kind != monorail_FIX_ACCEPTED && f.kind != monorail_FIX_REJECTED) continue;
    ++rows["fixes"];
    fixes << seconds(f.t_ns) << '\t' << f.innovation_m << '\t'
          << std::sqrt(f.innovation_variance_m2) << '\t' << static_cast<int>(f.kind) << '\t'
          << f.normalised_innovation_squared << '\n';
  }
  std::ofstream compensation(dir / "compensation.tsv");
  compensation << "# t_s\tconing_rad\tsculling_mps\n";
  for (const auto& c : s.compensation) {
    ++rows["compensation"];
    compensation << (c[0] - static_cast<double>(s.t0_ns)) * kNs << '\t' << c[1] << '\t' << c[2]
                 << '\n';
  }
  std::ofstream advisory(dir / "advisory.tsv");
  advisory << "# t_s\tdistance_to_go_m\tphase\tadvised_mps\tconfidence\tin_tolerance\n";
  for (const auto& a : s.advisories) {
    // Advice without a target, or for want of poses, says nothing of the distance to go.
    if (a.target_id[0] == '\0' || a.phase == monorail_STOP_NO_POSE) continue;
    ++rows["advisory"];
    advisory << seconds(a.t_ns) << '\t' << a.distance_to_go_m << '\t' << static_cast<int>(a.phase)
             << '\t' << a.advised_speed_mps << '\t' << a.confidence << '\t'
             << (a.in_tolerance ? 1 : 0) << '\n';
  }
  return rows;
}

/// What every figure's script starts with.
const char* kPlotSetup = R"GNUPLOT(
set terminal pngcairo size 1200,800 font ",11"
set datafile separator "\t"
set grid
set key top left
)GNUPLOT";

/// One figure of the report, drawn by gnuplot from the series (NAME.gp makes NAME.png) when
/// the series it needs have rows: a capture cut short has no tag fix, or no advice yet.
struct Figure {
  const char* name;
  const char* title;               ///< as the report names it
  std::vector<const char*> needs;  ///< series that must have rows
  const char* without;             ///< what the capture lacks when they have none
  const char* script;
};

const std::vector<Figure>& figures() {
  static const std::vector<Figure> all = {
      {"chainage", "chainage", {"pose"}, "no FusedPose past the alignment", R"GNUPLOT(
set multiplot layout 2,1 title "Chainage, its 1-sigma and its protection level"
set ylabel "chainage, m"
plot "pose.tsv" using 1:2 with lines lw 2 title "fused", "truth.tsv" using 1:2 with lines dt 2 title "truth"
set xlabel "time, s"; set ylabel "m"; set logscale y
plot "pose.tsv" using 1:3 with lines lw 2 title "sigma", "pose.tsv" using 1:8 with lines title "protection level", "pose.tsv" using 1:(abs($7)) with lines title "|error against truth|"
unset multiplot
)GNUPLOT"},
      {"speed", "speed", {"pose"}, "no FusedPose past the alignment", R"GNUPLOT(
set title "Speed along the rail"; set xlabel "time, s"; set ylabel "m/s"
plot "pose.tsv" using 1:4 with lines lw 2 title "fused", "truth.tsv" using 1:3 with lines dt 2 title "truth", \
     "advisory.tsv" using 1:4 with steps title "advised"
)GNUPLOT"},
      {"fixes", "fixes", {"fixes"}, "no tag fix (RailFix accepted or rejected)", R"GNUPLOT(
set title "Tag fix innovations (navigation less fix) with 3-sigma"; set xlabel "time, s"; set ylabel "m"
plot "fixes.tsv" using 1:(3*$3) with lines lc "grey" title "+3 sigma", "" using 1:(-3*$3) with lines lc "grey" title "-3 sigma", \
     "" using 1:($4==0 ? $2 : 1/0) with points pt 7 ps 1.5 title "accepted", \
     "" using 1:($4==1 ? $2 : 1/0) with points pt 2 ps 2 lw 2 title "rejected"
)GNUPLOT"},
      {"compensation",
       "coning and sculling",
       {"compensation"},
       "no pair of IMU samples",
       R"GNUPLOT(
set title "Coning and sculling corrections (paper, two samples)"; set xlabel "time, s"
set logscale y; set ylabel "rad (coning), m/s (sculling)"
plot "compensation.tsv" using 1:2 with lines title "|coning|", "" using 1:3 with lines title "|sculling|"
)GNUPLOT"},
      {"advisory",
       "advisory phases",
       {"advisory"},
       "no advice for a target with a pose",
       R"GNUPLOT(
set title "Advisory phase against distance to go"; set xlabel "distance to go, m"
set ytics ("idle" 0, "cruise" 1, "approach" 2, "brake" 3, "creep" 4, "stop" 5, "held" 6, "overshoot" 7, "uncertain" 8, "no pose" 9)
set logscale x; set ylabel ""
plot "advisory.tsv" using (abs($2)+0.001):3 with points pt 7 ps 0.6 title "phase"
)GNUPLOT"},
      {"stop", "stop", {"advisory", "pose"}, "no advice for a target with a pose", R"GNUPLOT(
set title "The stop: 30 s either side of the advisor's last stop"
set xlabel "time, s"; set ylabel "distance to go, m"; set y2label "error, m"; set y2tics
set xrange [stop_s-30:stop_s+30]
plot "advisory.tsv" using 1:2 with lines lw 2 title "distance to go (advisor)", \
     "pose.tsv" using 1:7 axes x1y2 with lines title "fused less truth", \
     "pose.tsv" using 1:(2*$3) axes x1y2 with lines dt 2 title "2 sigma", \
     "pose.tsv" using 1:(-2*$3) axes x1y2 with lines dt 2 lc "grey" notitle
)GNUPLOT"},
  };
  return all;
}

/// When the advisor last went into STOP, HELD or OVERSHOOT for the last stop, s from the
/// start; the last pose's time without one.
double stopTime(const CraneSeries& s) {
  const auto seconds = [&](std::int64_t t_ns) { return static_cast<double>(t_ns - s.t0_ns) * kNs; };
  const double last_pose_s = s.poses.empty() ? 0.0 : seconds(s.poses.back().t_ns);
  if (s.stops.empty()) return last_pose_s;
  const StopOutcome outcome = outcomeOf(s, s.stops.back());
  return outcome.stopped_ns ? seconds(*outcome.stopped_ns) : last_pose_s;
}

/// A figure drawn, or why not.
struct Drawn {
  const Figure* figure;
  std::optional<std::string> not_drawn;
};

/// One figure, when its series have rows; a figure not drawn leaves no image (none of an
/// earlier report, none half-drawn), and one gnuplot fails on counts as an error (the series
/// were there).
Drawn draw(const std::filesystem::path& dir, const Figure& figure, const SeriesRows& rows,
           double stop_s, bool& failed) {
  const std::string name = figure.name;
  std::error_code ignored;
  std::filesystem::remove(dir / (name + ".png"), ignored);
  for (const char* series : figure.needs) {
    const auto found = rows.find(series);
    if (found == rows.end() || found->second == 0) return {&figure, std::string(figure.without)};
  }
  {
    std::ofstream script(dir / (name + ".gp"));
    script << kPlotSetup << "stop_s = " << stop_s << "\nset output \"" << name << ".png\"\n"
           << figure.script;
  }
  const std::string command =
      "cd '" + dir.string() + "' && gnuplot " + name + ".gp > " + name + ".log 2>&1";
  if (std::system(command.c_str()) == 0) return {&figure, std::nullopt};
  std::filesystem::remove(dir / (name + ".png"), ignored);
  failed = true;
  std::fprintf(stderr, "monorail report: gnuplot failed on %s (see %s)\n",
               (dir / (name + ".gp")).c_str(), (dir / (name + ".log")).c_str());
  return {&figure, "gnuplot failed (" + name + ".log)"};
}

std::vector<Drawn> plot(const std::filesystem::path& dir, const CraneSeries& series,
                        const SeriesRows& rows, bool& failed) {
  std::vector<Drawn> drawn;
  for (const Figure& figure : figures()) {
    drawn.push_back(draw(dir, figure, rows, stopTime(series), failed));
  }
  return drawn;
}

const char* phaseName(int phase) {
  static const char* names[] = {"idle", "cruise", "approach",  "brake",     "creep",
                                "stop", "held",   "overshoot", "uncertain", "no pose"};
  return phase >= 0 && phase < 10 ? names[phase] : "?";
}

/// A number of the stops' table, or "-" where there is none.
std::string cell(const char* format, double value) {
  if (!std::isfinite(value)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

/// The stop's row of the table: how it went, as outcomeOf tells.
std::string stopRow(const CraneSeries& s, const Stop& stop) {
  const auto seconds = [&](std::int64_t t_ns) { return static_cast<double>(t_ns - s.t0_ns) * kNs; };
  const StopOutcome outcome = outcomeOf(s, stop);
  std::string phase = outcome.last ? phaseName(outcome.last->phase) : "-";
  if (outcome.without_poses) phase = outcome.last ? phase + ", then no pose" : "no pose";
  const auto time = [&](const std::optional<std::int64_t>& t_ns, const char* otherwise) {
    return t_ns ? cell("%.2f", seconds(*t_ns)) : std::string(otherwise);
  };
  return "| " + std::string(stop.target.target_id) + " | " + cell("%.3f", stop.target.chainage_m) +
         " | " + time(outcome.stopped_ns, "never") + " | " + time(outcome.held_ns, "never") +
         " | " + phase + " | " +
         cell("%.3f", outcome.last ? outcome.last->distance_to_go_m : std::nan("")) + " | " +
         cell("%+.3f", outcome.truth_less_target_m) + " |\n";
}

/// What the fusion made of the odometer, pose by pose, and how many poses the brakes held.
std::string drivePoses(const std::vector<monorail_FusedPose>& poses) {
  std::map<int, std::size_t> by_status;
  std::size_t braked = 0;
  for (const auto& p : poses) {
    if (p.status == monorail_POSE_ALIGNING) continue;
    ++by_status[p.odometer];
    braked += p.brake_applied ? 1 : 0;
  }
  std::string line = "Poses by the odometer's status:";
  for (const auto& [status, count] : by_status) {
    line += std::string(" ") +
            navigation::toString(static_cast<navigation::OdometerStatus>(status)) + " " +
            std::to_string(count) + ";";
  }
  return line + " with the brakes applied " + std::to_string(braked) + ".";
}

/// The figures as the report shows them: chainage and stop inline, the others linked, and
/// each one not drawn with the reason.
void figureLinks(std::ostream& md, const std::string& crane, const std::vector<Drawn>& drawn,
                 bool inline_ones) {
  const auto shown_inline = [](const Figure& f) {
    return std::string(f.name) == "chainage" || std::string(f.name) == "stop";
  };
  const char* separator = "Plots: ";
  for (const Drawn& d : drawn) {
    if (d.not_drawn || shown_inline(*d.figure) != inline_ones) continue;
    if (inline_ones) {
      md << "![" << d.figure->title << "](" << crane << "/" << d.figure->name << ".png)\n";
    } else {
      md << separator << "[" << d.figure->title << "](" << crane << "/" << d.figure->name
         << ".png)";
      separator = ", ";
    }
  }
  if (!inline_ones && std::string(separator) == ", ") md << ".\n";
  for (const Drawn& d : drawn) {
    if (d.not_drawn && shown_inline(*d.figure) == inline_ones)
      md << "- Not drawn, " << d.figure->title << ": " << *d.not_drawn << ".\n";
  }
  md << "\n";
}

void summarise(std::ostream& md, const std::string& crane, const CraneSeries& s,
               const std::vector<Drawn>& drawn) {
  const auto seconds = [&](std::int64_t t_ns) { return static_cast<double>(t_ns - s.t0_ns) * kNs; };
  md << "## " << crane << "\n\n";
  figureLinks(md, crane, drawn, true);
  md << "Messages:";
  for (const auto& [topic, n] : s.messages) md << " " << topic << " " << n << ";";
  md << "\n\n### Stops\n\nEach target as set, with the advice given for it with poses: when the "
        "crane last stopped (stop, held or overshoot), when it was first held, the last phase and "
        "distance to go, and where the crane truly was then.\n\n"
        "| target | chainage, m | stopped at, s | held at, s | phase at the end | distance to go, "
        "m "
        "| truth less target, m |\n|---|---:|---:|---:|---|---:|---:|\n";
  for (const Stop& stop : s.stops) md << stopRow(s, stop);
  std::vector<double> errors;
  for (const auto& p : s.poses) {
    if (p.status == monorail_POSE_ALIGNING) continue;
    const double e = p.chainage_m - truthAt(s, p.t_ns);
    if (std::isfinite(e)) errors.push_back(std::abs(e));
  }
  std::sort(errors.begin(), errors.end());
  md << "\n### Errors against the simulator's truth\n\n";
  if (errors.empty()) {
    md << "No truth in the capture (CraneTruth comes from monorail-sim only).\n";
  } else {
    char line[200];
    std::snprintf(line, sizeof line,
                  "Chainage error over %zu poses: median %.3f m, p95 %.3f m, max %.3f m.\n",
                  errors.size(), errors[errors.size() / 2], errors[errors.size() * 95 / 100],
                  errors.back());
    md << line;
  }
  std::map<int, int> fix_kinds;
  for (const auto& f : s.fixes) ++fix_kinds[f.kind];
  md << "\n### Tag fixes\n\naccepted " << fix_kinds[monorail_FIX_ACCEPTED] << ", rejected "
     << fix_kinds[monorail_FIX_REJECTED] << ", missed tags " << fix_kinds[monorail_FIX_MISSED_TAG]
     << ", unknown tags " << fix_kinds[monorail_FIX_UNKNOWN_TAG] << "\n";
  md << "\n### Crane control's drive\n\n" << drivePoses(s.poses) << "\n";
  // Gaps: IMU samples more than one and a half periods apart, poses more than a second.
  std::vector<std::int64_t> times = s.imu_times_ns;
  std::vector<std::int64_t> steps;
  for (std::size_t i = 1; i < times.size(); ++i) steps.push_back(times[i] - times[i - 1]);
  std::vector<std::int64_t> sorted = steps;
  std::sort(sorted.begin(), sorted.end());
  const std::int64_t period = sorted.empty() ? 0 : sorted[sorted.size() / 2];
  md << "\n### Gaps\n\n";
  std::size_t imu_gaps = 0;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (period > 0 && steps[i] * 2 > period * 3) {
      if (++imu_gaps <= 10) {
        md << "- IMU: " << static_cast<double>(steps[i]) * kNs
           << " s without samples at t = " << seconds(times[i]) << " s\n";
      }
    }
  }
  md << "IMU: " << imu_gaps << " gaps in the samples, " << s.imu_batch_gaps
     << " ImuBatch sequence numbers missing (of " << s.imu_batches << " batches).\n";
  std::size_t pose_gaps = 0;
  for (std::size_t i = 1; i < s.poses.size(); ++i) {
    if (s.poses[i].t_ns - s.poses[i - 1].t_ns > 1'000'000'000) {
      if (++pose_gaps <= 10) {
        md << "- FusedPose: " << static_cast<double>(s.poses[i].t_ns - s.poses[i - 1].t_ns) * kNs
           << " s without poses at t = " << seconds(s.poses[i - 1].t_ns) << " s\n";
      }
    }
  }
  md << "FusedPose: " << pose_gaps << " gaps of more than 1 s.\n";
  md << "\n### Rejected samples (each service's last status)\n\n| service | in | out | rejected | "
        "lost | deadlines missed | last error |\n|---|---:|---:|---:|---:|---:|---|\n";
  for (const auto& [service, st] : s.last_status) {
    md << "| " << service << " | " << st.samples_in << " | " << st.samples_out << " | "
       << st.samples_rejected << " | " << st.samples_lost << " | " << st.deadlines_missed << " | "
       << st.last_error << " |\n";
  }
  md << "\n";
  figureLinks(md, crane, drawn, false);
}

}  // namespace

int runReport(const ReportOptions& options) {
  auto capture = mcap::readAll(options.capture_path);
  if (!capture) {
    std::fprintf(stderr, "monorail report: %s\n", capture.error().message.c_str());
    return kExitBadInput;
  }
  std::uint64_t undecodable = 0;
  const auto cranes = collect(capture.value(), options.crane_id, undecodable);
  if (cranes.empty()) {
    std::fprintf(stderr, "monorail report: %s: no crane's samples%s\n",
                 options.capture_path.c_str(),
                 options.crane_id.empty() ? "" : (" of '" + options.crane_id + "'").c_str());
    return kExitBadInput;
  }
  const std::filesystem::path out(options.out_dir);
  std::error_code error;
  std::filesystem::create_directories(out, error);
  std::ofstream md(out / "report.md");
  if (!md) {
    std::fprintf(stderr, "monorail report: cannot write %s\n", (out / "report.md").c_str());
    return kExitBadInput;
  }
  md << "# Capture report: " << options.capture_path << "\n\n";
  const auto& summary = capture.value().summary;
  md << capture.value().messages.size() << " messages in " << summary.chunks << " chunks; "
     << summary.chunks_skipped << " damaged chunks left out; " << undecodable
     << " messages not decodable; "
     << (summary.complete ? "the file is complete" : "the file is NOT complete") << ".\n\n";
  for (const auto& p : summary.problems) md << "- offset " << p.offset << ": " << p.what << "\n";
  if (!capture.value().attachments.empty()) {
    md << "Files it carries:";
    for (const auto& a : capture.value().attachments)
      md << " `" << a.name << "` (" << a.data.size() << " bytes);";
    md << "\n\n";
  }
  int status = kExitOk;
  for (const auto& [crane, series] : cranes) {
    const std::filesystem::path dir = out / crane;
    std::filesystem::create_directories(dir, error);
    const SeriesRows rows = writeSeries(dir, series);
    bool failed = false;
    const std::vector<Drawn> drawn = plot(dir, series, rows, failed);
    if (failed) status = kExitBadInput;
    summarise(md, crane, series, drawn);
  }
  std::printf("report of %zu crane(s) in %s\n", cranes.size(), (out / "report.md").c_str());
  return status;
}

}  // namespace monorail::tool
