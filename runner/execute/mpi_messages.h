#pragma once
// What the ranks of an MPI sweep send each other (docs/cluster.md), as bytes:
// rank 0 sends work items, the workers send back the results as the store takes
// them. Doubles travel as their bits, so a result arrives unchanged. Plain C++:
// no MPI here, so the encoding is tested on its own.
#include <cstdint>
#include <string>
#include <vector>

#include "results/store_types.h"

namespace stancesweep::execute::mpi {

using Bytes = std::vector<char>;

// One item of work: optimise a level, or simulate a task from its level's
// result as the store holds it.
struct WorkItem {
  bool is_level = false;
  std::string level_id;            // is_level
  std::int64_t task_id = 0;        // otherwise
  results::LevelResult level;      // otherwise: the task's level
};

// A worker's message: the results it finished and how many more items it can take.
struct WorkerReport {
  std::size_t wanted = 0;
  std::vector<results::LevelResult> levels;
  std::vector<results::TaskResult> tasks;
};

// What a worker needs to build the study: rank 0 sends it once.
struct StudyMessage {
  bool ok = false;  // false: rank 0 could not start the study (it reports why); the workers end
  std::string spec_file;
  std::string effective_toml;
  bool dry_physics = false;
};

Bytes encode(const std::vector<WorkItem>& items);
Bytes encode(const WorkerReport& report);
Bytes encode(const StudyMessage& study);
// std::runtime_error for bytes that are not such a message.
std::vector<WorkItem> decode_work(const Bytes& bytes);
WorkerReport decode_report(const Bytes& bytes);
StudyMessage decode_study(const Bytes& bytes);

}  // namespace stancesweep::execute::mpi
