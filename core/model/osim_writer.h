#pragma once
// Writes a Model as an OpenSim 4.0 document (Version="40000") holding exactly
// what StanceSweep reads: no visual parts, every property explicit, numbers with
// 17 significant digits so that reading the file back gives the same Model.
#include <string>

#include "core/model/model.h"

namespace stancesweep::model {

struct OsimWriteOptions {
  std::string header_comment;  // written as an XML comment before <OpenSimDocument>
};

std::string write_osim_text(const Model& model, const OsimWriteOptions& options = {});

}  // namespace stancesweep::model
