#pragma once
// A hand: N >= 3 fingers of the closed-form type (finger.hpp), read from JSON.
// File format: docs/kinematics.md; the default hand is data/hands/default.json.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "strata/kinematics/finger.hpp"

namespace strata {

struct Hand {
  std::string name;             ///< "name" in the file
  std::string source;           ///< file it was read from ("" if parsed from text)
  std::vector<Finger> fingers;  ///< in file order; finger i (C++) is finger i+1 in files/CLI

  /// Number of fingers.
  int size() const { return static_cast<int>(fingers.size()); }
};

/// Reads a hand from a JSON file. Throws strata::Error naming the file, the JSON path
/// ("fingers[2].links") and what was expected.
Hand load_hand(const std::string& path);

/// Parses a hand from JSON text; source names it in messages (e.g. a file name).
Hand parse_hand(const std::string& json_text, const std::string& source = "<string>");

/// Path of data/hands/default.json: $STRATA_DATA_DIR/hands/default.json if set, else the
/// installed copy, else the source tree's. Throws strata::Error if none exists.
std::string default_hand_path();

/// load_hand(default_hand_path()).
Hand default_hand();

/// Fingertip positions (palm frame) at each finger's home configuration.
std::vector<Eigen::Vector3d> home_fingertips(const Hand& hand);

/// Throws strata::Error unless the hand has >= 3 valid fingers (validate_finger on each).
void validate_hand(const Hand& hand);

}  // namespace strata
