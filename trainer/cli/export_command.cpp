// tdgr export --run DIR [--stage K] [--out DIR]: a run's policy (and generator) as FlatBuffers files.
#include "trainer/export.hpp"

namespace tdgr {

int run_export(const ExportOptions& opt) {
  export_run(opt);
  return 0;
}

}  // namespace tdgr
