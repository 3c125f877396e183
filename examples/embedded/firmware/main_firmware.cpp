// The example as firmware: the same loop as the host program, its lines through semihosting.
#include "policy_demo.hpp"
#include "semihosting.hpp"

int main() { return run_policy_demo(semihosting::write_line, 200); }
