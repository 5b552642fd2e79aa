#pragma once
// How `stancesweep query` prints a table. Every format names the columns
// exactly as the store does. CSV and JSON print numbers in the shortest form
// that reads back to the same double, the table format to 6 significant
// digits; NaN is "nan" in table and CSV, null in JSON;
// bool columns are true/false. Integer id columns (task_id) are text in JSON
// ("4242606186048501907") and quoted in CSV, so no reader rounds them.
#include <string>
#include <string_view>

#include "results/table.h"

namespace stancesweep::results::query {

enum class Format { Table, Csv, Json };

inline constexpr std::string_view kFormatNames[] = {"table", "csv", "json"};
Format parse_format(std::string_view name);  // std::invalid_argument if not in kFormatNames

// table: aligned columns for a terminal; csv: RFC 4180 quoting, a header row,
// "\n" line ends;
// json: an array with one object per row, keys in column order.
std::string render(const Table& table, Format format);

}  // namespace stancesweep::results::query
