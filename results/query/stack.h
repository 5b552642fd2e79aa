#pragma once
// One table from the same-named table of several stores, for `query` and
// `report` over several stores at once (the same study split in several, or
// two studies side by side).
#include <string>
#include <utility>
#include <vector>

#include "results/table.h"

namespace stancesweep::results::query {

// The name of the column telling which store a stacked row came from.
inline constexpr const char* kStoreColumn = "store";

// The rows of every table in order, after a first column `store` holding the
// label paired with each table. Columns are the union of the tables' columns in
// the order they first appear; a store without a column (a store of an older
// format, or a study without that axis) gives NaN, 0 or "" there, as a new
// column of a table does. InputError (key "--table") when two stores hold a
// same-named column of different kinds, or a table already has a `store` column.
Table stack_tables(const std::vector<std::pair<std::string, Table>>& labelled);

}  // namespace stancesweep::results::query
