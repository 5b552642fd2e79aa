#pragma once
// OpenSim motion files: the Storage text format OpenSim writes for .mot and
// .sto files (a name line, version=1, nRows, nColumns, inDegrees, endheader,
// then a tab-separated label row whose first label is "time" and one row per
// instant), and the same table as CSV. The reader reads what the writer
// writes and OpenSim's own files of that format.
#include <string>
#include <vector>

namespace stancesweep::cli {

struct MotionTable {
  std::string name;                 // first header line
  bool in_degrees = false;          // rotational columns in degrees
  std::vector<std::string> labels;  // labels[0] == "time"
  std::vector<std::vector<double>> rows;  // each of labels.size() values
};

// Storage format; numbers with 17 significant digits so they read back exactly.
std::string motion_text(const MotionTable& table);
// A header row of the labels, then the rows; RFC 4180 (labels never need quoting).
std::string motion_csv(const MotionTable& table);

// InputError naming the file and line for anything but a well-formed Storage file.
MotionTable read_motion_file(const std::string& path);
MotionTable read_motion_text(const std::string& text, const std::string& source);

}  // namespace stancesweep::cli
