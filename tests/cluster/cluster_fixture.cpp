#include "tests/cluster/cluster_fixture.h"

#include <fmt/format.h>

#include "results/store.h"
#include "tests/runner/execute/execute_fixture.h"

namespace stancesweep::test {

std::string all_tables(const std::string& store_path) {
  results::Store store = results::Store::open(store_path, results::Store::Access::ReadOnly);
  std::string text;
  for (const std::string& table : results::Store::table_names()) text += table + "\n" + result_csv(store, table);
  return text;
}

std::string all_trajectories(const std::string& store_path) {
  results::Store store = results::Store::open(store_path, results::Store::Access::ReadOnly);
  std::string text;
  for (const results::TaskRecord& task : store.tasks()) {
    simulate::Trajectory t = store.trajectory(task.definition.task_id);
    text += fmt::format("{} {}:", task.definition.task_id, t.samples);
    for (const std::vector<double>* values : {&t.time_s, &t.q, &t.u, &t.com_m, &t.com_velocity_m_per_s, &t.platform_m, &t.bos_m,
                                              &t.contact_force_N, &t.cop_m, &t.muscle_force_N})
      for (double v : *values) text += fmt::format(" {:a}", v);
    for (int v : t.bos_vertices) text += fmt::format(" {}", v);
    text += "\n";
  }
  return text;
}

}  // namespace stancesweep::test
