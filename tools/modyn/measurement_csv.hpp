#pragma once
// The measurement files of `modyn calibrate` (docs/cli.md): a header, one
// column per independent joint named as in `modyn info`'s joint_names (any
// order), then x, y, z (the frame's measured position in world, m) and
// optionally qx, qy, qz, qw (its measured orientation, a unit quaternion).
// Every error is an InputError "file:line:column: what".
#include <string>
#include <vector>

#include "modyn/calibration/kinematic_calibration.hpp"

namespace modyn::cli {

struct MeasurementFile {
  std::vector<PoseMeasurement> measurements;
  bool has_orientation = false;
  std::vector<int> lines;  // the file line of each measurement
};

// Reads `path` for `model` (q in model order). `text` is the file's content.
// With `configurations_only`, the joint columns are all that is required (a
// candidates file); x, y, z, if there, are read as well.
MeasurementFile parseMeasurementCsv(const Model& model, const std::string& text,
                                    const std::string& path, bool configurations_only = false);
MeasurementFile readMeasurementCsv(const Model& model, const std::string& path,
                                   bool configurations_only = false);

// Throws InputError at the file's last line when `rows` measurements give
// fewer equations than `parameters` (3 per row position only, else 6).
void requireEnoughRows(const MeasurementFile& file, const std::string& path, int parameters,
                       bool position_only);

// Writes measurements in that format (joints in model order, orientation if
// `with_orientation`; joint columns only if not `with_position`), numbers
// exact to the last bit.
void writeMeasurementCsv(const Model& model, const std::string& path,
                         const std::vector<PoseMeasurement>& measurements, bool with_orientation,
                         bool with_position = true);

// The independent one-coordinate joints (the CSV's joint columns), model order.
std::vector<std::string> measurementJointNames(const Model& model);

}  // namespace modyn::cli
