// The store opener, and every read the commands make of an opened store. Input: the
// bytes of a store file. Opened read-only and read in full, then opened for writing
// (which validates it and repairs what an interrupted writer left).
#include "results/store.h"
#include "tests/fuzz/fuzz_input.h"

namespace ss = stancesweep;
using ss::results::Store;

namespace {

void read_everything(const Store& store) {
  store.definition();
  store.metadata();
  store.level_counts();
  store.task_counts();
  store.levels();
  store.overall();
  for (const ss::results::TaskRecord& task : store.tasks()) store.trajectory(task.definition.task_id);
  for (const std::string& name : Store::table_names()) store.table(name);
  store.health_problems();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = ss::fuzz::scratch_file({reinterpret_cast<const char*>(data), size}, ".h5");
  ss::fuzz::expect_input_errors([&] { read_everything(Store::open(path, Store::Access::ReadOnly)); });
  ss::fuzz::expect_input_errors([&] { read_everything(Store::open(path, Store::Access::ReadWrite)); });
  return 0;
}
