// What a writer puts right when it opens a store (see store_impl.h).
#include "results/store_impl.h"

namespace stancesweep::results {

namespace {

std::vector<std::size_t> committed_without_count(const Table& table) {
  std::vector<std::size_t> rows;
  const auto& statuses = table.strings("status");
  const auto& counts = table.ints("commit_count");
  for (std::size_t row = 0; row < statuses.size(); ++row)
    if (statuses[row] != layout::kPending && counts[row] == 0) rows.push_back(row);
  return rows;
}

void write_counts(StoreFile& file, Table& table, const std::vector<std::size_t>& rows) {
  Table counts("counts");
  auto& values = counts.add_column("commit_count", ColumnKind::Int64, rows.size());
  std::get<std::vector<std::int64_t>>(values.values).assign(rows.size(), 1);
  file.write_rows(table.name(), rows, counts);
  table.assign_rows(rows, counts);
}

}  // namespace

void repair(StoreFile& file, StoreContents& c) {
  Repairs r = find_repairs(c);
  if (r.empty()) return;
  write_counts(file, c.levels, r.level_counts);
  write_counts(file, c.tasks, r.task_counts);
  write_overall_rows(file, c, r.overall_rows);
  file.sync();
}

void write_overall_rows(StoreFile& file, const StoreContents& c, const std::vector<std::size_t>& rows) {
  Table values = c.overall.select(rows, layout::column_names(layout::overall(), layout::ColumnRole::Derived));
  file.write_rows(std::string(layout::overall().name), rows, values);
}

Repairs find_repairs(StoreContents& c) {
  Repairs r;
  r.level_counts = committed_without_count(c.levels);
  r.task_counts = committed_without_count(c.tasks);
  r.overall_rows = refresh_overall(c, all_rows(c.configs.rows()));
  return r;
}

}  // namespace stancesweep::results
