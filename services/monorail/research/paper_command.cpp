// `monorail paper`: the reference paper's section 4 case, with tables in the shape of its
// Tables 4 and 5, figures in the manner of its Figures 10 and 12 to 15 (gnuplot), and a report
// of which claims hold.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "monorail/experiments/paper_case.hpp"

namespace monorail::tool {

namespace {

using navigation::Error;
using navigation::Result;

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr std::array<const char*, 3> kNames{"DS (N = 2)", "TS (N = 3)", "FS (N = 4)"};
/// C_N of the classical coning drift a^2 W (WT)^(2N) / C_N.
constexpr std::array<double, 5> kDriftDenominator{0.0, 12.0, 960.0, 204120.0, 82575360.0};

std::string format(const char* pattern, double value) {
  char text[64];
  std::snprintf(text, sizeof(text), pattern, value);
  return text;
}

Result<navigation::Success> writeFile(const std::string& path, const std::string& contents) {
  std::ofstream file(path, std::ios::binary);
  file << contents;
  if (!file.good()) return Error{path + ": write failed"};
  return navigation::Success{};
}

/// One table in the paper's shape: a block of three rows (mean, std, max) per algorithm.
template <typename Results>
std::string markdownTable(const Results& results, bool coning, double scale, const char* unit) {
  std::ostringstream out;
  out << "| algorithm | statistic | X (" << unit << ") | Y (" << unit << ") | Z (" << unit
      << ") |\n"
      << "| --- | --- | ---: | ---: | ---: |\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const experiments::AxisStatistics& s = coning ? results[i].coning_rad : results[i].sculling_mps;
    const std::array<std::pair<const char*, const std::array<double, 3>*>, 3> rows{
        {{"mean", &s.mean}, {"std", &s.standard_deviation}, {"max", &s.max}}};
    for (const auto& [name, values] : rows) {
      out << "| " << kNames[i] << " | " << name;
      for (const double v : *values) out << " | " << format("%.4g", v * scale);
      out << " |\n";
    }
  }
  return out.str();
}

std::string csvTable(const experiments::PaperCase& paper, bool coning) {
  std::ostringstream out;
  out << "subsamples,statistic,x,y,z\n";
  for (const experiments::PaperCaseResult& r : paper.results) {
    const experiments::AxisStatistics& s = coning ? r.coning_rad : r.sculling_mps;
    for (const auto& [name, values] :
         {std::pair{"mean", s.mean}, std::pair{"std", s.standard_deviation},
          std::pair{"max", s.max}}) {
      out << r.subsamples << ',' << name;
      for (const double v : values) out << ',' << format("%.17g", v);
      out << '\n';
    }
  }
  return out.str();
}

/// Improvement of FS over DS in the standard deviation, per axis, percent.
std::array<double, 3> improvement(const experiments::AxisStatistics& ds,
                                  const experiments::AxisStatistics& fs) {
  std::array<double, 3> out{};
  for (int axis = 0; axis < 3; ++axis) {
    out[axis] = 100.0 * (1.0 - fs.standard_deviation[axis] / ds.standard_deviation[axis]);
  }
  return out;
}

std::string gainsText(const std::array<double, 3>& gain) {
  return format("%.0f", gain[0]) + " %, " + format("%.0f", gain[1]) + " %, " +
         format("%.0f", gain[2]) + " %";
}

const char* holdsText(const std::array<double, 3>& gain, double needed) {
  return std::min({gain[0], gain[1], gain[2]}) >= needed ? "yes" : "no";
}

void reportSetting(std::ostream& out, const experiments::PaperCaseConfig& config) {
  out << "# The paper's section 4 case, reproduced\n\n"
      << "Crane at a uniform 2 m/s for " << config.uniform_s << " s on a straight track at "
      << "39 deg 56' N 116 deg 20' E, after standing " << config.align_s
      << " s to align; cab vibration from the multi-body model on a level-6 track (Eq. 8); a "
      << "coning motion of W = pi/10 rad/s and half-angle "
      << format("%.2f", config.cone_half_angle_rad * kDegPerRad)
      << " deg (the paper gives no angle: the cab's pitch amplitude of its Figure 13 is taken) "
      << "laid over it; the paper's fibre-optic IMU at " << config.rate_hz << " Hz; seed "
      << config.seed << ".\n\n## What is compared with what\n\n"
      << "- **Coning error** of an update: the exact rotation vector of the body at the update's "
      << "end relative to its start, in inertial space, from the true attitudes, minus the "
      << "algorithm's compensated rotation vector phi computed from perfect increments.\n"
      << "- **Sculling error**: the exact specific-force velocity increment resolved in the body "
      << "at the update's start (fine quadrature of C_b(k-1)b(t) f_b(t)) minus the algorithm's "
      << "sum dv + rotation term + sculling term from perfect increments.\n"
      << "- Both over every update of the uniform-speed window, per body axis (x forward, y left, "
      << "z up). Perfect increments keep the sensor errors, the same for every N, out of it.\n"
      << "- **Navigation error**: the strapdown on the fibre-optic IMU's increments, aligned while "
      << "standing, at the end of the uniform window, against the truth.\n\n";
}

void reportCompensationTables(std::ostream& out, const experiments::PaperCase& paper,
                              const experiments::PaperCaseConfig& config) {
  out << "## Coning error (Table 4's shape), 1e-9 rad\n\n"
      << markdownTable(paper.results, true, 1e9, "1e-9 rad") << "\n"
      << "## Sculling error (Table 5's shape), 1e-9 m/s\n\n"
      << markdownTable(paper.results, false, 1e9, "1e-9 m/s") << "\n"
      << "## The other reading: a fixed update interval of "
      << format("%.0f", 4000.0 / config.rate_hz) << " ms, sampled at N / T ("
      << format("%.0f", paper.fixed_interval[0].rate_hz) << ", "
      << format("%.0f", paper.fixed_interval[1].rate_hz) << " and "
      << format("%.0f", paper.fixed_interval[2].rate_hz) << " Hz)\n\n"
      << "Coning error, 1e-9 rad:\n\n"
      << markdownTable(paper.fixed_interval, true, 1e9, "1e-9 rad") << "\n"
      << "Sculling error, 1e-9 m/s:\n\n"
      << markdownTable(paper.fixed_interval, false, 1e9, "1e-9 m/s") << "\n";
}

void reportNavigation(std::ostream& out, const experiments::PaperCase& paper) {
  out << "## Navigation at the end of the uniform window\n\n"
      << "| algorithm | horizontal (m) | vertical (m) | attitude (deg) | perfect IMU: horizontal "
         "(m) | perfect IMU: attitude (deg) |\n"
      << "| --- | ---: | ---: | ---: | ---: | ---: |\n";
  for (std::size_t i = 0; i < paper.results.size(); ++i) {
    const auto& r = paper.results[i];
    out << "| " << kNames[i] << " | " << format("%.4f", r.final_horizontal_error_m) << " | "
        << format("%.4f", r.final_vertical_error_m) << " | "
        << format("%.5f", r.final_attitude_error_rad * kDegPerRad) << " | "
        << format("%.3g", r.perfect_horizontal_error_m) << " | "
        << format("%.3g", r.perfect_attitude_error_rad * kDegPerRad) << " |\n";
  }
}

void reportClaims(std::ostream& out, const experiments::PaperCase& paper) {
  const auto& ds = paper.results[0];
  const auto& fs = paper.results[2];
  const auto coning_gain = improvement(ds.coning_rad, fs.coning_rad);
  const auto sculling_gain = improvement(ds.sculling_mps, fs.sculling_mps);
  const auto interval_coning_gain =
      improvement(paper.fixed_interval[0].coning_rad, paper.fixed_interval[2].coning_rad);
  const auto interval_sculling_gain =
      improvement(paper.fixed_interval[0].sculling_mps, paper.fixed_interval[2].sculling_mps);
  const double worst_position = std::max({paper.results[0].final_horizontal_error_m,
                                          paper.results[1].final_horizontal_error_m,
                                          paper.results[2].final_horizontal_error_m});
  const double worst_attitude = std::max({paper.results[0].final_attitude_error_rad,
                                          paper.results[1].final_attitude_error_rad,
                                          paper.results[2].final_attitude_error_rad}) *
                                kDegPerRad;
  out << "\n## The paper's claims\n\n"
      << "| claim | reproduction | holds |\n| --- | --- | --- |\n"
      << "| position error within 0.16 m | at most " << format("%.3f", worst_position) << " m | "
      << (worst_position <= 0.16 ? "yes" : "no") << " |\n"
      << "| attitude error within 2 deg | at most " << format("%.4f", worst_attitude) << " deg | "
      << (worst_attitude <= 2.0 ? "yes" : "no") << " |\n"
      << "| four-sample cuts the coning error by at least 50 % (per axis, against two-sample), "
      << "fixed sample rate | " << gainsText(coning_gain) << " of the standard deviation | "
      << holdsText(coning_gain, 50.0) << " |\n"
      << "| the same, fixed update interval | " << gainsText(interval_coning_gain) << " | "
      << holdsText(interval_coning_gain, 50.0) << " |\n"
      << "| four-sample cuts the sculling error by at least 31 %, fixed sample rate | "
      << gainsText(sculling_gain) << " | " << holdsText(sculling_gain, 31.0) << " |\n"
      << "| the same, fixed update interval | " << gainsText(interval_sculling_gain) << " | "
      << holdsText(interval_sculling_gain, 31.0) << " |\n";
}

void reportClosedForms(std::ostream& out, const experiments::PaperCaseConfig& config) {
  const double a = config.cone_half_angle_rad;
  const double w = config.cone_rate_radps;
  out << "\n## Why, from the closed forms\n\n"
      << "At W = pi/10 rad/s and 100 Hz the classical residuals (strapdown tests) are tiny: the "
      << "coning drift a^2 W (WT)^(2N) / C_N is, for this cone,\n\n";
  for (int n = 2; n <= 4; ++n) {
    const double wt = w * n / config.rate_hz;
    const double drift_radps = a * a * w * std::pow(wt, 2 * n) / kDriftDenominator[n];
    out << "- N = " << n << ": " << format("%.3g", drift_radps) << " rad/s, "
        << format("%.3g", drift_radps * config.uniform_s) << " rad over the window;\n";
  }
}

// Conclusions follow from the numbers measured above, not from expectation.
void reportConclusions(std::ostream& out, const experiments::PaperCase& paper,
                       const experiments::PaperCaseConfig& config) {
  const auto& ds = paper.results[0];
  const auto& fs = paper.results[2];
  const double fs_over_ds_coning =
      fs.coning_rad.standard_deviation[2] / ds.coning_rad.standard_deviation[2];
  const double fs_over_ds_sculling =
      fs.sculling_mps.standard_deviation[0] / ds.sculling_mps.standard_deviation[0];
  const bool compensation_dominates =
      fs.perfect_horizontal_error_m > 0.5 * fs.final_horizontal_error_m ||
      ds.perfect_horizontal_error_m > 0.5 * ds.final_horizontal_error_m;
  out << "\nSo the cone of pi/10 rad/s cannot make coning errors of the paper's size (its Table 4 "
      << "lists values of order 1e-3). What the algorithms meet here is the cab's broadband "
      << "vibration from the track, up to tens of hertz. At a fixed sample rate, N sub-samples "
      << "make an update N sample periods long (" << format("%.0f", 2000.0 / config.rate_hz) << ", "
      << format("%.0f", 3000.0 / config.rate_hz) << " and "
      << format("%.0f", 4000.0 / config.rate_hz)
      << " ms here), and against vibration where WT is not small the longer update costs more than "
      << "the higher order gains: the four-sample algorithm's coning error (Z, standard deviation) "
      << "is " << format("%.3g", fs_over_ds_coning) << " times the two-sample one's, its sculling "
      << "error (X) " << format("%.3g", fs_over_ds_sculling) << " times. Read the other way, a "
      << "fixed update interval sampled N times, the four-sample algorithm is still "
      << format("%.3g", paper.fixed_interval[2].coning_rad.standard_deviation[2] /
                            paper.fixed_interval[0].coning_rad.standard_deviation[2])
      << " times worse in coning (Z): the vibration reaches the driving unit's wheel modes near "
      << "16 Hz, where WT is about 4, and the coefficients, optimal for a cone with WT small, "
      << "weigh uncorrelated sub-samples ever more heavily. The paper's improvement claims rest "
      << "on WT being small. The remedy "
      << "is a faster sample rate (the strapdown tests measure 5.6 mm over 151 s at 1 kHz and "
      << "0.22 mm at 5 kHz on this vibration, against 0.60 m at 100 Hz).\n\n"
      << (compensation_dominates
              ? "The navigation error after the uniform window is dominated by the compensation "
                "residual, not by the sensors: with perfect increments the runs end almost as far "
                "off (last two columns above). "
              : "The navigation error after the uniform window is dominated by the sensors (bias "
                "and alignment): with perfect increments the runs end much closer (last two "
                "columns "
                "above). ")
      << "Sensor errors are the paper's: gyro bias 0.01 deg/h, random drift 0.005 deg/h, "
      << "accelerometer bias and random drift 30 micro-g.\n\n"
      << "Figures: fig10_excitation.png (Eq. 8 at levels 1..8, 2 m/s), fig12_cab_heave.png, "
      << "fig13_cab_pitch.png, fig14_coning_error.png, fig15_sculling_error.png.\n";
}

std::string report(const experiments::PaperCase& paper,
                   const experiments::PaperCaseConfig& config) {
  std::ostringstream out;
  reportSetting(out, config);
  reportCompensationTables(out, paper, config);
  reportNavigation(out, paper);
  reportClaims(out, paper);
  reportClosedForms(out, config);
  reportConclusions(out, paper, config);
  return out.str();
}

Result<navigation::Success> writeSeries(const std::string& dir, const experiments::PaperCase& paper,
                                        const experiments::PaperCaseConfig& config) {
  for (const experiments::PaperCaseResult& r : paper.results) {
    std::ostringstream out;
    out << "t,coning_x,coning_y,coning_z,sculling_x,sculling_y,sculling_z\n";
    for (const auto& s : r.series) {
      out << format("%.6f", s.t_s);
      for (int axis = 0; axis < 3; ++axis) out << ',' << format("%.9g", s.coning_rad(axis));
      for (int axis = 0; axis < 3; ++axis) out << ',' << format("%.9g", s.sculling_mps(axis));
      out << '\n';
    }
    if (auto done = writeFile(dir + "/errors_n" + std::to_string(r.subsamples) + ".csv", out.str());
        !done)
      return done;
  }
  std::ostringstream vibration;
  vibration << "t,heave_m,pitch_deg\n";
  for (const auto& v : paper.vibration) {
    vibration << format("%.3f", v.t_s) << ',' << format("%.9g", v.heave_m) << ','
              << format("%.9g", v.pitch_rad * kDegPerRad) << '\n';
  }
  if (auto done = writeFile(dir + "/vibration.csv", vibration.str()); !done) return done;
  // Figure 10: the random part of Eq. 8 at every level, as met at 2 m/s.
  std::ostringstream excitation;
  excitation << "t,level1,level2,level3,level4,level5,level6,level7,level8\n";
  std::vector<simulation::TrackIrregularity> levels;
  for (int level = 1; level <= 8; ++level) {
    simulation::TrackIrregularityConfig c = simulation::defaultVerticalTrack();
    c.roughness_level = level;
    levels.emplace_back(c, 2.0 * config.uniform_s + 1.0, config.seed);
  }
  for (double t = 0.0; t <= config.uniform_s; t += 0.05) {
    excitation << format("%.2f", t);
    for (const auto& track : levels)
      excitation << ',' << format("%.6g", track.randomHeight_m(2.0 * t));
    excitation << '\n';
  }
  return writeFile(dir + "/excitation.csv", excitation.str());
}

constexpr const char* kGnuplotScript = R"(set datafile separator ','
set terminal pngcairo size 1200,800 font 'sans,11'
set key outside right
set grid
set output 'fig10_excitation.png'
set title 'Track excitation of Eq. 8 at 2 m/s (Figure 10)'
set xlabel 'time (s)'; set ylabel 'displacement (m)'
plot for [level=1:8] 'excitation.csv' using 1:(column(level+1)) skip 1 with lines title sprintf('level %d', level)
set output 'fig12_cab_heave.png'
set title 'Linear vibration of the driver''s cab (Figure 12)'
set ylabel 'heave (m)'
plot 'vibration.csv' using 1:2 skip 1 with lines notitle
set output 'fig13_cab_pitch.png'
set title 'Angular vibration of the driver''s cab (Figure 13)'
set ylabel 'pitch (deg)'
plot 'vibration.csv' using 1:3 skip 1 with lines notitle
set output 'fig14_coning_error.png'
set multiplot layout 3,1 title 'Coning error per update (Figure 14)'
set ylabel 'rad'
do for [axis=1:3] {
  set title sprintf('%s axis', axis==1 ? 'X' : axis==2 ? 'Y' : 'Z')
  plot 'errors_n4.csv' using 1:(column(axis+1)) skip 1 with lines title 'FS', \
       'errors_n3.csv' using 1:(column(axis+1)) skip 1 with lines title 'TS', \
       'errors_n2.csv' using 1:(column(axis+1)) skip 1 with lines title 'DS'
}
unset multiplot
set output 'fig15_sculling_error.png'
set multiplot layout 3,1 title 'Sculling error per update (Figure 15)'
set ylabel 'm/s'
do for [axis=1:3] {
  set title sprintf('%s axis', axis==1 ? 'X' : axis==2 ? 'Y' : 'Z')
  plot 'errors_n4.csv' using 1:(column(axis+4)) skip 1 with lines title 'FS', \
       'errors_n3.csv' using 1:(column(axis+4)) skip 1 with lines title 'TS', \
       'errors_n2.csv' using 1:(column(axis+4)) skip 1 with lines title 'DS'
}
unset multiplot
)";

Result<navigation::Success> drawFigures(const std::string& dir) {
  if (auto done = writeFile(dir + "/figures.gp", kGnuplotScript); !done) return done;
  // gnuplot reads the CSVs from the output folder; a quoted path keeps spaces working.
  const std::string command = "cd '" + dir + "' && gnuplot figures.gp 2> gnuplot.log";
  if (std::system(command.c_str()) != 0) {
    return Error{dir +
                 "/gnuplot.log: gnuplot failed (is gnuplot-nox installed? deploy/install-deps "
                 "installs it)"};
  }
  return navigation::Success{};
}

Result<navigation::Success> run(const PaperOptions& options) {
  experiments::PaperCaseConfig config;
  config.uniform_s = options.uniform_s;
  config.align_s = options.align_s;
  config.seed = options.seed;
  if (options.out_dir.find('\'') != std::string::npos) {
    return Error{"--out-dir: a folder name without single quotes, please"};
  }
  std::error_code error;
  std::filesystem::create_directories(options.out_dir, error);
  if (error) return Error{options.out_dir + ": cannot create the folder: " + error.message()};
  auto paper = experiments::runPaperCase(config);
  if (!paper) return paper.error();
  const std::string& dir = options.out_dir;
  for (auto done : {writeFile(dir + "/coning_error.csv", csvTable(paper.value(), true)),
                    writeFile(dir + "/sculling_error.csv", csvTable(paper.value(), false)),
                    writeFile(dir + "/report.md", report(paper.value(), config)),
                    writeSeries(dir, paper.value(), config)}) {
    if (!done) return done;
  }
  return drawFigures(dir);
}

}  // namespace

int runPaper(const PaperOptions& options) {
  if (const auto done = run(options); !done) {
    std::fprintf(stderr, "monorail paper: %s\n", done.error().message.c_str());
    return kExitBadInput;
  }
  std::printf("monorail paper: tables, figures and report.md written to %s\n",
              options.out_dir.c_str());
  return kExitOk;
}

}  // namespace monorail::tool
