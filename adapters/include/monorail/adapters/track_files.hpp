#pragma once
// The surveyed track files: track.csv (chainage_m,lat_deg,lon_deg,h_m) and tags.csv
// (epc,chainage_m[,sigma_m]). Errors name the file and line: a bad number, a bad EPC, or what
// the track map's checks found about that record.
#include <string>
#include <vector>

#include "monorail/navigation/result.hpp"
#include "monorail/navigation/track_map.hpp"

namespace monorail::adapters {

inline constexpr const char* kTrackCsvHeader = "chainage_m,lat_deg,lon_deg,h_m";
inline constexpr const char* kTagsCsvHeader = "epc,chainage_m";
inline constexpr const char* kTagsWithSigmaCsvHeader = "epc,chainage_m,sigma_m";

/// Loads both files; tags without a sigma column get `default_sigma_m`.
navigation::Result<navigation::TrackMap> loadTrackMap(const std::string& track_path,
                                                      const std::string& tags_path,
                                                      double default_sigma_m = 0.01);

/// Writes both files, the tags with their sigma, so that loading them gives the same map.
navigation::Result<navigation::Success> writeTrackMap(
    const std::string& track_path, const std::string& tags_path,
    const std::vector<navigation::TrackVertex>& vertices,
    const std::vector<navigation::SurveyedTag>& tags);

}  // namespace monorail::adapters
