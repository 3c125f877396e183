#pragma once
// The heap-free check's switch (heapfree_trap.cpp): once armed, any allocation or release ends the program.

namespace tdgr::heapfree {

void arm();
void disarm();
bool armed();
// Allocations the C and C++ start-up asked for before arming (each refused with null).
unsigned long refused_before_arming();

}  // namespace tdgr::heapfree
