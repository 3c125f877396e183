// The example as firmware: the same loop as the host program, its lines through semihosting.
#include "policy_demo.hpp"
#include "semihosting.hpp"

#ifdef TDGR_EXAMPLE_DELIBERATE_MALLOC
void* deliberate_allocation();
#endif

int main() {
#ifdef TDGR_EXAMPLE_DELIBERATE_MALLOC
  if (!deliberate_allocation()) return 1;
#endif
  return run_policy_demo(semihosting::write_line, 200);
}
