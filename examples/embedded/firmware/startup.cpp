// Start-up for a Cortex-M4F without a vendor SDK: the vector table, the reset handler (FPU on, .data
// copied from flash, .bss zeroed, constructors run, main called) and a fault handler that reports
// through semihosting. No C library start files (-nostartfiles), so nothing of newlib's start-up (which
// would bring its heap) is linked.
#include <cstdint>

#include "semihosting.hpp"

extern "C" {
extern std::uint32_t _data_load[], _data_start[], _data_end[], _bss_start[], _bss_end[], _stack_top[];
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int main();
void reset_handler();
void fault_handler();
}

void reset_handler() {
  // CPACR: full access to coprocessors 10 and 11 (the FPU), before any floating-point instruction.
  volatile std::uint32_t* cpacr = reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u);
  *cpacr |= 0xFu << 20;
  __asm volatile("dsb\n isb" ::: "memory");
  for (std::uint32_t *src = _data_load, *dst = _data_start; dst < _data_end;) *dst++ = *src++;
  for (std::uint32_t* dst = _bss_start; dst < _bss_end;) *dst++ = 0;
  for (void (**f)() = __init_array_start; f < __init_array_end; ++f) (*f)();
  semihosting::exit(main() == 0);
}

void fault_handler() {
  semihosting::write_line("firmware: hard fault");
  semihosting::exit(false);
}

// The core's vectors: stack, reset, NMI, hard fault, and the other faults to the same handler.
__attribute__((section(".vectors"), used)) void (*const vector_table[16])() = {
    reinterpret_cast<void (*)()>(_stack_top),
    reset_handler,
    fault_handler,
    fault_handler,
    fault_handler,
    fault_handler,
    fault_handler,
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    fault_handler,
    fault_handler,
    nullptr,
    fault_handler,
    fault_handler};
